"""Route directions: plan -> steps, Table VI, the place classifier and mismatch handling on synthetic maps."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ten.behaviour import View
from ten.config import TenConfig
from ten.costmap import build_costmap
from ten.mapping import OccupancyMap
from ten.places import classify, dominant_axis, intersection_types, snap_heading
from ten.route import PlanError, RouteBehaviour, plan_steps

RES = 0.05


def corridor_map(branches=(), length=12.0, width=2.0, door=None) -> OccupancyMap:
    """Known map: a hallway along +x from x=0 to ``length`` (y in [-w/2, w/2]); branches (x0, x1, side) 2 m long."""
    cfg = TenConfig()
    m = OccupancyMap(cfg, center=(6.0, 0.0), size=20.0)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * RES + m.origin[1], (np.arange(W) + 0.5) * RES + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    free = (X > 0) & (X < length) & (np.abs(Y) < width / 2)
    for x0, x1, side in branches:
        sgn = 1 if side == "left" else -1
        free |= (X > x0) & (X < x1) & (sgn * Y > 0) & (sgn * Y < width / 2 + 3.0)
    if door is not None:
        x0, x1, side = door
        sgn = 1 if side == "left" else -1
        free |= (X > x0) & (X < x1) & (sgn * Y > 0) & (sgn * Y < width / 2 + 2.0)
    wall = ~free & (np.abs(Y) < 6) & (X > -1) & (X < length + 1)
    L = np.zeros((H, W), np.float32)
    L[free] = -3.0
    L[wall] = 3.0
    m.logodds = L
    return m


def view_at(m: OccupancyMap, x, y, yaw, busy=None, t=0.0) -> View:
    cm = build_costmap(m.occupied(), m.resolution, m.origin, m.cfg, m.unknown())
    return View(t, (x, y, yaw), m, cm, {}, busy)


def test_plan_steps_follow_the_llm_representation():
    s = plan_steps(["int-R", "forward", "int-R", "right", "goal-R"])  # "turn right at the second corner"
    assert [(x.kind, x.side, x.passes) for x in s] == [("turn", "right", 1, ), ("goal", "right", 0)]
    s = plan_steps(["int-L", "forward", "int-L", "forward", "int-L", "left", "goal-F"])  # third corner
    assert s[0].kind == "turn" and s[0].side == "left" and s[0].passes == 2
    s = plan_steps(["turn-around", "forward", "end", "goal-F"])
    assert [x.kind for x in s] == ["back", "end", "goal"]
    s = plan_steps(["forward", "end", "right", "goal-L"])
    assert (s[0].kind, s[0].side) == ("end", "right") and (s[1].kind, s[1].side) == ("goal", "left")
    assert plan_steps(["elbow", "either", "goal-L"])[0].side == "either"
    assert plan_steps(["forward", "change-floor", "goal-F"])[-1].kind == "unsupported"
    with pytest.raises(PlanError, match="unknown plan concept 'sideways'"):
        plan_steps(["sideways"])
    with pytest.raises(PlanError):
        RouteBehaviour(["forward", "?"], TenConfig())


def test_table_vi():
    assert intersection_types(True, True, False, False) == ("hallway", "int-B")
    assert intersection_types(False, True, False, True) == ("int-R", "end", "int-B", "elbow")
    assert intersection_types(True, True, True, True) == ("int-L", "int-R", "int-B")
    assert "end" in intersection_types(False, True, False, False)


def test_classifier_sees_branches_not_doors():
    cfg = TenConfig()
    m = corridor_map(branches=[(5.0, 7.0, "left")], door=(2.5, 3.4, "right"))
    free = m.logodds < cfg.free_threshold
    mid = classify(free, RES, m.origin, 2.0, 0.0, 0.0, cfg)
    assert mid.directions(cfg) == (True, True, False, False)  # hallway, door ahead on the right is no branch
    assert mid.right and not mid.openings("right", cfg.route_branch_width)
    assert any(3.5 < (a + b) / 2 < 4.5 for a, b in mid.openings("left", cfg.route_branch_width))  # branch ahead
    at = classify(free, RES, m.origin, 6.0, 0.0, 0.0, cfg)
    assert at.types(cfg) == ("int-L", "int-B")
    end = classify(free, RES, m.origin, 11.5, 0.0, 0.0, cfg)
    assert end.directions(cfg)[0] is False and "end" in end.types(cfg)


def test_dominant_axis_snaps_a_skewed_heading_to_the_hallway():
    m = corridor_map()
    axis = dominant_axis(m.occupied(), RES, m.origin, 4.0, 0.0)
    assert axis is not None and min(axis, math.pi / 2 - axis) < math.radians(3)
    assert abs(snap_heading(math.radians(20), axis)) < math.radians(3)
    assert abs(abs(snap_heading(math.radians(170), axis)) - math.pi) < math.radians(3)


def _run_until_terminal(beh: RouteBehaviour, m, x, y, yaw, n=20):
    for i in range(n):
        a = beh.tick(view_at(m, x, y, yaw, t=0.2 * i))
        if a is not None and a.kind in ("fail", "succeed", "goto", "rotate"):
            return a
    return None


def test_mismatch_no_right_turn_before_the_end_stops_and_asks():
    m = corridor_map(branches=[(5.0, 7.0, "left")])
    beh = RouteBehaviour(["forward", "int-R", "right", "goal-F"], TenConfig())
    a = _run_until_terminal(beh, m, 11.6, 0.0, 0.0)
    assert a is not None and a.kind == "fail"
    assert a.message == "There was no right turn before the hallway ended; where should I go now?"
    beh = RouteBehaviour(["int-L", "forward", "int-L", "left", "goal-F"], TenConfig())
    beh.passed.append((6.0, 0.0))  # drove past the only left already
    a = _run_until_terminal(beh, m, 11.6, 0.0, 0.0)
    assert a.kind == "fail" and "no second left turn" in a.message


def test_turn_is_taken_at_the_branch_centre_after_a_majority():
    m = corridor_map(branches=[(5.0, 7.0, "left")])
    beh = RouteBehaviour(["int-L", "left", "goal-F"], TenConfig())
    acts = []
    for i in range(6):
        acts.append(beh.tick(view_at(m, 4.0, 0.0, 0.0, t=0.2 * i)))
        if acts[-1] is not None and "turning left here" in acts[-1].message:
            break
    turn = [a for a in acts if a is not None and "turning left here" in a.message]
    assert turn, [a.message for a in acts if a]
    assert acts[0].kind == "goto" and "turning" not in acts[0].message  # one frame is not enough
    g = turn[0].goal
    assert abs(g.x - 6.0) < 0.3 and abs(g.y) < 0.3
    # arrived there: the behaviour rotates to the new heading (+90 deg)
    a = beh.tick(view_at(m, 6.0, 0.0, 0.0, t=1.0))
    assert a.kind == "rotate" and abs(a.amount - math.pi / 2) < 0.05


def test_end_then_turn_and_goal_at_a_side_opening():
    m = corridor_map(branches=[(10.0, 12.0, "right")], length=12.0)
    beh = RouteBehaviour(["forward", "end", "right", "goal-F"], TenConfig())
    a = _run_until_terminal(beh, m, 11.0, 0.0, 0.0)
    assert a.kind == "rotate" and a.amount < -1.4  # turning right at the end
