"""Learned perception (nacbot-vision): training-seed guard, colour+depth only on the bus, honest labels,
detections on real SAPIEN renders, rooms from the floor plan."""
from __future__ import annotations

import json

import numpy as np
import pytest

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import CameraInfo, Header, String, TFMessage, Time, image_from_array
from agent.core.geometry import point_in_polygon
from vlmnode.backends.learned import PERCEPTION, UNKNOWN, LearnedBackend, weights_present
from vlmnode.config import VlmConfig
from vlmnode.frame import Frame
from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS
from vlmnode.learn.group import Instance
from vlmnode.learn.model import INPUT_HW
from vlmnode.learn.data import RenderConfig
from agent.training.perception_scenes import training_spec
from vlmnode.learn.scenes import TRAIN_SEED_MIN, check_training_seed
from vlmnode.learn.train import TrainConfig
from vlmnode.node import VLMNode
from agent.core.geometry import planar
from vlmnode.synthetic import _tf

needs_weights = pytest.mark.skipif(not weights_present(), reason="nacbot-vision weights not committed")


@pytest.mark.parametrize("seed", [0, 1, 2, 999_999, -5, "office", True])
def test_trainer_refuses_held_out_seeds(seed):
    with pytest.raises(ValueError, match="1,000,000"):
        check_training_seed(seed)
    with pytest.raises(ValueError, match="1,000,000"):
        TrainConfig(render=RenderConfig(first_seed=seed))


def test_training_scenes_keep_the_generated_layout():
    from sim.gen import generate_spec
    spec, base = training_spec(TRAIN_SEED_MIN + 3), generate_spec(TRAIN_SEED_MIN + 3)
    assert spec == training_spec(TRAIN_SEED_MIN + 3)  # reproducible
    assert [e["id"] for e in spec["objects"]] == [e["id"] for e in base["objects"]]
    assert spec["walls"] == base["walls"] and spec["doors"] == base["doors"]
    # the variation is real: some attributes or categories differ from the plain generated scene
    assert any(a != b for a, b in zip(spec["objects"], base["objects"]))


def test_training_scenes_vary_proportions_but_not_known_sizes_and_stay_varied():
    """size_jitter varies the generated furniture's axes within [1/1.2, 1.2], never a category whose size the run
    time takes as known; a substitution that leaves an object off its support is put back, not the whole scene."""
    from sim.gen import generate_spec
    from agent.training.perception_scenes import FIXED_SIZE
    varied = 0
    for seed in range(TRAIN_SEED_MIN, TRAIN_SEED_MIN + 12):
        plain, spec, base = training_spec(seed), training_spec(seed, size_jitter=0.2), generate_spec(seed)
        assert spec["name"] == plain["name"] == f"train:{seed}"  # neither fell back to the plain generated scene
        assert spec["walls"] == base["walls"]
        assert [e["id"] for e in spec["objects"]] == [e["id"] for e in base["objects"]]
        for e, b, p in zip(spec["objects"], base["objects"], plain["objects"]):
            if e["category"] != b["category"] or "size" not in b:
                continue
            r = np.asarray(e["size"]) / np.asarray(b["size"])
            if e["category"] in FIXED_SIZE:
                assert e["size"] == b["size"], e["id"]
            else:
                assert np.all((r > 1 / 1.2 - 0.01) & (r < 1.2 + 0.01)), (e["id"], r)
                varied += bool(np.any(np.abs(r - 1) > 0.02))
            assert e["attributes"] == p["attributes"]  # the other variation is the same draw
    assert varied > 60


def _frame(mask_px: np.ndarray, depth: float = 2.0) -> Frame:
    H, W = 240, 320
    k = np.array([[250.0, 0, 159.5], [0, 250.0, 119.5], [0, 0, 1]])
    return Frame(0.0, np.zeros((H, W, 3), np.uint8), np.full((H, W), depth, np.float32), k, np.eye(4))


def _instance(cls: str, p: float, colour: str = "red", pc: float = 0.9) -> Instance:
    h, w = INPUT_HW
    m = np.zeros((h, w), bool)
    m[40:70, 60:100] = True
    probs = np.full(len(CATEGORIES), (1 - p) / (len(CATEGORIES) - 2))
    probs[0] = 0.0
    probs[CATEGORIES.index(cls)] = p
    cp = np.full(len(COLOURS), (1 - pc) / (len(COLOURS) - 1))
    cp[COLOURS.index(colour)] = pc
    return Instance(m, CATEGORIES.index(cls), p, probs, cp, np.full(len(MATERIALS), 1 / len(MATERIALS)))


@needs_weights
def test_unknown_or_unsure_is_never_a_confident_label():
    be = LearnedBackend(VlmConfig(backend="learned"))
    f = _frame(None)
    sure, unsure, other = be.to_detections([_instance("chair", 0.99), _instance("chair", 0.4, pc=0.25),
                                            _instance("other", 0.9)], f)
    assert (sure.label, sure.uncertain, sure.attributes) == ("chair", False, ["red"])
    assert sure.mask.shape == (240, 320) and sure.mask.sum() == 60 * 80  # scaled back to the camera's size
    assert unsure.uncertain and unsure.label == "chair" and unsure.attributes == []  # colour too unsure too
    assert other.label == UNKNOWN and other.uncertain


def test_room_from_floor_plan_polygon():
    sq = [[0, 0], [4, 0], [4, 3], [0, 3]]
    assert point_in_polygon(1.0, 1.0, sq) and not point_in_polygon(5.0, 1.0, sq)


def _messages(world, pose, t):
    rgb, depth, _seg = world.render(pose)
    hdr = Header(stamp=Time.from_sec(t), frame_id="camera_link")
    info = CameraInfo(header=hdr, height=rgb.shape[0], width=rgb.shape[1],
                      k=[float(v) for v in world.K.ravel()])
    tf = TFMessage([_tf("map", "odom", t, np.eye(4)), _tf("odom", "base_link", t, planar(*pose)),
                    _tf("base_link", "camera_link", t, world.T_base_camera)])
    return [("/tf", tf), ("/camera/color/camera_info", info),
            ("/camera/color/image_raw", image_from_array(rgb, "rgb8", hdr)),
            ("/camera/depth/image_raw", image_from_array(depth, "32FC1", hdr))]


@needs_weights
def test_vlmnode_learned_sees_from_colour_and_depth_only():
    """On the bus the learned VLMNode takes no ground truth; fed real SAPIEN frames it reports regions, names
    as verified only what is in view (checked against the render's segmentation, which only this test reads)
    and takes rooms from /map/rooms."""
    from sim.floorplan import floor_plan
    from sim.testing import shared_world
    world = shared_world("demo")
    bus = InProcBus(realtime_factor=None)
    node = VLMNode(bus, VlmConfig(backend="learned"))
    for topic in ("/camera/color/image_raw", "/camera/depth/image_raw", "/camera/color/camera_info", "/tf",
                  "/map/rooms"):
        assert bus.has_subscribers(topic), topic
    for topic in ("/camera/segmentation/image_raw", "/sim/objects"):
        assert not bus.has_subscribers(topic), topic
    bus.publish("/map/rooms", String(json.dumps(floor_plan(world.scene))), LATCHED_QOS)
    dets = []
    bus.subscribe("/vlm/detections", String, lambda m: dets.append(json.loads(m.data)))
    # views of the demo scene facing its table and chairs
    objs = [o for o in world.scene.objects if o.category in ("table", "chair", "sofa")]
    seen, wrong = 0, []
    for i, o in enumerate(objs[:3]):
        pose = None
        for r in (1.6, 2.0, 2.4):
            for a in np.linspace(-np.pi, np.pi, 12, endpoint=False):
                x, y = o.position[0] + r * np.cos(a), o.position[1] + r * np.sin(a)
                try:
                    world.set_pose(x, y, float(np.arctan2(o.position[1] - y, o.position[0] - x)))
                except ValueError:
                    continue
                pose = world.pose
                break
            if pose:
                break
        assert pose is not None
        n = node.frames_processed
        for topic, msg in _messages(world, pose, 0.2 * (i + 1)):
            bus.publish(topic, msg)
        bus.spin_until(lambda: node.frames_processed > n, timeout=1.0, wall_timeout=60.0)
        assert node.frames_processed == n + 1 and bus.errors == []
        objs_now = dets[-1]["objects"]
        assert dets[-1]["perception"] == PERCEPTION
        _rgb, depth, seg = world.render(pose)
        ids, counts = np.unique(seg[(depth > 0) & (depth <= 8.0)], return_counts=True)
        visible = {w.category for w in world.scene.objects if counts[ids == w.seg_id].sum() >= 30}
        # never a confident wrong label: whatever it names as verified is really in view
        wrong += [d["label"] for d in objs_now if not d["uncertain"] and d["label"] not in visible]
        seen += len(objs_now)
    assert seen >= 2, "the learned backend should report regions in these views (verified or uncertain)"
    assert wrong == [], wrong
    d = node._describe()
    assert "perception: nacbot-vision, learned from simulated scenes" in d["text"]
    rooms = {o["room"] for o in json.loads(json.dumps(node.memory.to_json()))}
    assert rooms & {r.name for r in world.scene.rooms}, rooms


@needs_weights
def test_committed_weights_match_the_default_training_run():
    """meta.json records an uncut run of today's TrainConfig defaults, its validation and a size <= 30 MB."""
    import dataclasses
    from vlmnode.backends.learned import DEFAULT_WEIGHTS
    with open(DEFAULT_WEIGHTS / "meta.json", encoding="utf-8") as f:
        meta = json.load(f)
    cfg = json.loads(json.dumps({k: v for k, v in dataclasses.asdict(TrainConfig()).items()
                                 if k not in ("out", "cache", "max_minutes", "resume")  # max_minutes: a safety stop
                                 and not (k == "restarts" and not v)}))  # a run without restarts does not list them
    assert {k: v for k, v in meta["config"].items() if k != "max_minutes"} == cfg
    assert meta["cut_by_max_minutes"] is False and meta["steps"] == cfg["steps"]
    assert meta["total_minutes"] <= 45.0
    assert (DEFAULT_WEIGHTS / "model.safetensors").stat().st_size <= 30 * 2 ** 20
    v = meta["validation"]
    assert v["instances"] > 0 and 0.0 < v["recall_iou50"] <= 1.0 and 0.0 < v["label_accuracy"] <= 1.0
    assert meta["data"]["seeds"][0] >= TRAIN_SEED_MIN
    from sim.config import SimConfig  # trained around the run-time camera mount (recorded with its units)
    mount = meta["config"]["render"]["mount"]
    assert (mount["cam_z_m"], mount["pitch_deg"]) == (SimConfig().cam_z, SimConfig().cam_pitch_deg)
    assert 0 < mount["low_share"] < 0.5 and meta["config"]["render"]["fixed_last"] == meta["config"]["val_scenes"]
