"""Where a sized target could still hide in a room (issue N): gaps narrower than it, seen obstacle faces and
solid furniture are no hiding place; a gap wide enough, or a cup-sized target, still is."""
from __future__ import annotations

import numpy as np

from ten.hiding import DEFAULT_HALF, half_width, hiding_places

RES, ORIGIN, SHAPE = 0.05, (0.0, 0.0), (80, 80)  # a 4 m x 4 m room


def _grids():
    """Room all free on the lidar map and all covered by the camera."""
    room = np.ones(SHAPE, bool)
    unknown = np.zeros(SHAPE, bool)
    free = np.ones(SHAPE, bool)
    seen = np.ones(SHAPE, bool)
    return room, unknown, free, seen


def _cells(x0: float, x1: float, y0: float, y1: float) -> tuple[slice, slice]:
    return slice(int(y0 / RES), int(y1 / RES)), slice(int(x0 / RES), int(x1 / RES))


def test_a_gap_narrower_than_a_chair_hides_no_chair_but_may_hide_a_cup():
    room, unknown, free, seen = _grids()
    unknown[_cells(1.0, 3.0, 1.0, 1.15)] = True  # a 15 cm strip the lidar never saw (behind a sofa)
    free[unknown] = False
    assert not hiding_places(room, unknown, free, seen, {}, "chair", RES, ORIGIN).any()
    assert hiding_places(room, unknown, free, seen, {}, "cup", RES, ORIGIN).any()


def test_a_gap_as_wide_as_a_chair_may_hide_one():
    room, unknown, free, seen = _grids()
    unknown[_cells(1.0, 2.0, 1.0, 1.6)] = True  # 60 cm x 1 m never seen
    free[unknown] = False
    hide = hiding_places(room, unknown, free, seen, {}, "chair", RES, ORIGIN)
    assert hide.any()
    assert not hide[_cells(2.5, 4.0, 0.0, 4.0)].any()  # only inside the gap


def test_floor_the_camera_missed_counts_even_when_the_lidar_saw_it():
    room, unknown, free, seen = _grids()
    seen[_cells(0.0, 1.0, 0.0, 1.0)] = False  # a corner in no frame (under the picture's edge)
    assert hiding_places(room, unknown, free, seen, {}, "chair", RES, ORIGIN)[_cells(0.0, 1.0, 0.0, 1.0)].any()


def test_solid_furniture_is_not_floor_but_a_table_keeps_what_is_under_it():
    room, unknown, free, seen = _grids()
    block = _cells(1.0, 2.0, 1.0, 2.0)
    unknown[block] = True  # its inside is never seen by the lidar
    free[block] = False
    cabinet = {"cab": {"label": "cabinet", "position": [1.5, 1.5, 0.4], "size": [1.0, 1.0, 0.8], "yaw": 0.0}}
    assert not hiding_places(room, unknown, free, seen, cabinet, "chair", RES, ORIGIN).any()
    table = {"t": {"label": "table", "position": [1.5, 1.5, 0.4], "size": [1.0, 1.0, 0.8], "yaw": 0.0}}
    assert hiding_places(room, unknown, free, seen, table, "chair", RES, ORIGIN).any()


def test_obstacles_beside_covered_floor_had_their_face_in_view():
    room, unknown, free, seen = _grids()
    wall = _cells(0.0, 4.0, 2.0, 2.1)
    free[wall] = False  # occupied: neither free nor unknown
    seen[wall] = False
    assert not hiding_places(room, unknown, free, seen, {}, "cup", RES, ORIGIN)[wall].any()


def test_unknown_categories_are_treated_as_small_and_bad_objects_are_skipped():
    assert half_width("zorblax") == DEFAULT_HALF
    assert half_width("Chair") > 0.15 and half_width("couch") == half_width("sofa")
    room, unknown, free, seen = _grids()
    bad = {"a": {"label": "cabinet", "position": [float("nan"), 1.0, 0.0], "size": [1, 1, 1]},
           "b": {"label": "sofa", "position": [1.0], "size": None}}
    assert not hiding_places(room, unknown, free, seen, bad, "chair", RES, ORIGIN).any()
