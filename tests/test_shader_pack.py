"""The lean camera shader pack: built from SAPIEN's minimal pack, and the same pictures to the bit."""
from __future__ import annotations

import numpy as np
import pytest

from sim import shader_pack
from sim.config import SimConfig
from sim.testing import shared_world
from sim.world import World


def test_patch_removes_only_the_ibl_terms():
    src = shader_pack._sapien_shader_root() / "minimal"
    g, c = (src / "gbuffer.frag").read_text(), (src / "composite0.frag").read_text()
    g2, c2 = shader_pack._patch(g, c)
    assert "IBL(" in g and "diffuseIBL(diffuseAlbedo" not in g2 and "specularIBL(fresnel" not in g2
    assert "computeDirectionalLight(" in g2 and "outPositionSegmentation" in g2  # lights and depth/ids kept
    assert "getBackgroundColor((" not in c2 and c2.rstrip().endswith("}")
    with pytest.raises(ValueError, match="image-based-lighting"):
        shader_pack._patch(g.replace("vec3 wnormal", "vec3 n2"), c)
    with pytest.raises(ValueError, match="background"):
        shader_pack._patch(g, c.replace("getBackgroundColor(", "bg("))


def test_pack_built_once_with_common_includes(tmp_path):
    a = shader_pack.lean_pack_dir(tmp_path)
    assert shader_pack.lean_pack_dir(tmp_path) == a
    root = tmp_path / "shaders"
    assert len(list(root.iterdir())) == 1  # no temporary build left behind
    assert (root / next(root.iterdir()).name / "common" / "lights.glsl").is_file()


def test_lean_pictures_equal_minimal():
    lean = shared_world("demo")
    assert lean.cfg.shader == "lean"
    minimal = World("demo", SimConfig(shader="minimal"))
    try:
        x, y, _ = lean.scene.start
        for pose in [(x, y, 0.0), (x + 0.3, y - 0.2, 1.9), (x - 0.2, y + 0.4, -2.5)]:
            for w in (lean, minimal):  # the robot stands where it looks from (the shared world may have moved)
                w.set_pose(*pose)
            for a, b in zip(lean.render(), minimal.render()):
                assert a.shape == b.shape and np.array_equal(a, b)
        lean.set_pose(x, y, 0.0)
        rgb = lean.render()[0]
        assert rgb.std() > 5  # a lit picture, not a blank one
    finally:
        minimal.close()
