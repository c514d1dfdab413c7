"""Remembered furniture hides the floor behind it from the camera (issue N): a table top's slab, a cabinet's
box; the lidar sees only legs, so without this a search counted floor behind a table as seen."""
from __future__ import annotations

import numpy as np

from ten.config import TenConfig
from ten.isom import InterestMap
from ten.mapping import OccupancyMap
from ten.occluders import Occluders, top_of
from tests.test_search_units import K, RES, cam_pose


def _seen_after_one_frame(objects: dict) -> InterestMap:
    """A free 12 m map, camera 1.0 m up at the origin looking along +x (pitched level), one frame."""
    cfg = TenConfig()
    m = OccupancyMap(cfg, center=(0.0, 0.0), size=12.0)
    m.logodds[:] = -3.0
    occ = np.zeros(m.shape, bool)
    free = (m.logodds < cfg.free_threshold) & ~occ
    isom = InterestMap(m.shape, RES, m.origin, max_range=5.0)
    occl = Occluders().update(objects, m.shape, RES, m.origin)
    isom.update(free, occ, cam_pose(0.0, 0.0, 0.0, z=1.0), K, 320, [], frame_score=0.0, occluders=occl)
    return isom


def _table(label: str, solid_top: float = 0.75) -> dict:
    """0.8 m deep (x 0.5 to 1.3), 1.2 m wide, 0.75 m high, just in front of the camera."""
    return {"t": {"id": "t", "label": label, "position": [0.9, 0.0, solid_top / 2], "size": [0.8, 1.2, solid_top],
                  "yaw": 0.0}}


def test_a_table_top_hides_the_floor_just_behind_it_and_a_cabinet_everything_low_behind_it():
    bare = _seen_after_one_frame({})
    table = _seen_after_one_frame(_table("table"))
    cabinet = _seen_after_one_frame(_table("cabinet"))
    behind, far, under_near_edge = (2.3, 0.0), (4.9, 0.0), (0.6, 0.0)
    assert all(bare.seen[bare.cell(*p)] for p in (behind, far, under_near_edge))
    assert not table.seen[table.cell(*behind)]      # the line down to it crosses the top's slab
    assert table.seen[table.cell(*far)]             # over the top
    assert table.seen[table.cell(*under_near_edge)]  # under the top, between the legs
    assert not cabinet.seen[cabinet.cell(*behind)] and not cabinet.seen[cabinet.cell(*under_near_edge)]
    assert cabinet.seen[cabinet.cell(*far)]
    assert table.seen[table.cell(0.4, 0.1)] and cabinet.seen[cabinet.cell(0.4, 0.1)]  # in front: in view


def test_see_through_and_low_things_are_no_occluders_and_bad_boxes_are_skipped():
    o = Occluders().update({"c": {"id": "c", "label": "chair", "position": [1.6, 0, 0.45], "size": [0.5, 0.5, 0.9]},
                            "r": {"id": "r", "label": "rug", "position": [1.6, 1, 0.01], "size": [2, 2, 0.02]},
                            "n": {"id": "n", "label": "box", "position": [float("nan"), 0, 0], "size": [1, 1, 1]},
                            "s": {"id": "s", "label": "box", "position": [1, 2], "size": [1, 1, 1]}},
                           (240, 240), RES, (-6.0, -6.0))
    assert not o.tops.any()
    assert top_of({"position": [0, 0, 0.0], "size": [1, 1, 0.8]}) == 0.8       # a base at the floor
    assert abs(top_of({"position": [0, 0, 0.4], "size": [1, 1, 0.8]}) - 0.8) < 1e-9  # a box centre
    assert top_of({"position": [0, 0], "size": [1, 1, 1]}) is None


def test_the_grids_are_rebuilt_only_when_the_furniture_changes():
    o = Occluders()
    o.update(_table("table"), (240, 240), RES, (-6.0, -6.0))
    tops = o.tops
    o.update(_table("table"), (240, 240), RES, (-6.0, -6.0))
    assert o.tops is tops
    moved = _table("table")
    moved["t"]["position"] = [2.0, 0.0, 0.375]  # the table moved
    o.update(moved, (240, 240), RES, (-6.0, -6.0))
    assert o.tops is not tops and o.tops.max() > 0.7 and not o.solid.any()
