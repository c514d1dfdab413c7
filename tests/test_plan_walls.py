"""Floor-plan walls in the costmap: a plan through never-seen space goes by the door, not through the wall."""
from __future__ import annotations

import numpy as np

from ten.config import TenConfig
from ten.costmap import CostmapBuilder, build_costmap
from ten.map_state import MapState
from ten.planning import astar
from ten.plan_walls import plan_wall_mask
from ten.rooms import RoomArea

RES, ORIGIN = 0.05, (0.0, 0.0)
# two rooms side by side, 4 m x 4 m each, sharing the wall x = 4; the door is at its north end (y 3.2-3.8)
WEST = RoomArea("west", "west room", np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]),
                [((4.0, 3.2), (4.0, 3.8))])
EAST = RoomArea("east", "east room", np.array([[4.0, 0.0], [8.0, 0.0], [8.0, 4.0], [4.0, 4.0]]),
                [((4.0, 3.2), (4.0, 3.8))])


def test_plan_wall_cells_lie_on_outlines_and_leave_the_door_open():
    m = plan_wall_mask([WEST, EAST], (80, 160), RES, ORIGIN)
    col = int(4.0 / RES)
    assert m[int(1.0 / RES), col] and m[int(2.0 / RES), col - 1]  # on the shared wall
    assert not m[int(3.5 / RES), col] and not m[int(3.5 / RES), col - 1]  # the door
    assert not m[int(2.0 / RES), int(2.0 / RES)]  # a room's middle


def test_a_plan_into_the_unseen_room_goes_by_its_door():
    cfg = TenConfig()
    occ = np.zeros((80, 160), bool)
    unknown = np.ones((80, 160), bool)
    unknown[:, :70] = False  # the west room is seen (free) up to x = 3.5; the wall and the east room are not
    start, goal = (int(1.0 / RES), int(2.0 / RES)), (int(1.0 / RES), int(6.0 / RES))
    walls = plan_wall_mask([WEST, EAST], occ.shape, RES, ORIGIN)
    blind = astar(build_costmap(occ, RES, ORIGIN, cfg, unknown).weights, start, goal)
    aware = astar(build_costmap(occ, RES, ORIGIN, cfg, unknown, walls).weights, start, goal)
    crossing = lambda p: p[np.abs(p[:, 1] - int(4.0 / RES)) <= 1][:, 0] * RES  # noqa: E731  (y where it crosses x = 4)
    assert crossing(blind).max() < 2.0  # straight through the wall the plan shows
    assert crossing(aware).min() >= 2.95  # through the door (3.2-3.8, its ends 0.2 m open)
    seen = unknown.copy()
    seen[:, :] = False  # once seen as free, the plan's wall is no obstacle (a plan can be wrong)
    assert crossing(astar(build_costmap(occ, RES, ORIGIN, cfg, seen, walls).weights, start, goal)).max() < 2.0


def test_incremental_costmap_with_plan_walls_equals_a_full_build():
    cfg = TenConfig()
    walls = plan_wall_mask([WEST, EAST], (80, 160), RES, ORIGIN)
    occ, unknown = np.zeros((80, 160), bool), np.ones((80, 160), bool)
    b = CostmapBuilder(cfg)
    b.build(occ, RES, ORIGIN, unknown, walls, 1)
    unknown[10:30, 60:100] = False
    occ[20, 80] = True
    inc = b.build(occ, RES, ORIGIN, unknown, walls, 1)
    full = build_costmap(occ, RES, ORIGIN, cfg, unknown, walls)
    assert np.array_equal(inc.weights, full.weights)


def test_map_state_builds_the_wall_mask_for_its_grid_from_the_plan():
    cfg = TenConfig()
    ms = MapState(cfg)
    assert ms.plan_walls() is None
    ms.set_plan_rooms([WEST, EAST])
    ms.integrate_scan((2.0, 2.0, 0.0), (2.0, 2.0, 0.0), 0.0, 0.1, np.full(4, 1.0), 0.1, 3.5)
    m = ms.plan_walls()
    assert m is not None and m.shape == ms.map.shape and m.any()
    assert ms.plan_walls() is m  # kept while plan and grid are unchanged
