"""A map sized to the building (TenConfig.map_fit): the floor plan known at the first scan bounds the grid."""
from __future__ import annotations

import json
import logging

import numpy as np
import pytest

from agent.core.msgs import String
from ten.config import TenConfig
from ten.map_state import MapState
from ten.perception_inputs import PerceptionIntake
from ten.robot_state import RobotState

PLAN = [{"name": "office", "id": "office_1", "polygon": [[0, -1], [22, -1], [22, 14], [0, 14]]},
        {"name": "hall", "id": "hall", "polygon": [[0, 14], [6, 14], [6, 16], [0, 16]]}]


def _scan(maps: MapState, pose=(1.0, 5.0, 0.0)) -> None:
    maps.integrate_scan(pose, pose, 0.0, np.pi / 180, np.full(360, 2.0, np.float32), 0.12, 3.5)


def _fed(cfg: TenConfig, plan=PLAN) -> MapState:
    maps = MapState(cfg)
    PerceptionIntake(cfg, RobotState(), maps, logging.getLogger("t")).on_rooms(String(json.dumps(plan)))
    return maps


def test_plan_before_the_first_scan_sizes_the_map():
    """Plan box 22 x 17 m + 2 m a side -> a 26 m square (0.42 of the 40 m grid's cells) holding all of it."""
    maps = _fed(TenConfig())
    _scan(maps)
    m = maps.map
    assert m.shape == (520, 520)
    x0, y0 = m.origin
    x1, y1 = x0 + m.shape[1] * m.resolution, y0 + m.shape[0] * m.resolution
    assert x0 <= -2.0 + 1e-9 and y0 <= -3.0 + 1e-9 and x1 >= 24.0 - 1e-9 and y1 >= 18.0 - 1e-9
    assert abs(x0 / m.resolution - round(x0 / m.resolution)) < 1e-6  # cells stay on the 5 cm grid
    assert maps.outside(23.0, 17.0, None) is None and "outside my map" in maps.outside(30.0, 5.0, None)
    assert (m.logodds != 0).any()  # the scan landed in it


def test_robot_outside_the_plan_is_kept_on_the_map():
    maps = _fed(TenConfig())
    _scan(maps, pose=(-5.0, 5.0, 0.0))
    assert maps.outside(-6.9, 5.0, None) is None and maps.map.shape[0] == 620


@pytest.mark.parametrize("cfg,plan,side", [
    (TenConfig(map_fit=False), PLAN, 800),  # ablation: the old 40 m square round the robot
    (TenConfig(), [{"name": "x", "id": "x", "polygon": [[0, 0], [60, 0], [60, 5]]}], 800),  # bigger: map_size caps it
    (TenConfig(), [], 800),  # no plan
])
def test_fallback_to_map_size(cfg, plan, side):
    maps = _fed(cfg, plan)
    _scan(maps)
    assert maps.map.shape == (side, side) and maps.map.origin == pytest.approx((1.0 - 20.0, 5.0 - 20.0))


def test_a_plan_after_the_map_changes_nothing_and_bad_config_is_refused():
    maps = MapState(TenConfig())
    _scan(maps)
    PerceptionIntake(TenConfig(), RobotState(), maps, logging.getLogger("t")).on_rooms(String(json.dumps(PLAN)))
    assert maps.plan_bounds is None and maps.map.shape == (800, 800)
    for bad in ({"map_fit": 1}, {"map_fit_margin": -1.0}, {"map_fit_margin": float("inf")}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            TenConfig(**bad).validate()
