"""VLMNode with the oracle backend on the bus, fed by a ray-cast camera over a hand-placed box scene."""
from __future__ import annotations

import base64
import copy
import io
import json

import numpy as np
import pytest
from PIL import Image as PILImage

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import String, image_from_array, image_to_array
from vlmnode import synthetic as syn
from vlmnode.config import VlmConfig
from vlmnode.describe import mentioned
from vlmnode.node import VLMNode

W, H = 320, 240
K = syn.intrinsics(W, H, 65.0)
T_BC = syn.base_to_optical()
POSES = [(0.5, 0.0, 0.0), (0.8, 0.5, -0.1), (1.0, -0.6, 0.15)]


class Rig:
    """Bus + VLMNode + collectors for its outputs."""

    def __init__(self, cfg=None, scene=None):
        self.bus = InProcBus(realtime_factor=None)
        self.node = VLMNode(self.bus, cfg or VlmConfig())
        self.scene = scene or syn.demo_scene()
        self.out = {k: [] for k in ("objects", "detections", "scan", "annotated")}
        self.bus.subscribe("/vlm/objects", String, lambda m: self.out["objects"].append(json.loads(m.data)))
        self.bus.subscribe("/vlm/detections", String, lambda m: self.out["detections"].append(json.loads(m.data)))
        self.bus.subscribe("/vlm/request_scan", String, lambda m: self.out["scan"].append(json.loads(m.data)))
        self.bus.subscribe("/vlm/annotated", object, lambda m: self.out["annotated"].append(m))
        self.bus.publish("/sim/objects", String(syn.objects_message(self.scene)), LATCHED_QOS)
        self.t = 0.0

    def frame(self, pose, msgs=None):
        self.t += 0.2
        n = self.node.frames_processed
        msgs = msgs or syn.frame_messages(self.scene, self.t, pose, K, W, H, T_BC)
        for topic, msg in msgs:
            self.bus.publish(topic, msg)
        self.bus.spin_until(lambda: self.node.frames_processed > n, timeout=1.0, wall_timeout=30.0)
        return msgs


def test_localisation_error_under_2cm_and_stable_scene_ids():
    rig = Rig()
    for p in POSES:
        rig.frame(p)
    assert rig.node.frames_processed == 3 and rig.bus.errors == []
    gt = {o["id"]: o for o in rig.scene.objects}
    objs = {o["id"]: o for o in rig.out["objects"][-1]}
    assert {"table_1", "box_1", "chair_1", "chair_2"} <= set(objs)
    for oid, o in objs.items():
        err = np.linalg.norm(np.array(o["position"]) - gt[oid]["position"])
        assert err < 0.02, (oid, err)
        assert o["label"] == gt[oid]["category"] and o["attributes"] == gt[oid]["attributes"]
        assert o["room"] == gt[oid]["room"] and not o["uncertain"] and o["confidence"] == 1.0
        assert len(o["bbox"]) == 4 and o["count"] >= 1


def test_detections_and_describe_name_exactly_what_is_in_view():
    rig = Rig()
    msgs = rig.frame(POSES[0])
    seg = image_to_array(dict(msgs)["/camera/segmentation/image_raw"])
    ids, counts = np.unique(seg, return_counts=True)
    visible = {o["category"] for o in rig.scene.objects
               if o["seg_id"] in ids[counts >= rig.node.cfg.min_mask_px]}
    det = rig.out["detections"][-1]
    assert det["perception"] == "simulator ground truth"
    assert {d["label"] for d in det["objects"]} == visible
    rep = rig.bus.call_async("/vlm/describe", {})
    rig.bus.spin_until(rep.done, timeout=1.0, wall_timeout=10.0)
    rep = rep.result()
    assert rep["perception"] == "simulator ground truth" and "simulator ground truth" in rep["text"]
    named = set(mentioned(rep["text"], sorted({o["category"] for o in rig.scene.objects})))
    assert named == visible  # CHAIR-i 0 and recall 1
    assert "red box on it" in rep["text"]
    png = PILImage.open(io.BytesIO(base64.b64decode(rep["image_png_b64"])))
    assert png.size == (W, H)
    ann = image_to_array(rig.out["annotated"][-1])
    rgb = image_to_array(dict(msgs)["/camera/color/image_raw"])
    assert ann.shape == rgb.shape and (ann != rgb).any()


def test_describe_before_any_frame_says_so():
    rig = Rig()
    fut = rig.bus.call_async("/vlm/describe", {})
    rig.bus.spin_until(fut.done, timeout=1.0, wall_timeout=10.0)
    assert "not received" in fut.result()["text"] and fut.result()["objects"] == []


def test_jumping_object_requests_a_scan():
    scene = syn.demo_scene()
    rig = Rig(scene=scene)
    rig.frame(POSES[0])
    assert rig.out["scan"] == []
    moved = copy.deepcopy(scene)
    moved.objects[0]["position"][1] += 0.5  # the table appears 0.5 m away from where it just was
    moved.objects[1]["position"][1] += 0.5  # (with its box)
    rig.frame(POSES[0], syn.frame_messages(moved, rig.t + 0.2, POSES[0], K, W, H, T_BC))
    assert {s["object_id"] for s in rig.out["scan"]} == {"table_1", "box_1"}
    assert "jumped" in rig.out["scan"][0]["reason"]


def test_an_identical_frame_resends_detections_without_rerunning_the_pipeline():
    """A robot standing still: the same pose and pixels again are not perceived again (frames_repeated),
    but detections still go out under the new stamp; a changed picture from the same pose is perceived."""
    rig = Rig()
    rig.frame(POSES[0])
    runs = rig.node.pipeline.run
    calls = []
    rig.node.pipeline.run = lambda f: (calls.append(f.stamp), runs(f))[1]
    rig.frame(POSES[0])
    assert rig.node.frames_repeated == 1 and calls == []
    assert rig.out["detections"][-1]["stamp"] == pytest.approx(rig.t)
    assert rig.out["detections"][-1]["objects"] == rig.out["detections"][-2]["objects"]
    moved = copy.deepcopy(rig.scene)
    moved.objects[0]["position"][1] += 0.3
    rig.frame(POSES[0], syn.frame_messages(moved, rig.t + 0.2, POSES[0], K, W, H, T_BC))
    assert len(calls) == 1 and rig.node.frames_repeated == 1


def test_removed_object_goes_stale():
    scene = syn.demo_scene()
    rig = Rig(VlmConfig(stale_after=2), scene=scene)
    rig.frame(POSES[0])
    gone = copy.deepcopy(scene)
    gone.objects = [o for o in gone.objects if o["id"] != "chair_1"]
    for _ in range(2):
        rig.frame(POSES[0], syn.frame_messages(gone, rig.t + 0.2, POSES[0], K, W, H, T_BC))
    objs = {o["id"]: o for o in rig.out["objects"][-1]}
    assert objs["chair_1"]["stale"] and not objs["table_1"]["stale"]


def test_bad_input_is_dropped_without_crashing():
    rig = Rig()
    msgs = dict(syn.frame_messages(rig.scene, 0.2, POSES[0], K, W, H, T_BC))
    bad_depth = image_from_array(np.zeros((10, 10), np.float32), "32FC1", msgs["/camera/depth/image_raw"].header)
    bad_color = copy.copy(msgs["/camera/color/image_raw"])
    bad_color.encoding = "yuv422"
    for topic, msg in [("/tf", msgs["/tf"]), ("/camera/color/camera_info", msgs["/camera/color/camera_info"]),
                       ("/camera/color/image_raw", msgs["/camera/color/image_raw"]),
                       ("/camera/depth/image_raw", bad_depth),
                       ("/camera/segmentation/image_raw", msgs["/camera/segmentation/image_raw"]),
                       ("/camera/color/image_raw", bad_color), ("/sim/objects", String("{not json"))]:
        rig.bus.publish(topic, msg)
    while rig.bus.spin_once(max_wait=0.01):  # deliver everything queued
        pass
    assert rig.node.frames_processed == 0 and rig.bus.errors == []
    rig.frame(POSES[0])  # good frames still work afterwards
    assert rig.node.frames_processed == 1


def test_config_rejects_unknown_backend_with_choices():
    with pytest.raises(ValueError, match="choices: learned, models, oracle"):
        VLMNode(InProcBus(realtime_factor=None), VlmConfig(backend="magic"))


def test_memory_survives_restart(tmp_path):
    path = str(tmp_path / "objects.json")
    rig = Rig(VlmConfig(memory_path=path))
    for p in POSES:
        rig.frame(p)
    before = {o["id"]: o["position"] for o in rig.out["objects"][-1]}
    rig.node.destroy()
    bus2 = InProcBus(realtime_factor=None)
    got = []
    VLMNode(bus2, VlmConfig(memory_path=path))
    bus2.subscribe("/vlm/objects", String, lambda m: got.append(json.loads(m.data)), LATCHED_QOS)
    bus2.spin_until(lambda: bool(got), timeout=1.0, wall_timeout=10.0)
    assert {o["id"]: o["position"] for o in got[-1]} == before
