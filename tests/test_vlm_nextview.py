"""Next best view (vlmnode.nextview): viewpoints memory keeps, candidates on the unseen side computed from
memory alone, one view from the best candidate localising a one-sided sighting in the SAPIEN world, facing
planes of see-through furniture not taken for faces, and the scan request carrying the candidates."""
from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from vlmnode.config import VlmConfig
from vlmnode.memory import MemObject, ObjectMemory, Observation
from vlmnode.nextview import CameraModel, candidate_views, needs_view, next_view, seen_bearings


def _ang(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


def _one_sided(x=2.0, y=0.0, cam=(0.0, 0.0, 0.4)) -> MemObject:
    """A 0.6 m box memory saw once, from the camera at `cam` (its -x side), with one axis still open."""
    return MemObject(id="box_1", label="box", position=np.array([x, y, 0.3]), size=np.array([0.6, 0.6, 0.6]),
                     confidence=1.0, localised=False, views=[list(cam)])


def test_candidates_lie_on_the_unseen_side_and_come_from_memory_alone():
    m = _one_sided()
    assert needs_view(m) and np.allclose(seen_bearings(m), [math.pi])
    cands = candidate_views(m)
    assert len(cands) >= 8
    for c in cands:
        cam = np.array([c.x, c.y]) + CameraModel().forward * np.array([math.cos(c.yaw), math.sin(c.yaw)])
        b = math.atan2(cam[1] - m.position[1], cam[0] - m.position[0])
        assert _ang(b, math.pi) >= math.radians(15) - 1e-6  # never the view it already had
        assert abs(np.hypot(*(cam - m.position[:2])) - c.distance) < 1e-6 and 1.0 <= c.distance <= 5.0
        assert _ang(c.yaw, math.atan2(m.position[1] - c.y, m.position[0] - c.x)) < 1e-6  # facing the estimate
    for c in cands[:6]:  # the best ones: 60-120° round from where it was seen, close enough to see it all
        assert math.radians(60) - 1e-6 <= c.gap <= math.radians(120) + 1e-6, c
        assert c.distance <= 2.5 and c.in_view == pytest.approx(1.0)
        assert abs(c.y - m.position[1]) > 0.8  # beside it, not in front of or behind the seen face
    best = cands[0]
    assert _ang(best.bearing, math.pi / 2) < math.radians(20) or _ang(best.bearing, -math.pi / 2) < math.radians(20)
    # the caller's map decides where the robot may stand
    south = candidate_views(m, lambda x, y: y < -0.5)
    assert south and all(c.y < -0.5 for c in south)
    # a pure function of memory's estimate and kept viewpoints: moving both moves every candidate alike
    moved = _one_sided(7.0, -3.0, cam=(5.0, -3.0, 0.4))
    key = lambda c: (round(c.bearing, 6), c.distance)  # noqa: E731
    shifted = candidate_views(moved)
    assert len(shifted) == len(cands)
    for a, b in zip(sorted(cands, key=key), sorted(shifted, key=key)):
        assert (b.x - a.x, b.y - a.y) == pytest.approx((5.0, -3.0)) and b.score == pytest.approx(a.score)
    # objects memory knows that stand in the way rank a view lower
    wall = MemObject(id="cabinet_1", label="cabinet", position=np.array([best.x + (m.position[0] - best.x) / 2,
                     best.y + (m.position[1] - best.y) / 2, 0.5]), size=np.array([0.5, 0.5, 1.0]), confidence=1.0)
    blocked = candidate_views(m, others=[m, wall])
    assert blocked[0].pose() != best.pose()
    assert [c for c in blocked if c.pose() == best.pose()][0].blocked > 0.5
    m.localised = True
    assert next_view(m) is None  # nothing to do for a localised object


def test_memory_keeps_the_viewpoints_an_object_was_seen_from_and_restores_them(tmp_path):
    cfg = VlmConfig()
    mem = ObjectMemory(cfg, str(tmp_path / "mem.json"))

    def obs(cam):
        return Observation("box", 1.0, np.array([2.0, 0.0, 0.3]), size=np.array([0.6, 0.6, 0.6]),
                           object_id="box_1", cam_pos=np.array(cam, float))
    mem.update([obs((0.0, 0.0, 0.4))], 0.2)
    mem.update([obs((0.05, 0.02, 0.4))], 0.4)  # practically the same viewpoint: replaces it
    mem.update([obs((2.0, 2.0, 0.4))], 0.6)
    m = mem.objects["box_1"]
    assert len(m.views) == 2 and m.views[-1] == [2.0, 2.0, 0.4]
    mem.save()
    back = ObjectMemory(cfg, str(tmp_path / "mem.json")).objects["box_1"]
    assert back.views == m.views


@pytest.fixture(scope="module")
def demo():
    pytest.importorskip("sim.world")
    from sim.testing import shared_world
    from vlmnode.backends import make_backend
    w = shared_world("demo")
    cfg = VlmConfig()
    be = make_backend("oracle", cfg)
    be.set_scene_objects(w.scene.objects_json()["objects"])
    return w, cfg, be


def _frame(world, pose):
    from vlmnode.frame import Frame
    from agent.core.geometry import planar
    world.set_pose(*pose)
    rgb, depth, seg = world.render(pose)
    return Frame(0.0, rgb, depth, world.K, planar(*pose) @ world.T_base_camera, seg)


def test_one_sided_sighting_is_not_localised_and_one_next_best_view_localises_it(demo):
    from agent.bench.perception import map_checks
    from vlmnode.pipeline import Pipeline
    world, cfg, be = demo
    gt = {o.id: o for o in world.scene.objects}["sofa_1"]
    mem = ObjectMemory(cfg)
    pipe = Pipeline(cfg, be, mem)
    first = (1.0, 3.584, 1.497)  # close, from its end: the sofa runs out of the image
    pipe.run(_frame(world, first))
    m = mem.objects["sofa_1"]
    assert not m.localised and np.linalg.norm(m.position - gt.position) > 0.1
    # the candidates come from memory (estimate, viewpoints, other objects) and the robot's map only
    is_free, sight = map_checks(world)
    cam = CameraModel.from_intrinsics(world.K, world.cfg.width, world.cfg.height, world.T_base_camera)
    cands = candidate_views(copy.deepcopy(m), is_free, others=list(mem.objects.values()), camera=cam,
                            line_of_sight=sight(m))
    assert cands
    best = cands[0]
    assert math.radians(60) <= best.gap <= math.radians(120)
    pipe.run(_frame(world, best.pose()))
    assert m.localised and len(m.views) == 2
    assert np.linalg.norm(m.position - gt.position) <= 0.02


@pytest.mark.parametrize("oid,pose", [
    ("table_1", (2.94, 3.977, -0.946)),  # two legs seen under a chair: their inner sides face the camera
    # poses for the 1.0 m, 15 deg camera (8914e6e; the 0.40 m camera's poses now see these whole):
    ("chair_1", (3.82, 1.876, -2.293)),  # 0.66 m from a chair, turned 0.5 rad: cut by the image border
    ("sofa_1", (1.967, 3.64, 2.094)),  # 0.94 m from the sofa's end: it runs out of the image
])
def test_a_plane_facing_the_camera_is_not_a_face_unless_solid_and_clear_in_front(demo, oid, pose):
    from vlmnode.pipeline import Pipeline
    world, cfg, be = demo
    gt = {o.id: o for o in world.scene.objects}[oid]
    mem = ObjectMemory(cfg)
    Pipeline(cfg, be, mem).run(_frame(world, pose))
    m = mem.objects[oid]
    err = float(np.linalg.norm(m.position - gt.position))
    assert err > 0.1  # one view cannot tell where it is ...
    assert not m.localised  # ... and memory says so (it used to claim these within 5 cm)


def test_scan_request_carries_next_views():
    from agent.core.bus import LATCHED_QOS, InProcBus
    from agent.core.msgs import String
    from vlmnode import synthetic as syn
    from vlmnode.node import VLMNode
    W, H = 320, 240
    K, T_BC = syn.intrinsics(W, H, 65.0), syn.base_to_optical()
    scene = syn.demo_scene()
    bus = InProcBus(realtime_factor=None)
    node = VLMNode(bus, VlmConfig())
    scans = []
    bus.subscribe("/vlm/request_scan", String, lambda m: scans.append(json.loads(m.data)))
    bus.publish("/sim/objects", String(syn.objects_message(scene)), LATCHED_QOS)
    try:
        for i, sc in enumerate((scene, _shifted(scene))):
            n = node.frames_processed
            for topic, msg in syn.frame_messages(sc, 0.2 * (i + 1), (0.5, 0.0, 0.0), K, W, H, T_BC):
                bus.publish(topic, msg)
            bus.spin_until(lambda: node.frames_processed > n, timeout=1.0, wall_timeout=30.0)
        assert scans and bus.errors == []
        s = scans[0]
        assert isinstance(s["localised"], bool) and 1 <= len(s["next_views"]) <= 3
        pos = np.array(node.memory.objects[s["object_id"]].position[:2])
        for v in s["next_views"]:
            assert {"x", "y", "yaw", "distance", "gap_deg"} <= set(v)
            assert _ang(v["yaw"], math.atan2(pos[1] - v["y"], pos[0] - v["x"])) < 1e-2
    finally:
        node.destroy()


def _shifted(scene):
    moved = copy.deepcopy(scene)
    moved.objects[0]["position"][1] += 0.5  # the table appears 0.5 m away from where it just was
    moved.objects[1]["position"][1] += 0.5
    return moved
