"""nacbot-vision's training renders at varied camera mounts: each frame's mount is drawn, rendered and stored,
and the height channel the network sees is computed with that frame's own mount (floor at 0 m)."""
from __future__ import annotations

import numpy as np
import pytest

from vlmnode.learn.data import MountConfig, RenderConfig

pytestmark = pytest.mark.world  # renders with SAPIEN (sim.world)


def test_each_frame_is_rendered_and_stored_at_its_own_mount(tmp_path):
    from agent.training.perception_render import mount_transform, render_dataset
    cfg = RenderConfig(first_seed=1_000_300, scenes=2, frames_per_scene=5, fixed_last=1,
                       mount=MountConfig(low_share=0.5))
    path = str(tmp_path / "cache.npz")
    info = render_dataset(cfg, path, data_seed=0, log=lambda _m: None)
    z = np.load(path)
    assert info["frames"] == len(z["x"]) == 10 and str(z["settings"]) == cfg.key()
    mount, tbc = z["mount"], z["t_base_cam"]
    first, last = mount[:5], mount[5:]
    assert np.all(last == np.float32([1.0, 15.0]))  # the validation scene: the run-time default exactly
    assert len(np.unique(first[:, 0])) == 5 and np.all((first[:, 0] >= 0.35) & (first[:, 0] <= 1.1))
    for m, t in zip(mount, tbc):
        assert np.allclose(t, mount_transform(*m), atol=1e-6)
        assert abs(float(t[2, 3]) - float(m[0])) < 1e-6
    floor_at_zero = 0
    for i in range(len(z["x"])):  # a wrong mount would put the visible floor at +-(true - assumed height)
        x = z["x"][i].astype(np.float32)
        bg = (z["inst"][i] == 0) & (x[..., 3] > 0)
        floor_at_zero += bool(bg.sum() > 200 and abs(float(np.percentile(x[..., 4][bg], 5))) < 0.03)
    assert floor_at_zero >= 8
    a = np.load(path)["x"]
    render_dataset(cfg, str(tmp_path / "again.npz"), data_seed=0, log=lambda _m: None)
    assert np.array_equal(a, np.load(str(tmp_path / "again.npz"))["x"])  # the same seed renders the same cache
