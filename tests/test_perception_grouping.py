"""nacbot-vision decisions after the network: fragments joined into instances, colour words, memory's uncertainty
from the backend's own threshold, and the bench's localisation matched by identity."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch

from vlmnode.config import VlmConfig
from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS
from vlmnode.learn.group import GroupParams, group
from vlmnode.memory import ObjectMemory, Observation

H, W = 60, 80
FX = 70.0  # px, focal length of the reduced image in these tests


def _out(regions: list[tuple[str, tuple[slice, slice]]]) -> dict[str, torch.Tensor]:
    """Network outputs whose argmax is `cls` over each region, background elsewhere."""
    cat = torch.zeros(1, len(CATEGORIES), H, W)
    cat[0, 0] = 5.0
    for cls, (ys, xs) in regions:
        cat[0, 0, ys, xs] = 0.0
        cat[0, CATEGORIES.index(cls), ys, xs] = 8.0
    return {"cat": cat, "colour": torch.zeros(1, len(COLOURS), H, W), "material": torch.zeros(1, len(MATERIALS), H, W),
            "centre": torch.zeros(1, H, W), "offset": torch.zeros(1, 2, H, W)}


def _rays() -> tuple[np.ndarray, np.ndarray]:
    return (np.arange(W) - W / 2) / FX, (np.arange(H) - H / 2) / FX


def _labels(insts) -> list[str]:
    return sorted(CATEGORIES[i.category] for i in insts)


def _seat_and_back(lower: str) -> tuple[dict, np.ndarray]:
    """A chair's back (rows 10-29) above a seat (rows 30-49) 0.3 m nearer: a depth step splits them."""
    depth = np.zeros((H, W), np.float32)
    depth[10:30, 20:50], depth[30:50, 20:50] = 2.3, 2.0
    return _out([("chair", (slice(10, 30), slice(20, 50))), (lower, (slice(30, 50), slice(20, 50)))]), depth


def test_touching_fragments_of_one_class_become_one_instance():
    out, depth = _seat_and_back("chair")
    assert _labels(group(out, GroupParams(merge_gap=0.0), depth)) == ["chair", "chair"]  # split at the step
    one = group(out, GroupParams(), depth, _rays())
    assert _labels(one) == ["chair"] and int(one[0].mask.sum()) >= 0.99 * 40 * 30  # (a step corner may drop)


def test_touching_regions_of_different_classes_stay_apart():
    out, depth = _seat_and_back("table")
    assert _labels(group(out, GroupParams(), depth, _rays())) == ["chair", "table"]


def _pair(cls: str, gap_m: float, z: float = 3.0) -> tuple[dict, np.ndarray]:
    """Two upright strips of `cls` at depth z whose inner edges are gap_m apart (background between)."""
    gap_px = int(round(gap_m * FX / z))
    a0 = W // 2 - gap_px // 2 - 6
    b0 = a0 + 6 + gap_px
    depth = np.zeros((H, W), np.float32)
    depth[5:55, a0:a0 + 6] = depth[5:55, b0:b0 + 6] = z
    return _out([(cls, (slice(5, 55), slice(a0, a0 + 6))), (cls, (slice(5, 55), slice(b0, b0 + 6)))]), depth


def test_a_doors_two_jambs_are_one_door_but_two_chairs_a_metre_apart_are_two():
    out, depth = _pair("door", 0.8)
    assert _labels(group(out, GroupParams(), depth)) == ["door", "door"]  # no rays: no bridging
    assert _labels(group(out, GroupParams(), depth, _rays())) == ["door"]
    out, depth = _pair("chair", 1.0)
    assert _labels(group(out, GroupParams(), depth, _rays())) == ["chair", "chair"]
    out, depth = _pair("chair", 0.1)
    assert _labels(group(out, GroupParams(), depth, _rays())) == ["chair"]  # legs of one chair


def _obs(uncertain: bool, conf: float = 0.75) -> Observation:
    pts = np.array([[1.0 + dx, 2.0, 0.4 + dz] for dx in (0, 0.1, 0.2) for dz in (0, 0.1, 0.2)])
    return Observation(label="chair", confidence=conf, position=pts.mean(0), uncertain=uncertain, points=pts,
                       mask_area=500, cam_pos=np.array([0.0, 0.0, 1.0]))


@pytest.mark.parametrize("flags,expect", [((True, True, False), True), ((False, False, True), False),
                                          ((False,), False), ((True,), True)])
def test_memory_keeps_the_backends_own_uncertainty(flags, expect, tmp_path):
    """Confidence 0.75 clears VlmConfig.threshold (0.65) but not learned's 0.85: the detection's own flag decides
    (by majority of its frames), and it survives a restart."""
    cfg = VlmConfig(backend="learned")
    mem = ObjectMemory(cfg, str(tmp_path / "m.json"))
    for i, u in enumerate(flags):
        mem.update([_obs(u)], float(i))
    (m,) = mem.objects.values()
    assert m.uncertain is expect and m.unsure == sum(flags)
    mem.save()
    again = ObjectMemory(cfg, str(tmp_path / "m.json"))
    assert again.objects[m.id].unsure == m.unsure and again.objects[m.id].uncertain is expect
    low = ObjectMemory(cfg)
    low.update([_obs(False, conf=0.5)], 0.0)
    assert all(o.uncertain for o in low.objects.values())  # a low mean confidence is unsure as before


def test_bench_localisation_by_identity_does_not_charge_a_wrong_label_as_distance():
    from agent.bench.perception import _match_gt
    chair = SimpleNamespace(id="chair_1", category="chair", seg_id=3, position=(1.0, 1.0, 0.5))
    door = SimpleNamespace(id="door_1", category="door", seg_id=4, position=(6.0, 1.0, 1.0))
    scene = SimpleNamespace(objects=[chair, door])
    m = SimpleNamespace(id="door_7", label="door", position=np.array([1.2, 1.0, 0.5]))  # a chair called door
    by_label = _match_gt([m], scene, by_id=False)
    by_identity = _match_gt([m], scene, by_id=False, votes={"door_7": {0: 50, 3: 400, 4: 10}})
    assert by_label[0] == pytest.approx(np.linalg.norm([4.8, 0.0, 0.5]))
    assert by_identity[0] == pytest.approx(0.2)
