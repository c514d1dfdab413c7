"""Issue K, sensor validation: bad camera_info / images / depth never reach object memory.

Real frames from the SAPIEN world (SimNode on an in-process bus) are recorded once, then replayed into
fresh VLMNodes, clean and with hostile messages mixed in, so the two memories can be compared exactly.
"""
from __future__ import annotations

import copy
import json
import logging
import math

import numpy as np
import pytest

pytest.importorskip("sim.node")

from agent.core.bus import InProcBus  # noqa: E402
from agent.core.bus.base import DEFAULT_QOS, LATCHED_QOS  # noqa: E402
from agent.core.msgs import CameraInfo, Image, String, TFMessage, image_from_array, image_to_array  # noqa: E402
from vlmnode.config import VlmConfig  # noqa: E402
from vlmnode.memory import ObjectMemory, Observation  # noqa: E402
from vlmnode.node import VLMNode  # noqa: E402

TOPICS = {"/camera/color/image_raw": Image, "/camera/depth/image_raw": Image,
          "/camera/segmentation/image_raw": Image, "/camera/color/camera_info": CameraInfo,
          "/tf": TFMessage, "/sim/objects": String}
N_FRAMES = 4


@pytest.fixture(scope="module")
def recording():
    """[(topic, msg)] in delivery order: N_FRAMES camera frames of the demo scene, with TF and the
    oracle's metadata, plus the ground-truth scene."""
    from sim.node import SimNode
    from sim.testing import shared_world
    world = shared_world("demo")
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, world.scene, world=world, start=world.scene.start)
    log: list[tuple[str, object]] = []
    for topic, typ in TOPICS.items():
        bus.subscribe(topic, typ, lambda m, topic=topic: log.append((topic, copy.deepcopy(m))),
                      LATCHED_QOS if topic == "/sim/objects" else DEFAULT_QOS)
    infos = lambda: sum(1 for t, _ in log if t == "/camera/color/camera_info")  # noqa: E731
    try:
        assert bus.spin_until(lambda: infos() >= N_FRAMES, timeout=10.0, wall_timeout=120.0)
    finally:
        sim.destroy()
    # cut after the last frame's info and the TF that follows it
    last = max(i for i, (t, _) in enumerate(log) if t == "/camera/color/camera_info")
    tail = [e for e in log[last + 1:] if e[0] == "/tf"][:5]
    return log[:last + 1] + tail, world.scene


def replay(events, cfg: VlmConfig | None = None) -> tuple[VLMNode, list[dict]]:
    """A fresh VLMNode fed `events` on its own bus; returns it and every /vlm/status it published."""
    bus = InProcBus(realtime_factor=None)
    vlm = VLMNode(bus, cfg or VlmConfig())
    statuses: list[dict] = []
    bus.subscribe("/vlm/status", String, lambda m: statuses.append(json.loads(m.data)))
    bus.create_timer(0.05, lambda: None)  # a clock: bus time advances between frames as it did live
    for topic, msg in events:
        bus.publish(topic, msg, LATCHED_QOS if topic == "/sim/objects" else DEFAULT_QOS)
        if topic == "/camera/color/camera_info":  # end of a frame: 0.4 s of bus time to the next
            t_next = bus.now() + 0.4
            bus.spin_until(lambda: bus.now() >= t_next, timeout=1.0)
    bus.spin_until(lambda: False, timeout=0.5)  # deliver the rest
    assert bus.errors == [], bus.errors
    return vlm, statuses


def info_like(good: CameraInfo, **kw) -> CameraInfo:
    return CameraInfo(**{**copy.deepcopy(good).__dict__, **kw})


def bad_infos(good: CameraInfo) -> list[tuple[str, CameraInfo]]:
    k = np.asarray(good.k, float)
    tiny = k.copy()
    tiny[0] = tiny[4] = 1e-300  # finite and positive, yet it sends objects to ~1e302 m
    nan = k.copy()
    nan[0] = float("nan")
    other = k.copy()
    other[[0, 2, 4, 5]] *= 2  # a valid matrix for twice the resolution
    outside = k.copy()
    outside[2] = good.width * 3.0
    return [("info_focal", info_like(good, k=tiny.tolist())),
            ("info_k_nonfinite", info_like(good, k=nan.tolist())),
            ("info_size_mismatch", info_like(good, k=other.tolist(), width=good.width * 2, height=good.height * 2)),
            ("info_principal_point", info_like(good, k=outside.tolist())),
            ("info_k_shape", info_like(good, k=k[:6].tolist()))]


def test_bad_camera_info_is_rejected_counted_and_never_poisons_memory(recording, caplog):
    events, scene = recording
    clean, _ = replay(events)
    assert clean.memory.objects and clean.rejected == {} and clean.repaired == {}  # the simulator's depth is clean
    good_k = clean.k.copy()

    # every camera_info after the first is replaced by the hostile ones; the last frame's good one returns
    infos = [i for i, (t, _) in enumerate(events) if t == "/camera/color/camera_info"]
    hostile, injected = [], {}
    for i, (topic, msg) in enumerate(events):
        if i in infos[1:-1]:
            for reason, bad in bad_infos(msg):
                hostile.append((topic, bad))
                injected[reason] = injected.get(reason, 0) + 1
            continue
        hostile.append((topic, msg))
    with caplog.at_level(logging.WARNING, logger="nacbot.vlm"):
        vlm, statuses = replay(hostile)

    assert vlm.rejected == injected, vlm.rejected
    assert np.array_equal(vlm.k, good_k), "a bad camera_info replaced the good one"
    assert vlm.memory.to_json() == clean.memory.to_json(), "memory differs from the run without bad frames"
    gt = {o.id: o.position for o in scene.objects}
    placed = [o for o in vlm.memory.objects.values() if o.localised]  # what memory claims to know
    assert placed
    for o in placed:
        assert np.linalg.norm(o.position - gt[o.id]) < 0.1, (o.id, o.position)
    # one log line per reason, not one per message
    for reason in injected:
        assert sum(f"rejecting {reason}:" in r.getMessage() for r in caplog.records) == 1, reason
    # /vlm/status: published at each new reason and periodically, and it holds the counts
    for reason in injected:
        assert any(reason in st["rejected"] for st in statuses), reason
    st = vlm.status()
    assert st["rejected"] == injected and st["camera_info"] is True and st["frames"] == vlm.frames_processed > 0
    assert len(statuses) >= 2 and all(a["age_s"] is None or a["age_s"] >= 0 for a in statuses)


def test_wrong_encodings_are_rejected_and_bgr8_and_16uc1_mm_accepted(recording):
    events, _ = recording
    clean, _ = replay(events)

    def swap(topic: str, fn):
        return [(t, fn(m) if t == topic else m) for t, m in events]

    def reenc(m: Image, arr: np.ndarray, enc: str) -> Image:
        return image_from_array(arr, enc, m.header)

    # colour as bgr8, depth as 16UC1 millimetres: the same objects, within the millimetre rounding
    conv = swap("/camera/color/image_raw", lambda m: reenc(m, image_to_array(m)[..., ::-1].copy(), "bgr8"))
    conv = [(t, reenc(m, np.round(image_to_array(m) * 1000).astype(np.uint16), "16UC1")
             if t == "/camera/depth/image_raw" else m) for t, m in conv]
    vlm, _ = replay(conv)
    assert vlm.rejected == {}
    assert vlm.frames_processed == clean.frames_processed
    assert set(vlm.memory.objects) == set(clean.memory.objects)
    for oid, o in vlm.memory.objects.items():
        assert np.linalg.norm(o.position - clean.memory.objects[oid].position) < 0.01, oid
    assert np.array_equal(vlm.last_frame.rgb, clean.last_frame.rgb), "bgr8 not turned into RGB"

    # anything else is rejected, counted, and perception says why
    bad = swap("/camera/color/image_raw", lambda m: reenc(m, image_to_array(m)[..., 0].copy(), "mono8"))
    bad = [(t, reenc(m, image_to_array(m).astype(np.float64), "64FC1") if t == "/camera/depth/image_raw" else m)
           for t, m in bad]
    vlm, statuses = replay(bad)
    n = sum(1 for t, _ in events if t == "/camera/color/image_raw")
    assert vlm.rejected == {"rgb_encoding": n, "depth_encoding": n}, vlm.rejected
    assert vlm.frames_processed == 0 and not vlm.memory.objects
    assert statuses and all(st["stale"] is True and st["frames"] == 0 for st in statuses)
    assert vlm.status()["rejected"]["rgb_encoding"] == n
    text = vlm._describe()["text"]
    assert "rgb_encoding" in text and "not received a usable camera image" in text


def test_bad_depth_values_are_missing_and_size_mismatch_rejected(recording):
    events, _ = recording
    clean, _ = replay(events)
    depths = [i for i, (t, _) in enumerate(events) if t == "/camera/depth/image_raw"]

    def poisoned(m: Image) -> Image:
        d = image_to_array(m).copy()
        d[::7, ::5] = np.nan
        d[3::11, ::3] = -2.0
        d[5::13, 1::4] = -np.inf
        return image_from_array(d, "32FC1", m.header)
    ev = [(t, poisoned(m) if i in depths else m) for i, (t, m) in enumerate(events)]
    vlm, statuses = replay(ev)
    assert vlm.rejected == {} and vlm.repaired == {"depth_invalid_values": len(depths)}
    assert vlm.frames_processed == clean.frames_processed
    for o in vlm.memory.objects.values():
        assert np.all(np.isfinite(o.position)) and np.all(np.isfinite(o.size))
    near = [oid for oid, o in vlm.memory.objects.items() if oid in clean.memory.objects
            and np.linalg.norm(o.position - clean.memory.objects[oid].position) < 0.1]
    assert len(near) >= 0.8 * len(clean.memory.objects)
    assert vlm.status()["repaired"] == {"depth_invalid_values": len(depths)}

    # a depth image of another size than the colour image: that frame is rejected, the others still run
    small = [(t, image_from_array(np.ascontiguousarray(image_to_array(m)[::2, ::2]), "32FC1", m.header)
              if i == depths[1] else m) for i, (t, m) in enumerate(events)]
    vlm, _ = replay(small)
    assert vlm.rejected == {"frame_size_mismatch": 1}, vlm.rejected
    assert vlm.frames_processed >= 1 and vlm.memory.objects


def test_memory_refuses_non_finite_and_out_of_building_positions(tmp_path):
    cfg = VlmConfig()
    mem = ObjectMemory(cfg)

    def ob(pos, oid):
        return Observation(label="box", confidence=0.9, position=np.asarray(pos, float), object_id=oid,
                           size=np.array([0.4, 0.4, 0.4]))
    upd = mem.update([ob((2.6e302, 0, 0.2), "box_1"), ob((float("nan"), 1, 0.2), "box_2"),
                      ob((1.0, 250.0, 0.2), "box_3"), ob((1.0, 1.0, 9.0), "box_4"), ob((1.0, 2.0, 0.2), "box_5")], 1.0)
    assert set(mem.objects) == {"box_5"} and mem.rejected == 4
    assert upd.ids == ["", "", "", "", "box_5"]
    assert all(math.isfinite(v) for v in mem.objects["box_5"].position)
    # a poisoned memory file (written before validation existed) loses the poisoned objects on load
    path = tmp_path / "objects.json"
    mem.save(str(path))
    doc = json.loads(path.read_text())
    bad = dict(doc["objects"][0], id="box_9", position=[2.6e302, 0.0, 0.2])
    doc["objects"].append(bad)
    path.write_text(json.dumps(doc))
    assert set(ObjectMemory(cfg, str(path)).objects) == {"box_5"}


def test_tiny_focal_length_frame_sends_no_object_anywhere(recording):
    """Even a frame built with a 1e-300 focal length past the node's checks is refused by the pipeline."""
    from vlmnode.backends import make_backend
    from vlmnode.frame import Frame
    from vlmnode.pipeline import Pipeline
    events, scene = recording
    clean, _ = replay(events)
    f = clean.last_frame
    k = f.k.copy()
    k[0, 0] = k[1, 1] = 1e-300
    cfg = VlmConfig()
    be = make_backend("oracle", cfg)
    doc = json.loads([m for t, m in events if t == "/sim/objects"][-1].data)
    be.set_scene_objects(list(doc["objects"] if isinstance(doc, dict) else doc))
    mem = ObjectMemory(cfg)
    pipe = Pipeline(cfg, be, mem)
    pipe.run(Frame(stamp=f.stamp, rgb=f.rgb, depth=f.depth, k=k, t_map_cam=f.t_map_cam, seg=f.seg))
    assert not mem.objects, {o.id: o.position.tolist() for o in mem.objects.values()}
    assert sum(pipe.rejected.values()) >= 1
    res = pipe.run(f)  # the good frame afterwards: objects where they are
    assert mem.objects and res.observations
    gt = {o.id: o.position for o in scene.objects}
    placed = [o for o in mem.objects.values() if o.localised]  # one view: a chair half in it is not placed
    assert placed and all(np.linalg.norm(o.position - gt[o.id]) < 0.1 for o in placed)


def test_what_do_you_see_says_when_perception_is_stale():
    """SimNode + VLMNode + LLMNode on one bus: fresh, the view is described as current; once the camera
    stops (the simulator is gone), the answer says how long perception has not updated."""
    from agent.llm.node import LLMNode
    from sim.node import SimNode
    from sim.testing import shared_world
    world = shared_world("demo")
    world.set_pose(*world.scene.start)
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, world.scene, world=world, start=world.scene.start)
    vlm = VLMNode(bus, VlmConfig())
    llm = LLMNode(bus)
    replies: list[dict] = []
    bus.subscribe("/nac/reply", String, lambda m: replies.append(json.loads(m.data)))

    def ask(text: str) -> str:
        replies.clear()
        bus.publish("/nac/user_text", String(data=text))
        assert bus.spin_until(lambda: any(r.get("final") for r in replies), timeout=10.0, wall_timeout=120.0)
        return next(r for r in replies if r.get("final"))["text"]
    try:
        assert bus.spin_until(lambda: vlm.frames_processed >= 2, timeout=5.0, wall_timeout=120.0)
        fresh = ask("what do you see")
        assert "has not updated" not in fresh and "I see" in fresh, fresh
        sim.destroy()  # camera, depth, TF: all gone
        bus.create_timer(0.1, lambda: None)  # the bus clock keeps running (other nodes' timers would)
        t_end = bus.now() + 12.0
        bus.spin_until(lambda: bus.now() >= t_end, timeout=15.0, wall_timeout=60.0)
        stale = ask("what do you see")
        assert "My camera/perception has not updated for 1" in stale, stale
        assert "the last thing I saw was" in stale and fresh.split(" (perception")[0] in stale, stale
    finally:
        llm.destroy()
        vlm.destroy()
        sim.destroy()


def test_rejected_colour_images_make_what_do_you_see_say_so(recording):
    """Good frames, then colour images in a wrong encoding for 12 s of bus time: perception stops, and
    the LLMNode's "what do you see" says how long ago its view is from and why (not the old view as now)."""
    from agent.llm.node import LLMNode
    events, _ = recording
    bus = InProcBus(realtime_factor=None)
    vlm = VLMNode(bus, VlmConfig())
    LLMNode(bus)
    replies: list[dict] = []
    bus.subscribe("/nac/reply", String, lambda m: replies.append(json.loads(m.data)))
    bus.create_timer(0.05, lambda: None)

    def feed(evs) -> None:
        for topic, msg in evs:
            bus.publish(topic, msg, LATCHED_QOS if topic == "/sim/objects" else DEFAULT_QOS)
            if topic == "/camera/color/camera_info":
                t_next = bus.now() + 0.4
                bus.spin_until(lambda: bus.now() >= t_next, timeout=1.0)

    def ask(text: str) -> str:
        replies.clear()
        bus.publish("/nac/user_text", String(data=text))
        assert bus.spin_until(lambda: any(r.get("final") for r in replies), timeout=10.0, wall_timeout=120.0)
        return next(r for r in replies if r.get("final"))["text"]

    feed(events)
    fresh = ask("what do you see")
    assert "has not updated" not in fresh and "I see" in fresh, fresh
    frames = vlm.frames_processed
    bad = [(t, image_from_array(image_to_array(m)[..., 0].copy(), "mono8", m.header)
            if t == "/camera/color/image_raw" else m) for t, m in events]
    t_end = bus.now() + 12.0
    while bus.now() < t_end:
        feed(bad)
    stale = ask("what do you see")
    assert vlm.frames_processed == frames and vlm.rejected["rgb_encoding"] > 0
    assert "My camera/perception has not updated for 1" in stale and "rgb_encoding" in stale, stale
    assert fresh.split(" (perception")[0] in stale, stale
