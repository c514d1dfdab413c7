"""nacbot-vision's whole-instance classifier and size priors: deterministic training, the committed record,
priors from training scenes only, yaw from visible points, memory keeping a prior-size box fit."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
import torch
from safetensors.torch import load_file

from vlmnode.backends.learned import DEFAULT_WEIGHTS
from vlmnode.config import VlmConfig
from vlmnode.learn.classes import CATEGORIES
from vlmnode.learn.instance import N_CAT, N_FEATURES, load_classifier
from vlmnode.learn.priors import PRIORS, SizePriors, fit_yaw
from vlmnode.learn.scenes import TRAIN_SEED_MIN
from vlmnode.learn.train_instances import InstanceConfig, calibrate, decide, train_instances
from vlmnode.memory import ObjectMemory, Observation


def _feats(rng: np.random.Generator, n: int) -> dict:
    """Features whose first columns carry the label (plus noise): a learnable synthetic set."""
    y = rng.integers(0, 6, n)
    x = rng.normal(0, 1, (n, N_FEATURES)).astype(np.float32)
    x[np.arange(n), y] += 5.0
    return {"x": x, "y": y.astype(np.int64), "iou": np.full(n, 0.8, np.float32), "frame": np.arange(n)}


def _train(tmp_path, seed: int, name: str) -> tuple[dict, dict]:
    out = tmp_path / name
    out.mkdir()
    (out / "meta.json").write_text(json.dumps({"width": 16}))
    rng = np.random.default_rng(0)
    feats = {"train": _feats(rng, 600), "val": _feats(rng, 300)}
    meta = train_instances(InstanceConfig(seed=seed, out=str(out), epochs=20, batch=64, target_precision=0.9),
                           None, 40, None, None, log=lambda _m: None, feats=feats)
    return meta, load_file(str(out / "instance.safetensors"))


def test_same_seed_same_classifier_other_seed_other_and_it_learns(tmp_path):
    (ma, a), (_, b), (_, c) = _train(tmp_path, 0, "a"), _train(tmp_path, 0, "b"), _train(tmp_path, 1, "c")
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert any(not torch.equal(a[k], c[k]) for k in a if k.startswith("mlp"))
    v = ma["validation"]
    assert v["label_accuracy_objects"] > 0.8  # chance is 1/5
    assert v["verified_precision"] >= 0.9 and 0.0 < ma["temperature"] <= 3.0


def test_calibration_picks_the_lowest_threshold_meeting_the_precision():
    rng = np.random.default_rng(3)
    n = 400
    y = rng.integers(1, 4, n)
    conf = rng.uniform(0.3, 1.0, n)
    right = rng.uniform(0, 1, n) < conf  # right about as often as it is sure
    lab = np.where(right, y, (y % 3) + 1)
    p = np.full((n, N_CAT), 0.0)
    p[np.arange(n), lab] = conf
    p[:, 0] = (1 - conf) * 0.1
    thr, drop = calibrate(p, y, InstanceConfig(target_precision=0.95))
    got, c, dropped = decide(p, thr, drop)
    ver = (c >= thr) & ~dropped
    assert (got[ver] == y[ver]).mean() >= 0.95
    lower = (c >= thr - 0.05) & ~dropped
    assert (got[lower] == y[lower]).mean() < 0.95 or thr <= 0.3


@pytest.mark.skipif(not (DEFAULT_WEIGHTS / "instance.json").is_file(), reason="classifier not committed")
def test_committed_classifier_matches_its_record():
    """instance.json records a run of today's InstanceConfig defaults that beats the per-pixel votes and
    verifies labels right >= 98 % of the time on held-out training-range scenes; the weights are small."""
    import dataclasses
    with open(DEFAULT_WEIGHTS / "instance.json", encoding="utf-8") as f:
        meta = json.load(f)
    cfg = json.loads(json.dumps({k: v for k, v in dataclasses.asdict(InstanceConfig()).items()
                                 if k not in ("out", "features")}))
    assert meta["config"] == cfg and meta["categories"] == list(CATEGORIES) and meta["features"] == N_FEATURES
    v = meta["validation"]
    assert v["instances"] >= 400 and v["label_accuracy_matched"] >= 0.75
    assert v["label_accuracy_matched"] > v["votes_label_accuracy_matched"] + 0.1
    assert v["verified_precision"] >= 0.98 and v["objects_dropped"] <= 0.03
    if meta["config"]["proposals"]:  # geometric proposals: most are wall or clutter and dropped; what it names is right
        pr = v["proposals"]
        assert pr["n"] >= 200 and pr["matched"] >= 20 and pr["background_dropped"] >= 0.8
        assert pr["verified_precision"] is None or pr["verified_precision"] >= 0.95
    assert (DEFAULT_WEIGHTS / "instance.safetensors").stat().st_size <= 2 * 2 ** 20
    net, _ = load_classifier(DEFAULT_WEIGHTS)
    p = net.probs(np.zeros((2, N_FEATURES), np.float32))
    assert p.shape == (2, N_CAT) and np.allclose(p.sum(1), 1.0, atol=1e-5)


def test_size_priors_come_from_training_scenes_and_only_tight_ones_are_used():
    from agent.training.size_priors import PRIOR_SEEDS, size_priors
    with open(PRIORS, encoding="utf-8") as f:
        table = json.load(f)
    assert table["seeds"][0] >= TRAIN_SEED_MIN and table["seeds"][0] == PRIOR_SEEDS[0]
    few = size_priors(PRIOR_SEEDS[0], 2)["priors"]  # seeds inside the committed table's range
    for c, v in few.items():
        assert np.all(np.asarray(table["priors"][c]["lo"]) <= np.asarray(v["lo"]) + 1e-9), c
        assert np.all(np.asarray(table["priors"][c]["hi"]) >= np.asarray(v["hi"]) - 1e-9), c
    pri = SizePriors()
    assert pri.size("door") is not None and pri.size("window") is not None and pri.size("chair") is not None
    assert pri.size("table") is None and pri.size("box") is None and pri.size("unheard_of") is None


def test_yaw_from_visible_points_lies_along_the_longer_side():
    rng = np.random.default_rng(0)
    wall = np.column_stack([rng.uniform(-0.45, 0.45, 200), rng.normal(3.0, 0.01, 200)])  # a door along x
    assert abs(math.remainder(fit_yaw(wall, np.array([0.9, 0.12, 2.1])), math.pi)) < 1e-6
    along_y = wall[:, ::-1]
    assert abs(abs(fit_yaw(along_y, np.array([0.9, 0.12, 2.1]))) - math.pi / 2) < 1e-6
    tilted = wall @ np.array([[math.cos(0.6), math.sin(0.6)], [-math.sin(0.6), math.cos(0.6)]])
    assert abs(fit_yaw(tilted, np.array([0.9, 0.12, 2.1])) - 0.6) < 0.05  # not near the axes: kept
    assert abs(fit_yaw(wall, np.array([0.12, 0.9, 2.1])) - math.pi / 2) < 1e-6 or \
        abs(fit_yaw(wall, np.array([0.12, 0.9, 2.1])) + math.pi / 2) < 1e-6  # longer side across: turned


def test_a_sizeless_sighting_leaves_the_box_fit():
    from vlmnode.boxfit import AxisEvidence, TIER_FULL
    mem = ObjectMemory(VlmConfig())
    ev = AxisEvidence(0.0, np.array([0.99, -0.01, 0.44]), np.array([1.01, 0.01, 0.46]),
                      np.array([1.0, 0.0, 0.45]), np.full(3, TIER_FULL), np.ones(3))
    sized = Observation("chair", 0.95, np.array([1.0, 0.0, 0.45]), size=np.array([0.46, 0.46, 0.9]),
                        evidence=ev, mask_area=500)
    mem.update([sized], 0.0)
    m = mem.objects["chair_1"]
    assert m.localised and m.fusion is not None
    cloud = np.column_stack([np.full(50, 1.3), np.linspace(-0.2, 0.2, 50), np.linspace(0, 0.9, 50)])
    mem.update([Observation("chair", 0.7, cloud.mean(0), uncertain=True, points=cloud, mask_area=400)], 1.0)
    assert m.count == 2 and m.fusion is not None and m.localised
    assert np.allclose(m.position, [1.0, 0.0, 0.45], atol=1e-6)
