"""nacbot-vision training: the same seed gives identical weights, another seed other weights; BatchNorm folding
keeps the network's outputs. Runs on a small synthetic cache (seconds; no rendering)."""
from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from safetensors.torch import load_file

from vlmnode.learn.classes import CATEGORIES, IGNORE
from vlmnode.learn.model import INPUT_HW, IN_CHANNELS, VisionNet, fuse_for_inference, to_input
from vlmnode.learn.data import CACHE_FORMAT, RenderConfig
from vlmnode.learn.train import TrainConfig, train

SCENES, FRAMES = 3, 2


def _cache(path) -> None:
    """A cache in render_dataset's format: boxes of random class and colour on a random background."""
    rng = np.random.default_rng(0)
    h, w = INPUT_HW
    n = SCENES * FRAMES
    x = rng.uniform(0, 1, (n, h, w, IN_CHANNELS - 1)).astype(np.float16)
    cls = np.zeros((n, h, w), np.uint8)
    inst = np.zeros((n, h, w), np.int16)
    col = np.full((n, h, w), IGNORE, np.uint8)
    mat = np.full((n, h, w), IGNORE, np.uint8)
    for i in range(n):
        for j in range(1, 4):
            y0, x0 = int(rng.integers(0, h - 30)), int(rng.integers(0, w - 30))
            sl = (i, slice(y0, y0 + 25), slice(x0, x0 + 25))
            cls[sl], inst[sl], col[sl] = int(rng.integers(1, len(CATEGORIES))), j, int(rng.integers(0, 11))
            x[sl] = np.float16(0.2 * j)
    np.savez(path, x=x, cls=cls, inst=inst, col=col, mat=mat, settings=RenderConfig(scenes=SCENES,
             frames_per_scene=FRAMES).key(), meta=np.array([1_000_000, SCENES, FRAMES, 0, CACHE_FORMAT]))


def _run(tmp_path, seed: int, name: str, **kw) -> dict:
    cache = tmp_path / f"cache_s{seed}.npz"
    if not cache.exists():
        _cache(cache)
        # the cache's meta names the seed it was rendered with
        z = dict(np.load(cache))
        z["meta"][3] = seed
        np.savez(cache, **z)
    cfg = TrainConfig(seed=seed, out=str(tmp_path / name), cache=str(cache),
                      render=RenderConfig(scenes=SCENES, frames_per_scene=FRAMES), val_scenes=1, steps=3, warmup=1,
                      batch=2, **{"restarts": ((2, 1e-3, 1),), **kw})
    meta = train(cfg, log=lambda _m: None)
    assert meta["data"]["rendered"] is False  # the synthetic cache was used, nothing rendered
    return load_file(str(tmp_path / name / "model.safetensors"))


def test_same_seed_same_weights_other_seed_other_weights(tmp_path):
    a, b, c = _run(tmp_path, 0, "a"), _run(tmp_path, 0, "b"), _run(tmp_path, 1, "c")
    assert a.keys() == b.keys()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert any(not torch.equal(a[k], c[k]) for k in a if a[k].is_floating_point())


def test_resuming_after_the_first_phase_gives_the_full_runs_weights(tmp_path):
    """The warm restart draws its batches from (seed, phase): starting it from the first phase's weights (as the
    committed run did) reproduces the run that trained both phases."""
    full = _run(tmp_path, 0, "full")
    _run(tmp_path, 0, "first", restarts=())
    again = _run(tmp_path, 0, "resumed", resume=str(tmp_path / "first" / "model.safetensors"))
    assert all(torch.equal(full[k], again[k]) for k in full)
    first = load_file(str(tmp_path / "first" / "model.safetensors"))
    assert any(not torch.equal(full[k], first[k]) for k in full if full[k].is_floating_point())


def test_bad_training_options_are_refused():
    with pytest.raises(ValueError, match="warmup"):
        TrainConfig(steps=10, warmup=10)
    with pytest.raises(ValueError, match="steps"):
        TrainConfig(steps=0)
    with pytest.raises(ValueError, match="restarts"):
        TrainConfig(restarts=((10, 1e-3, 10),))
    with pytest.raises(ValueError, match="resume"):
        TrainConfig(restarts=(), resume="w.safetensors")


def test_folding_batchnorm_keeps_outputs():
    torch.manual_seed(0)
    net = VisionNet(8)
    net.train()
    x = to_input(np.random.default_rng(1).uniform(0, 1, (2,) + INPUT_HW + (IN_CHANNELS - 1,)).astype(np.float32))
    with torch.no_grad():
        net(x)  # moves the BatchNorm running statistics off their defaults
        net.eval()
        ref = net(x)
        fused = fuse_for_inference(net)
        got = fused(x)
    assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in fused.modules())
    for k in ref:
        assert torch.allclose(ref[k], got[k], atol=1e-4), k


def test_training_mounts_centre_on_the_run_time_camera_and_validation_uses_it():
    """Most frames lie within +-0.1 m / +-5 deg of the sim's default mount, about a quarter are low, the last
    (validation) scenes are at the default exactly, and another mount setting is another cache."""
    from sim.config import SimConfig
    r = RenderConfig()
    sim = SimConfig()
    assert (r.mount.cam_z_m, r.mount.pitch_deg) == (sim.cam_z, sim.cam_pitch_deg)
    rng = np.random.default_rng(0)
    z, p = np.array([r.mount.draw(rng) for _ in range(4000)]).T
    low = z < 0.7
    assert 0.22 < low.mean() < 0.28
    assert np.all((z[low] >= 0.35) & (z[low] <= 0.6) & (p[low] >= 0) & (p[low] <= 10))
    assert np.all(np.abs(z[~low] - 1.0) <= 0.1 + 1e-9) and np.all(np.abs(p[~low] - 15.0) <= 5 + 1e-9)
    assert z[~low].std() > 0.04 and p[~low].std() > 2.0  # really varied
    last = r.first_seed + r.scenes - 1
    assert r.mount_of_scene(last).draw(rng) == (1.0, 15.0)
    assert r.mount_of_scene(r.first_seed + r.scenes - r.fixed_last).draw(rng) == (1.0, 15.0)
    assert r.mount_of_scene(r.first_seed + r.scenes - r.fixed_last - 1) == r.mount
    from vlmnode.learn.data import MountConfig
    other = RenderConfig(mount=MountConfig(low_share=0.0))
    assert TrainConfig(render=other).cache != TrainConfig().cache and other.key() != r.key()
    assert TrainConfig(render=RenderConfig(**json.loads(r.key()))).cache == TrainConfig().cache  # from meta.json


@pytest.mark.parametrize("bad", [dict(cam_z_m=0.15), dict(low_share=1.5), dict(low_z_m=(0.6, 0.35)),
                                 dict(pitch_deg=70.0), dict(cam_z_jitter_m=-0.1)])
def test_bad_mounts_are_refused(bad):
    from vlmnode.learn.data import MountConfig
    with pytest.raises(ValueError, match="MountConfig"):
        MountConfig(**bad)
    with pytest.raises(ValueError, match="fixed_last"):
        RenderConfig(fixed_last=-1)
