"""Per-axis fusion by reliability: border-cut and occluded masks are detected, partial views never worsen a
good estimate, support contact is not occlusion, visibility prediction for stale flags, moved objects."""
from __future__ import annotations

import numpy as np

from vlmnode import synthetic as syn
from vlmnode.backends import make_backend
from vlmnode.boxfit import TIER_FULL, TIER_NONE, AxisEvidence, AxisFusion, box_evidence
from vlmnode.config import VlmConfig
from vlmnode.frame import Frame
from vlmnode.memory import MemObject, ObjectMemory, Observation
from vlmnode.pipeline import Pipeline
from vlmnode.projection import mask_cloud, pixel_heights

W, H = 320, 240
K = syn.intrinsics(W, H, 65.0)
T_BC = syn.base_to_optical(cam_z=0.40, pitch_deg=5.0)  # laid out for a low camera: a 0.6 m box hides one behind it
BOX = {"id": "box_1", "seg_id": 1, "category": "box", "attributes": ["red"], "position": [3.0, 0.0, 0.3],
       "size": [0.6, 0.6, 0.6], "yaw": 0.3, "room": "lab"}


def _view(scene, pose):
    t = syn.planar(*pose) @ T_BC
    _, depth, seg = scene.render(K, W, H, t)
    return t, depth, seg


def _cloud(scene, pose, sid=1):
    t, depth, seg = _view(scene, pose)
    return t, mask_cloud(seg == sid, depth, K, t, 8.0, heights=pixel_heights(depth, K, t))


def _err(ev: AxisEvidence, obj) -> float:
    return float(np.linalg.norm(ev.centre_map() - obj["position"]))


def test_full_view_fixes_every_axis_and_floor_contact_is_not_occlusion():
    scene = syn.BoxScene([BOX])
    t, cloud = _cloud(scene, (0.5, 0.3, 0.0))
    assert not cloud.border_cut and not cloud.occluded  # the floor in front of its bottom is its support
    ev = box_evidence(cloud.points, cloud.truncated, cloud.n_pixels, BOX["size"], BOX["yaw"], t[:3, 3])
    assert np.all(ev.tier > TIER_NONE) and _err(ev, BOX) < 0.015  # ~1 px at 2.5 m


def test_border_cut_mask_is_detected_and_cut_axis_not_trusted():
    scene = syn.BoxScene([BOX])
    pose = (1.6, 0.0, 0.62)  # the box sits at the right image border
    t, cloud = _cloud(scene, pose)
    _, _, seg = _view(scene, pose)
    assert (seg == 1)[:, -1].any() and cloud.border_cut and not cloud.occluded
    ev = box_evidence(cloud.points, cloud.truncated, cloud.n_pixels, BOX["size"], BOX["yaw"], t[:3, 3])
    assert np.any(ev.tier < TIER_FULL)  # some axis is not fully seen
    gb = np.array(BOX["position"]) @ np.array([[np.cos(0.3), -np.sin(0.3), 0], [np.sin(0.3), np.cos(0.3), 0],
                                               [0, 0, 1]])
    assert np.all(ev.lo <= gb + 1e-6) and np.all(gb <= ev.hi + 1e-6)  # the interval still holds the truth


def test_occluded_mask_is_detected_by_a_nearer_neighbour():
    front = {"id": "box_2", "seg_id": 2, "category": "box", "position": [2.0, 0.25, 0.25],
             "size": [0.3, 0.5, 0.5], "yaw": 0.0}
    scene = syn.BoxScene([BOX, front])
    _, back = _cloud(scene, (0.3, 0.0, 0.0), sid=1)
    _, near = _cloud(scene, (0.3, 0.0, 0.0), sid=2)
    assert back.occluded and not back.border_cut
    assert not near.occluded


def _oracle_pipe(cfg=None):
    cfg = cfg or VlmConfig()
    be = make_backend("oracle", cfg)
    mem = ObjectMemory(cfg)
    return be, mem, Pipeline(cfg, be, mem)


def test_partial_views_do_not_worsen_a_good_estimate():
    front = {"id": "box_2", "seg_id": 2, "category": "box", "position": [2.0, 0.1, 0.3],
             "size": [0.3, 0.6, 0.6], "yaw": 0.0}
    scene = syn.BoxScene([BOX, front])
    be, mem, pipe = _oracle_pipe()
    be.set_scene_objects(scene.metadata()["objects"])
    # a good view first (box_2 out of the way), then border-cut and occluded views of box_1
    good = syn.BoxScene([BOX])
    t, depth, seg = _view(good, (0.5, 0.3, 0.0))
    pipe.run(Frame(0.0, np.zeros((H, W, 3), np.uint8), depth, K, t, seg))
    fixed = mem.objects["box_1"].position.copy()
    assert np.linalg.norm(fixed - BOX["position"]) < 0.015
    for i, (sc, pose) in enumerate([(good, (0.3, 0.0, -0.7)), (scene, (0.3, 0.0, 0.0)), (scene, (1.0, -0.5, 0.8))]):
        t, depth, seg = _view(sc, pose)
        res = pipe.run(Frame(0.2 * (i + 1), np.zeros((H, W, 3), np.uint8), depth, K, t, seg))
        o = next(o for o, oid in zip(res.observations, res.update.ids) if oid == "box_1")
        assert o.border_cut or o.occluded
        assert np.linalg.norm(o.position - BOX["position"]) > 0.2  # this view alone is badly off
        err = np.linalg.norm(mem.objects["box_1"].position - BOX["position"])
        assert err <= np.linalg.norm(fixed - BOX["position"]) + 1e-3  # ...and does not pull the memory
    assert mem.objects["box_1"].localised


def _ev(est, tier, lo=(-9, -9, -9), hi=(9, 9, 9), w=1.0):
    return AxisEvidence(0.0, np.array(lo, float), np.array(hi, float), np.array(est, float),
                        np.array(tier, int), np.full(3, w))


def test_fusion_uses_best_tier_and_intervals_but_restarts_when_contradicted():
    f = AxisFusion.start(_ev([1.0, 2.0, 0.5], [3, 3, 3]))
    # a weak first-face guess far off and a huge-weight none: the full estimate stands
    f.add(_ev([1.4, 2.0, 0.5], [1, 2, 0], w=50.0))
    assert np.allclose(f.estimate()[0], [1.0, 2.0, 0.5])
    # an interval-only view squeezes a never-fixed axis of another object
    g = AxisFusion.start(_ev([0, 0, 0], [0, 0, 0], lo=(0.0, 0, 0), hi=(1.0, 0, 0)))
    g.add(_ev([0, 0, 0], [0, 0, 0], lo=(0.6, 0, 0), hi=(2.0, 0, 0)))
    assert g.estimate()[0][0] == np.float64(0.8) and not g.localised(0.05)
    # a full view far from the full estimate means the object moved: start over there
    assert f.add(_ev([2.0, 2.0, 0.5], [3, 3, 3]))
    assert np.allclose(f.estimate()[0], [2.0, 2.0, 0.5])
    # state round trip (persistence)
    h = AxisFusion.from_state(g.state())
    assert np.allclose(h.estimate()[0], g.estimate()[0]) and np.isinf(AxisFusion.from_state(
        AxisFusion.start(_ev([0, 0, 0], [0, 0, 0], lo=(-np.inf,) * 3, hi=(np.inf,) * 3)).state()).hi).all()


def test_visibility_prediction_for_stale_flags():
    wall = {"position": [2.0, 0.0, 1.0], "size": [0.1, 3.0, 2.0], "yaw": 0.0}
    scene = syn.BoxScene([], [wall])
    cfg = VlmConfig()
    _, _, pipe = _oracle_pipe(cfg)
    t, depth, seg = _view(scene, (0.0, 0.0, 0.0))
    pred = pipe.should_see(Frame(0.0, np.zeros((H, W, 3), np.uint8), depth, K, t, seg))

    def m(pos, size=(0.4, 0.4, 0.4)):
        return MemObject("box_9", "box", np.array(pos, float), np.array(size, float), 1.0)
    assert pred(m([1.5, 0.0, 0.2]))  # in front of the wall, in view
    assert not pred(m([3.0, 0.0, 0.2]))  # behind the wall: hidden, not a miss
    assert not pred(m([1.5, 3.0, 0.2]))  # outside the field of view
    assert not pred(m([1.0, 0.95, 0.2]))  # mostly cut by the image border
    assert not pred(m([-1.0, 0.0, 0.2]))  # behind the camera


def test_memory_prefers_full_views_over_partial_first_sighting():
    mem = ObjectMemory(VlmConfig())
    partial = Observation("box", 1.0, np.array([1.3, 0.0, 0.3]), object_id="b", size=np.ones(3) * 0.6,
                          evidence=_ev([1.3, 0.0, 0.3], [1, 3, 3], lo=(0.7, -0.1, 0.2), hi=(1.4, 0.1, 0.4)))
    full = Observation("box", 1.0, np.array([1.0, 0.0, 0.3]), object_id="b", size=np.ones(3) * 0.6,
                       evidence=_ev([1.0, 0.0, 0.3], [3, 3, 3], lo=(0.98, -0.02, 0.28), hi=(1.02, 0.02, 0.32)))
    mem.update([partial], 0.0)
    assert not mem.objects["b"].localised or mem.objects["b"].position[0] == 1.3
    mem.update([full], 1.0)
    mem.update([partial], 2.0)  # the same unreliable view again: no pull
    assert np.allclose(mem.objects["b"].position, [1.0, 0.0, 0.3]) and mem.objects["b"].localised
    assert mem.objects["b"].to_json()["localised"] is True


def test_jitted_face_helpers_equal_their_numpy_definitions():
    """The one-pass kernels box_evidence uses give exactly what the numpy expressions of their rules give."""
    from vlmnode.boxfit import _band_coverage, _band_cut, _extent
    rng = np.random.default_rng(11)
    for i in range(200):
        p = rng.normal(size=(int(rng.integers(1, 300)), 3)) * rng.uniform(0.01, 1.0, 3)
        if i % 9 == 0:
            p[rng.integers(len(p)), rng.integers(3)] = np.nan
        lo, hi = _extent(p)
        assert np.array_equal(lo, p.min(axis=0), equal_nan=True) and np.array_equal(hi, p.max(axis=0), equal_nan=True)
        if i % 9 == 0:
            continue
        a, side, tol = int(rng.integers(3)), float(rng.choice([-1.0, 1.0])), float(rng.uniform(0.0, 0.3))
        ext = lo[a] if side < 0 else hi[a]
        band = (p[:, a] - ext) * side >= -tol
        q = p[band][:, [b for b in range(3) if b != a]]
        qlo, qhi = q.min(axis=0), q.max(axis=0)
        k = np.clip(np.ceil((qhi - qlo) / 0.03), 1, 8).astype(int)
        idx = np.minimum(((q - qlo) / np.maximum(qhi - qlo, 1e-9) * k).astype(int), k - 1)
        want = np.count_nonzero(np.bincount(idx[:, 0] * k[1] + idx[:, 1], minlength=int(k[0] * k[1]))) / (k[0] * k[1])
        assert _band_coverage(p, a, ext, side, tol, 8, 0.03) == want
        cut = rng.random(len(p)) < 0.3
        assert _band_cut(p[:, a], ext, side, tol, cut) == (int(band.sum()), int(cut[band].sum()))
