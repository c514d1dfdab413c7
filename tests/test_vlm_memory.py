"""Object memory: fusion, association, stale flags, instability jumps, atomic persistence across SIGKILL."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from vlmnode.config import VlmConfig
from vlmnode.memory import ObjectMemory, Observation

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ob(label, pos, oid=None, size=(0.4, 0.4, 0.4), conf=0.9, area=500, attrs=()):
    return Observation(label=label, confidence=conf, position=np.array(pos, float), object_id=oid,
                       size=None if size is None else np.array(size, float), mask_area=area, attributes=list(attrs))


def test_models_mode_association_by_label_and_distance_gives_stable_ids():
    mem = ObjectMemory(VlmConfig(association_dist=0.5))
    r1 = mem.update([ob("chair", (1, 0, 0.4)), ob("chair", (3, 0, 0.4)), ob("table", (1.1, 0, 0.4))], 0.0)
    assert r1.ids == ["chair_1", "chair_2", "table_1"]
    r2 = mem.update([ob("chair", (3.1, 0.1, 0.4)), ob("chair", (1.05, 0, 0.4))], 1.0)
    assert r2.ids == ["chair_2", "chair_1"]
    assert mem.objects["chair_1"].count == 2 and mem.objects["chair_1"].last_seen == 1.0
    assert np.allclose(mem.objects["chair_1"].position, [1.025, 0, 0.4])
    r3 = mem.update([ob("chair", (5.0, 0, 0.4))], 2.0)  # too far from both: a new object
    assert r3.ids == ["chair_3"] and len(mem.objects) == 4


def test_oracle_ids_are_kept_and_confidence_sets_uncertain():
    mem = ObjectMemory(VlmConfig(threshold=0.65))
    mem.update([ob("box", (1, 1, 0.2), oid="box_7", conf=0.5)], 0.0)
    assert "box_7" in mem.objects and mem.objects["box_7"].uncertain
    mem.update([ob("box", (1, 1, 0.2), oid="box_7", conf=0.9)], 1.0)
    assert mem.objects["box_7"].confidence == pytest.approx(0.7) and not mem.objects["box_7"].uncertain


def test_point_cloud_box_fit_accumulates_views():
    mem = ObjectMemory(VlmConfig())
    rng = np.random.default_rng(1)
    front = np.column_stack([np.full(300, 2.0), rng.uniform(-0.5, 0.5, 300), rng.uniform(0, 1, 300)])
    side = np.column_stack([rng.uniform(2.0, 3.0, 300), np.full(300, 0.5), rng.uniform(0, 1, 300)])
    o1 = Observation("box", 0.9, front.mean(0), points=front, mask_area=300)
    mem.update([o1], 0.0)
    assert mem.objects["box_1"].position[0] == pytest.approx(2.0, abs=0.02)  # one face only
    o2 = Observation("box", 0.9, side.mean(0), points=side, mask_area=300)
    mem.update([o2], 1.0)
    m = mem.objects["box_1"]
    assert np.allclose(m.position[:2], [2.5, 0.0], atol=0.05) and np.allclose(m.size[:2], [1.0, 1.0], atol=0.08)
    assert not m.localised  # a size-less box round visible points never counts as localised


def test_object_expected_in_view_but_missing_becomes_stale_and_recovers():
    mem = ObjectMemory(VlmConfig(stale_after=3))
    mem.update([ob("box", (1, 1, 0.2), oid="box_1"), ob("cup", (5, 5, 0.2), oid="cup_1")], 0.0)
    for i in range(3):
        res = mem.update([], 1.0 + i, should_see=lambda m: m.id == "box_1")
    assert res.stale == ["box_1"] and mem.objects["box_1"].stale and not mem.objects["cup_1"].stale
    mem.update([ob("box", (1, 1, 0.2), oid="box_1")], 5.0, should_see=lambda m: True)
    assert not mem.objects["box_1"].stale
    assert mem.objects["cup_1"].misses == 1


def test_instability_jump_reported_above_eps_only():
    mem = ObjectMemory(VlmConfig(instability_eps=0.3))
    mem.update([ob("box", (1, 1, 0.2), oid="box_1")], 0.0)
    assert mem.update([ob("box", (1.2, 1, 0.2), oid="box_1")], 0.2).jumps == []
    jumps = mem.update([ob("box", (1.7, 1, 0.2), oid="box_1")], 0.4).jumps
    assert [j[0] for j in jumps] == ["box_1"] and jumps[0][1] == pytest.approx(0.5)


def test_memory_round_trip_and_corrupt_file_set_aside(tmp_path):
    path = str(tmp_path / "m" / "objects.json")
    mem = ObjectMemory(VlmConfig(), path)
    mem.update([ob("chair", (1, 0, 0.4), size=None, attrs=["red"]), ob("box", (2, 0, 0.2), oid="box_3")], 3.0)
    mem.save()
    again = ObjectMemory(VlmConfig(), path)
    assert set(again.objects) == {"chair_1", "box_3"}
    assert again.objects["chair_1"].attributes == ["red"] and again.objects["box_3"].last_seen == 3.0
    assert again.update([ob("chair", (4, 0, 0.4), size=None)], 4.0).ids == ["chair_2"]  # counters restored
    with open(path, "w") as f:
        f.write("{not json")
    empty = ObjectMemory(VlmConfig(), path)
    assert empty.objects == {} and os.path.exists(path + ".corrupt")


WRITER = r"""
import sys, numpy as np
from vlmnode.config import VlmConfig
from vlmnode.memory import ObjectMemory, Observation
path = sys.argv[1]
mem = ObjectMemory(VlmConfig(), path)
for i in range(40):
    mem.update([Observation("box", 0.9, np.array([i, 0, 0.2]), object_id=f"box_{i}",
                            size=np.array([0.2] * 3), mask_area=100)], float(i))
mem.save()
print("ready", flush=True)
i = 0
while True:  # keep rewriting (growing clouds make each write take a while) until killed
    i += 1
    mem.objects["box_0"].cloud = np.random.rand(20000, 3)
    mem.save()
"""


def test_no_object_lost_after_sigkill_during_writes(tmp_path):
    path = str(tmp_path / "objects.json")
    env = dict(os.environ, PYTHONPATH=ROOT)
    for delay in (0.05, 0.13, 0.31):
        p = subprocess.Popen([sys.executable, "-c", WRITER, path], stdout=subprocess.PIPE, env=env, cwd=ROOT)
        try:
            assert p.stdout.readline().strip() == b"ready"
            time.sleep(delay)
        finally:
            p.send_signal(signal.SIGKILL)
            p.wait()
        mem = ObjectMemory(VlmConfig(), path)
        assert len(mem.objects) == 40, f"objects lost after SIGKILL at {delay}s"
        with open(path) as f:
            json.load(f)
