"""SimNode + VLMNode on one bus: localisation vs scene ground truth, "what do you see" vs the segmentation."""
from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("sim.node")

from agent.core.bus import InProcBus  # noqa: E402
from agent.core.msgs import Image, String, image_to_array  # noqa: E402
from vlmnode.config import VlmConfig  # noqa: E402
from vlmnode.describe import mentioned  # noqa: E402
from vlmnode.node import VLMNode  # noqa: E402


def test_sim_and_vlm_localise_and_describe_what_is_in_view():
    from sim.node import SimNode
    from sim.testing import shared_world
    world = shared_world("demo")
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, world.scene, world=world, start=world.scene.start)
    vlm = VLMNode(bus, VlmConfig())
    segs: dict[float, np.ndarray] = {}
    depths: dict[float, np.ndarray] = {}
    objs = []
    bus.subscribe("/camera/segmentation/image_raw", Image,
                  lambda m: segs.__setitem__(round(m.header.stamp.to_sec(), 6), image_to_array(m).copy()))
    bus.subscribe("/camera/depth/image_raw", Image,
                  lambda m: depths.__setitem__(round(m.header.stamp.to_sec(), 6), image_to_array(m).copy()))
    bus.subscribe("/vlm/objects", String, lambda m: objs.append(json.loads(m.data)))
    try:
        assert bus.spin_until(lambda: vlm.frames_processed >= 3, timeout=5.0, wall_timeout=120.0)
        assert bus.errors == []
        gt = {o.id: o for o in world.scene.objects}
        mem = {o["id"]: o for o in objs[-1]}
        assert mem, "nothing localised"
        errs = {oid: float(np.linalg.norm(np.array(o["position"]) - gt[oid].position)) for oid, o in mem.items()}
        fully = [oid for oid in errs if errs[oid] < 0.02]
        assert len(fully) >= 0.7 * len(errs), errs  # most objects within 2 cm
        assert all(o["label"] == gt[oid].category for oid, o in mem.items())
        fut = bus.call_async("/vlm/describe", {})
        bus.spin_until(fut.done, timeout=1.0, wall_timeout=10.0)
        rep = fut.result()
        seg, depth = segs[round(rep["stamp"], 6)], depths[round(rep["stamp"], 6)]
        in_range = (depth > 0) & (depth <= vlm.cfg.max_depth)  # in view = within sensing range
        ids, counts = np.unique(seg[in_range], return_counts=True)
        lut = world.scene.by_seg_id()
        visible = {gt[lut[i]].category for i, c in zip(ids, counts) if i in lut and c >= vlm.cfg.min_mask_px}
        named = set(mentioned(rep["text"], sorted({o.category for o in world.scene.objects})))
        assert named and named <= visible  # never an object that is not in view
        assert named == visible, rep["text"]
    finally:
        vlm.destroy()
        sim.destroy()


def test_perception_bench_reports_all_keys_on_one_scene():
    from agent.bench.perception import run_perception_bench
    rep = run_perception_bench(scenes=("demo",), backend="oracle", poses_per_scene=1)
    for k in ("localisation_error_cm", "mask_iou", "label_accuracy", "chair_i", "recall", "by_scene", "total_ms"):
        assert k in rep, k
    assert rep["mask_iou"] == 1.0 and rep["label_accuracy"] == 1.0 and rep["chair_i"] == 0.0
    demo = rep["by_scene"]["demo"]
    assert demo["passive"]["frames"] == 3 and demo["frames"] == 3 + demo["active_frames"]
    assert rep["localisation_error_cm_median"] < 2.0
    for k in ("localisation_error_cm", "localisation_error_cm_localised", "objects_not_localised", "objects"):
        assert k in rep["passive"] and k in demo["passive"], k
    # the active step looked again at what the passive views left unlocalised
    assert rep["objects_not_localised"] <= rep["passive"]["objects_not_localised"]


def test_ablations_without_masks_or_verification_change_what_memory_holds():
    """Thesis Table 5.1 switches: boxes instead of masks localise worse; no verification keeps nothing uncertain."""
    from agent.bench.perception import run_perception_bench
    full = run_perception_bench(scenes=("demo",), backend="oracle", poses_per_scene=1)
    boxes = run_perception_bench(scenes=("demo",), backend="oracle", poses_per_scene=1,
                                 cfg=VlmConfig(use_masks=False))
    assert boxes["mask_iou"] < full["mask_iou"]                     # a box is not the object's outline
    assert boxes["localisation_error_cm_median"] > full["localisation_error_cm_median"] + 2.0
    from sim.world import World
    from vlmnode.backends import make_backend
    from vlmnode.frame import Frame
    from vlmnode.memory import ObjectMemory
    from vlmnode.pipeline import Pipeline
    from agent.core.geometry import planar
    w = World("demo")
    try:
        rgb, depth, seg = w.render()
        frame = Frame(0.0, rgb, depth, w.K, planar(*w.pose) @ w.T_base_camera, seg)
        for verify in (True, False):
            cfg = VlmConfig(verify=verify, threshold=1.01)              # nothing passes the full pipeline's check
            be = make_backend("oracle", cfg)
            be.set_scene_objects(w.scene.objects_json()["objects"])
            res = Pipeline(cfg, be, ObjectMemory(cfg)).run(frame)
            assert res.detections
            assert all(d.uncertain for d in res.detections) == verify
    finally:
        w.close()
