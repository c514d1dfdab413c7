"""TEN units: costmap, log-odds mapping, map files, smoothing, TEB, goal poses, safety rules, recovery, primitives."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ten.config import TenConfig
from ten.costmap import CostmapBuilder, build_costmap
from ten.goals import object_goal_candidates, standoff_candidates
from ten.mapio import load_map, save_map
from ten.mapping import OccupancyMap
from ten.planning import astar
from ten.primitives import Primitive, approach, from_motion
from ten.recovery import ProgressMonitor, Recovery
from ten.safety import SafetyFilter
from ten.smoothing import resample, shortcut, smooth_path
from ten.teb import TebPlanner

CFG = TenConfig()


def _room(h=80, w=120):
    occ = np.zeros((h, w), bool)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = True
    return occ


def test_incremental_costmap_equals_a_full_rebuild():
    """Scans that change a few cells: the windowed rebuild gives exactly the full build's arrays."""
    rng = np.random.default_rng(3)
    occ, unk = _room(200, 260), np.ones((200, 260), bool)
    b = CostmapBuilder(CFG)
    b.build(occ, 0.05, (0.0, 0.0), unk)
    for step in range(6):
        r, c = rng.integers(10, 190), rng.integers(10, 250)
        unk[max(r - 30, 0):r + 30, max(c - 30, 0):c + 30] = False       # a scan clears unknown...
        occ[r:r + 3, c:c + 8] = True                                     # ...adds an obstacle
        if step % 2:
            occ[rng.integers(0, 200), :] = False                         # ...and clears a stripe
        inc = b.build(occ, 0.05, (0.0, 0.0), unk)
        full = build_costmap(occ, 0.05, (0.0, 0.0), CFG, unk)
        assert np.array_equal(inc.dist, full.dist)
        assert np.array_equal(inc.weights, full.weights)
    assert b.stats["incremental"] == 6 and b.stats["full"] == 1
    same = b.build(occ, 0.05, (0.0, 0.0), unk)                           # nothing changed: no work
    assert b.stats["unchanged"] == 1 and np.array_equal(same.weights, full.weights)


def test_edt_pair_equals_scipy_distance_transforms():
    """The numba transforms give exactly scipy's distances, both ways, on grids sparse to dense and thin."""
    from scipy import ndimage

    from ten.edt import edt_pair
    rng = np.random.default_rng(5)
    for shape in [(1, 9), (9, 1), (37, 53), (120, 80)]:
        for p in (0.002, 0.05, 0.4, 0.95):
            occ = rng.random(shape) < p
            occ.flat[rng.integers(occ.size)] = True
            occ.flat[rng.integers(occ.size)] = False
            if occ.all() or not occ.any():
                continue
            to_occ, to_free = edt_pair(occ)
            assert np.array_equal(to_occ, ndimage.distance_transform_edt(~occ))
            assert np.array_equal(to_free, ndimage.distance_transform_edt(occ))


def test_costmap_lethal_band_and_unknown():
    occ = _room()
    unk = np.zeros_like(occ)
    unk[40:, 60:] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG, unk)
    assert np.isinf(cm.weights[2, 50])               # within the robot radius of the wall
    assert np.isfinite(cm.weights[5, 50]) and cm.weights[5, 50] > 1.5  # in the band
    assert cm.weights[30, 30] == pytest.approx(1.0)  # open space
    assert cm.weights[60, 90] == pytest.approx(1.0 + CFG.unknown_cost)
    assert cm.weights[4, 50] > cm.weights[6, 50] > cm.weights[8, 50]  # decays with distance
    assert cm.dist[0, 50] < 0 < cm.dist[30, 30]      # signed distance


def test_logodds_mapping_marks_hits_and_free_rays():
    m = OccupancyMap(CFG, center=(0.0, 0.0), size=10.0)
    assert (m.to_ros_data() == -1).all()  # starts unknown
    angles = np.linspace(-0.2, 0.2, 41)
    ranges = np.full(41, 2.0)
    for _ in range(3):
        m.integrate_scan((0.0, 0.0, 0.0), float(angles[0]), float(angles[1] - angles[0]), ranges, 0.1, 3.5)
    occ = m.occupied()
    r, c = int((0.0 - m.origin[1]) / 0.05), int((2.0 - m.origin[0]) / 0.05)
    assert occ[r, c] or occ[r, c - 1] or occ[r, c + 1]
    data = m.to_ros_data().reshape(m.shape)
    assert data[r, int((1.0 - m.origin[0]) / 0.05)] < 20  # free along the beam
    assert data[r + 40, c] == -1                          # unseen stays unknown
    inf_ranges = np.full(41, np.inf)  # no return: free up to max range, no hit
    m2 = OccupancyMap(CFG, center=(0.0, 0.0), size=10.0)
    m2.integrate_scan((0.0, 0.0, 0.0), -0.2, 0.01, inf_ranges, 0.1, 3.5)
    assert not m2.occupied().any() and (m2.logodds < 0).any()
    with pytest.raises(ValueError):
        m.integrate_scan((0.0, 0.0, float("nan")), 0.0, 0.01, ranges, 0.1, 3.5)


def test_map_save_load_roundtrip(tmp_path):
    data = np.full((30, 40), -1, np.int8)
    data[5:10, :] = 0
    data[20, 3:30] = 100
    y, pgm = save_map(str(tmp_path / "m.yaml"), data.reshape(-1), 40, 30, 0.05, (-1.0, -2.0, 0.0))
    with open(pgm, "rb") as f:
        assert f.read(2) == b"P5"
    d = load_map(y)
    assert d["width"] == 40 and d["height"] == 30 and d["resolution"] == 0.05
    assert d["origin"][:2] == (-1.0, -2.0)
    back = d["data"].reshape(30, 40)
    assert (back[5:10] == 0).all() and (back[20, 3:30] == 100).all() and back[0, 0] == -1


def test_shortcut_keeps_clearance_and_shortens():
    occ = _room()
    occ[20:60, 50:54] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG)
    p = astar(cm.weights, (40, 10), (40, 110))
    sp = shortcut(cm.weights, p)
    assert len(sp) < len(p) and tuple(sp[0]) == tuple(p[0]) and tuple(sp[-1]) == tuple(p[-1])
    world = smooth_path(cm, p)
    assert all(cm.is_free(x, y) for x, y in world)
    r = resample(np.array([[0, 0], [1, 0]]), 0.1)
    assert len(r) == 11 and np.allclose(np.diff(r[:, 0]), 0.1)


def _drive(ctrl, cm, path, start, goal_yaw, steps=500, dt=0.1):
    x, y, th = start
    v = w = 0.0
    log = []
    for _ in range(steps):
        r = ctrl.plan((x, y, th), (v, w), path, cm, goal_yaw=goal_yaw)
        log.append((r.v, r.w, cm.distance_at(x, y)))
        v, w = r.v, r.w
        x += v * math.cos(th) * dt
        y += v * math.sin(th) * dt
        th += w * dt
        if math.hypot(x - path[-1, 0], y - path[-1, 1]) < 0.05:
            break
    return (x, y, th), np.array(log)


@pytest.mark.parametrize("name", ["teb", "pure_pursuit"])
def test_local_planner_keeps_limits_and_clears_obstacles(name):
    from ten.controllers import make_controller
    occ = _room()
    occ[33:50, 50:56] = True
    occ[10:30, 80:84] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG)
    cells = astar(cm.weights, cm.world_to_cell(0.3, 2.0), cm.world_to_cell(5.5, 2.0))
    path = smooth_path(cm, cells)
    end, log = _drive(make_controller(name, CFG), cm, path, (0.3, 2.0, 0.0), 0.0)
    assert math.hypot(end[0] - 5.5, end[1] - 2.0) < 0.06          # got there
    assert np.abs(log[:, 0]).max() <= CFG.max_vel + 1e-9           # velocity limit
    assert np.abs(log[:, 1]).max() <= CFG.max_ang + 1e-9
    assert log[:, 2].min() > CFG.robot_radius                      # never touched an obstacle


def test_teb_band_respects_time_and_kinematics():
    cm = build_costmap(_room(), 0.05, (0.0, 0.0), CFG)
    path = np.stack([np.linspace(0.5, 5.0, 90), np.full(90, 2.0)], 1)
    teb = TebPlanner(CFG)
    r = teb.plan((0.5, 2.0, 0.0), (0.0, 0.0), path, cm)
    assert r.band.shape[0] >= CFG.teb.min_poses and np.all(r.dt >= CFG.teb.dt_min - 1e-9)
    horizon = np.linalg.norm(r.band[-1, :2] - r.band[0, :2])
    assert horizon == pytest.approx(CFG.teb.horizon, abs=0.1)
    seg = np.linalg.norm(np.diff(r.band[:, :2], axis=0), axis=1)
    assert np.all(seg / r.dt <= CFG.max_vel * 1.1)                  # band speeds near the limit
    r2 = teb.plan((0.5, 2.0, 0.0), (r.v, r.w), path, cm)            # warm start keeps the band
    assert r2.band.shape == r.band.shape and abs(r2.v - r.v) < 0.05
    with pytest.raises(ValueError):
        teb.plan((0.5, 2.0, 0.0), (0, 0), np.array([[np.nan, 1.0]]), cm)


def test_teb_analytic_gradient_matches_central_differences():
    """The band optimiser's exact gradient against the central-difference reference on random bands
    (through obstacles, reversing, over the limits); same cost to rounding."""
    from ten import teb_band as T
    cm = build_costmap(_room(), 0.05, (0.0, 0.0), CFG)
    P = TebPlanner(CFG).P
    rng = np.random.default_rng(3)
    for _ in range(60):
        N = int(rng.integers(4, 25))
        xs = np.linspace(0.3, 4.7, N) + rng.normal(0, 0.05, N)
        ys, th, dt = 2.0 + rng.normal(0, 0.6, N), rng.normal(0, 1.0, N), rng.uniform(0.03, 1.0, N - 1)
        z = np.concatenate([xs[1:-1], ys[1:-1], th[1:-1], dt])
        args = (N, xs[0], ys[0], th[0], xs[-1], ys[-1], th[-1], float(rng.uniform(-0.3, 0.3)), P, cm.dist,
                0.0, 0.0, 0.05)
        f_fd = T._f(z, *args)
        g_fd = np.array([(T._f(z + h, *args) - T._f(z - h, *args)) / 2e-6 for h in np.eye(len(z)) * 1e-6])
        f, g = T._fg_exact(z, *args)
        assert f == pytest.approx(f_fd, rel=1e-12)
        assert np.all(np.abs(g - g_fd) <= 1e-3 * (1 + np.abs(g_fd)))


def test_object_on_furniture_is_seen_over_it_but_a_floor_object_behind_a_wall_is_not():
    """A monitor on a desk whose edges the lidar maps: viewpoints exist (the camera sees over the desk);
    the same footprint on the floor behind that enclosure has none (only the nearest reachable spot)."""
    occ = _room(100, 100)
    rr, cc = np.mgrid[:100, :100]
    xs, ys = (cc + 0.5) * 0.05, (rr + 0.5) * 0.05
    dq = np.maximum(np.abs(np.stack([xs - 2.5, ys - 2.5], -1)) - [0.6, 0.3], 0)
    d = np.hypot(dq[..., 0], dq[..., 1])
    occ[(d > 0.0) & (d < 0.1)] = True                                  # the desk's panels, all round
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG)
    monitor = {"id": "monitor_1", "position": [2.5, 2.5, 0.95], "size": [0.5, 0.2, 0.35]}
    box = {"id": "box_1", "position": [2.5, 2.5, 0.15], "size": [0.5, 0.2, 0.3]}
    from ten.frontiers import geodesic
    reach = np.isfinite(geodesic(np.isfinite(cm.weights), cm.world_to_cell(0.5, 2.5), 0.05))
    got = object_goal_candidates(monitor, cm, (0.5, 2.5), CFG, reachable=reach)
    assert got and all(cm.is_free(g.x, g.y) and reach[cm.world_to_cell(g.x, g.y)] for g in got)
    hidden = object_goal_candidates(box, cm, (0.5, 2.5), CFG, reachable=reach)
    assert [g.kind for g in hidden] == ["approach"]  # no view of it: only the nearest spot, marked as such
    assert reach[cm.world_to_cell(hidden[0].x, hidden[0].y)]


def test_goal_pose_standoff_facing_and_fallback():
    occ = _room(100, 100)
    obj = {"id": "table_1", "position": [2.5, 2.5, 0.4], "size": [1.0, 0.6, 0.75]}
    r0, r1 = int((2.5 - 0.3) / 0.05), int((2.5 + 0.3) / 0.05)
    c0, c1 = int((2.5 - 0.5) / 0.05), int((2.5 + 0.5) / 0.05)
    occ[r0:r1, c0:c1] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG)
    g = object_goal_candidates(obj, cm, (0.5, 2.5), CFG)[0]
    standoff = CFG.robot_radius + CFG.standoff_margin
    assert g.kind == "standoff"
    assert g.x == pytest.approx(2.0 - standoff, abs=0.01) and g.y == pytest.approx(2.5, abs=0.3)
    assert abs(math.remainder(g.yaw - 0.0, 2 * math.pi)) < 0.05    # facing +x, toward the table
    assert all(cm.is_free(c.x, c.y) for c in object_goal_candidates(obj, cm, (0.5, 2.5), CFG))
    # block the whole standoff ring: the fallback picks a free viewpoint that sees the object
    ring = np.zeros_like(occ)
    rr, cc = np.mgrid[:100, :100]
    xs, ys = (cc + 0.5) * 0.05, (rr + 0.5) * 0.05
    dq = np.maximum(np.abs(np.stack([xs - 2.5, ys - 2.5], -1)) - [0.5, 0.3], 0)
    d = np.hypot(dq[..., 0], dq[..., 1])
    ring[(d > 0.2) & (d < 0.3)] = True
    ring[(d > 0.2) & (d < 0.3) & (np.abs(ys - 2.5) < 0.07) & (xs < 2.5)] = False  # a gap to look through, too narrow to pass
    cm2 = build_costmap(occ | ring, 0.05, (0.0, 0.0), CFG)
    assert not any(cm2.is_free(c.x, c.y) for c in standoff_candidates(obj, standoff))
    fb = object_goal_candidates(obj, cm2, (0.5, 2.5), CFG)
    assert fb and fb[0].kind == "viewpoint" and cm2.is_free(fb[0].x, fb[0].y)
    # close the gap too: no spot sees it, so the last resort is the nearest free spot, marked as such
    ring[(d > 0.2) & (d < 0.3)] = True
    cm3 = build_costmap(occ | ring, 0.05, (0.0, 0.0), CFG)
    last = object_goal_candidates(obj, cm3, (0.5, 2.5), CFG)
    assert len(last) == 1 and last[0].kind == "approach" and cm3.is_free(last[0].x, last[0].y)
    assert min(math.hypot(last[0].x - c.x, last[0].y - c.y) for c in fb) < 0.5  # about where the view was
    with pytest.raises(ValueError):
        object_goal_candidates({"id": "x"}, cm, (0, 0), CFG)


def _fresh_safety(t=0.0):
    s = SafetyFilter(CFG)
    s.on_command(t)
    s.on_odom(t)
    s.on_scan(t, np.linspace(0, 2 * math.pi, 360, endpoint=False), np.full(360, np.inf))
    return s


def test_safety_rules():
    s = _fresh_safety()
    assert s.filter(0.1, 0.0, 0.0).v == pytest.approx(0.1)
    s = _fresh_safety()
    assert s.filter(float("nan"), 0.0, 0.0).reason.startswith("rejected")
    assert s.filter(0.0, float("inf"), 0.0).v == 0.0 and s.rejected == 2
    s = _fresh_safety()
    s.prev = (0.22, 0.0)
    out = s.filter(5.0, 9.0, 0.0)
    assert abs(out.v) <= CFG.max_vel and abs(out.w) <= CFG.max_ang  # velocity limit
    s = _fresh_safety()
    out = s.filter(0.22, 0.0, 0.1)
    assert out.v <= CFG.max_acc * 0.1 + 1e-9 and out.reason == "acceleration limit"
    s = _fresh_safety()
    s.on_command(1.0)
    s.on_scan(1.0, np.zeros(1), np.full(1, np.inf))
    out = s.filter(0.1, 0.0, 1.0)  # odometry last seen at t=0: stale
    assert (out.v, out.w) == (0.0, 0.0) and out.reason == "stale odometry"
    s = _fresh_safety()
    s.estop = True
    assert s.filter(0.1, 0.5, 0.0).reason == "estop"
    s = _fresh_safety()
    s.on_scan(0.0, np.linspace(-0.3, 0.3, 31), np.full(31, 0.2))  # wall 0.2 m ahead
    s.prev = (0.2, 0.0)
    out = s.filter(0.2, 0.3, 0.0)
    assert out.v == 0.0 and out.reason.startswith("obstacle stop") and out.w == pytest.approx(0.3)
    assert s.filter(-0.05, 0.0, 0.1).v < 0.0  # backing away is allowed


def test_progress_monitor_and_recovery_budget():
    mon = ProgressMonitor(CFG)
    for i in range(100):
        assert mon.update(i * 0.1, 5.0 - 0.02 * i, 0.0) == ""  # moving: fine
    mon.reset(0.0)
    states = {mon.update(i * 0.1, 3.0, 0.0) for i in range(100)}
    assert "blocked" in states
    mon.reset(0.0)
    states = {mon.update(i * 0.1, 3.0, 0.5 if (i // 5) % 2 else -0.5) for i in range(100)}
    assert "oscillating" in states
    # covering ground while the remaining path does not shrink (a detour the map revealed) is progress...
    mon.reset(0.0)
    assert {mon.update(i * 0.1, 3.0, 0.0, (0.022 * i, 0.0)) for i in range(100)} == {""}
    # ...dithering on the spot is not
    mon.reset(0.0)
    assert "blocked" in {mon.update(i * 0.1, 3.0, 0.0, (0.05 * (i % 2), 0.0)) for i in range(100)}
    rec = Recovery(CFG)
    kinds = []
    while rec.start("blocked"):
        kinds.append([(p.kind, round(p.amount, 3)) for p in rec.queue])
    assert len(kinds) == CFG.recovery_tries
    assert kinds[0][0] == ("drive", -CFG.backup_dist) and kinds[0][1][0] == "rotate"
    assert "recovery attempts" in rec.give_up_reason("the table")


def test_primitives_close_the_loop_and_defaults():
    p = from_motion({"kind": "rotate", "direction": "right", "amount": 45, "unit": "deg"}, CFG)
    pose = [0.0, 0.0, 0.0]
    for _ in range(500):
        v, w, done = p.step(tuple(pose))
        if done:
            break
        pose[2] += w * 0.05
    assert done and math.degrees(pose[2]) == pytest.approx(-45, abs=CFG.primitive_ang_tol_deg)
    d = from_motion({"kind": "backward", "amount": None}, CFG)
    assert d.amount == pytest.approx(-CFG.default_drive_m)
    assert from_motion({"kind": "rotate"}, CFG).amount == pytest.approx(math.radians(CFG.default_rotate_deg))
    with pytest.raises(ValueError, match="kind"):
        from_motion({"kind": "jump"}, CFG)
    with pytest.raises(ValueError):
        from_motion({"kind": "forward", "amount": -1}, CFG)
    x, y, th = 0.0, 0.0, 0.5
    for _ in range(2000):
        v, w, done = approach((x, y, th), (0.2, 0.1, 1.0), CFG)
        if done:
            break
        x += v * math.cos(th) * 0.02
        y += v * math.sin(th) * 0.02
        th += w * 0.02
    assert done and math.hypot(x - 0.2, y - 0.1) < CFG.xy_tolerance
    assert abs(math.degrees(th - 1.0)) < CFG.yaw_tolerance_deg


def test_a_box_on_a_bench_gets_poses_in_front_of_the_bench_not_in_its_unseen_middle():
    """The lidar maps only the bench's front edge; the cells under the box stay unknown (optimistically
    free). With the bench known as an object, no goal lies inside it, and seen cells rank first."""
    occ = _room(100, 140)
    bench = {"id": "bench_1", "category": "bench", "position": [3.5, 3.4, 0.45], "size": [2.4, 0.8, 0.9]}
    box = {"id": "box_6", "category": "box", "position": [3.5, 3.4, 1.02], "size": [0.25, 0.25, 0.25]}
    rr, cc = np.mgrid[:100, :140]
    xs, ys = (cc + 0.5) * 0.05, (rr + 0.5) * 0.05
    occ[(np.abs(ys - 3.0) < 0.03) & (np.abs(xs - 3.5) < 1.2)] = True    # the bench's front edge only
    unknown = ys > 3.03                                                # behind it: never seen
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG, unknown)
    naive = object_goal_candidates(box, cm, (3.5, 1.5), CFG)
    assert any(abs(g.x - 3.5) < 1.2 and 3.0 < g.y < 3.8 for g in naive)  # without the bench: poses inside it
    got = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench])
    assert got and all(not (abs(g.x - 3.5) < 1.2 + CFG.robot_radius and 3.0 - CFG.robot_radius < g.y < 3.8)
                       for g in got)
    assert not cm.is_unknown(got[0].x, got[0].y) and got[0].y < 3.0
    # the first pose leaves room for the safety stop (it could not be driven into otherwise)
    assert cm.distance_at(got[0].x, got[0].y) >= CFG.robot_radius + CFG.stop_margin
    # a door is driven through and a shelf-top object stands on something: neither blocks a pose
    door = {"id": "door_1", "label": "door", "position": [3.5, 2.5, 1.0], "size": [1.0, 0.8, 2.0]}
    with_door = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench, door])
    assert (with_door[0].x, with_door[0].y) == (got[0].x, got[0].y)
    cabinet = dict(door, id="cabinet_1", label="cabinet")
    g2 = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench, cabinet])[0]
    assert (g2.x, g2.y) != (got[0].x, got[0].y)
    assert not (abs(g2.x - 3.5) <= 0.5 + CFG.robot_radius and abs(g2.y - 2.5) <= 0.4 + CFG.robot_radius)


def test_final_approach_does_not_turn_away_for_a_point_inside_the_tolerance():
    """1.6-3 cm off to the side: settle the heading instead of turning to chase the point."""
    v, w, done = approach((0.0, 0.0, 0.0), (0.0, 0.02, -0.5), CFG)
    assert v == 0.0 and w < 0 and not done       # turning toward the goal heading (-0.5 rad), not to +90°
    v, w, done = approach((0.0, 0.0, -0.5), (0.0, 0.02, -0.5), CFG)
    assert done
    v, w, done = approach((0.0, 0.0, 0.0), (0.10, 0.0, 0.0), CFG)
    assert v > 0 and not done                    # farther: drive to it as before


def _ten_in_a_walled_room():
    """(TEN node, its map, cell-centre X and Y grids): an 8 x 8 m free room inside a 10 m map, walls around."""
    from agent.core.bus import InProcBus
    from ten.node import TaskExecutionNode
    ten = TaskExecutionNode(InProcBus(realtime_factor=None), TenConfig())
    m = OccupancyMap(ten.cfg, center=(0.0, 0.0), size=10.0)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * m.resolution + m.origin[1], (np.arange(W) + 0.5) * m.resolution + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    m.logodds[:] = 3.0
    m.logodds[(np.abs(X) < 4.0) & (np.abs(Y) < 4.0)] = -3.0
    return ten, m, X, Y


def test_viewing_pose_is_kept_while_valid_and_a_blocked_one_is_not_tried_again():
    """Re-planning from a moved robot keeps the pose it drives to (no dithering between equal spots);
    after a blocked try (recovery) the next plan picks a pose at least TRIED_RADIUS away."""
    from ten.drive import TRIED_RADIUS
    from ten.tasks import Task
    ten, m, X, Y = _ten_in_a_walled_room()
    table = (np.abs(X - 1.5) < 0.5) & (np.abs(Y) < 0.3)
    m.logodds[table] = 3.0
    ten.maps.map = m
    ten.perception.objects = {"table_1": {"id": "table_1", "label": "table", "position": [1.5, 0.0, 0.4],
                               "size": [1.0, 0.6, 0.75], "yaw": 0.0}}
    ten.robot.odom_pose = (-1.0, 0.0, 0.0)
    ten.executor.task = t = Task("t1", "goto", target_id="table_1", state="planning")
    ten.executor.driver.plan()
    g1 = t.goal
    assert g1 is not None and t.path is not None
    for p in ((-0.6, 0.3, 0.0), (-0.2, -0.3, 0.3), (0.2, 0.2, 0.0)):
        ten.robot.odom_pose = p
        ten.executor.driver.plan()
        assert (t.goal.x, t.goal.y) == (g1.x, g1.y)
    ten.executor.driver.start_recovery("blocked")
    assert t.tried_goals and t.state == "recovering"
    ten.executor.driver.plan()
    assert math.hypot(t.goal.x - g1.x, t.goal.y - g1.y) >= TRIED_RADIUS
    ten.destroy()


def test_no_goal_is_squeezed_between_a_remembered_stool_and_the_bench_while_a_roomy_spot_exists():
    """The lidar sees a stool and a bench as legs: a spot between them looks free, but the safety stop stops
    the robot short of it (nav-lab-hard-09 was blocked there three times). Remembered furniture keeps the
    safety stop's room, on the first plan and after a blocked try alike; with no other spot it is offered."""
    occ = _room(100, 140)
    bench = {"id": "bench_2", "category": "bench", "position": [3.0, 3.5, 0.45], "size": [2.4, 0.8, 0.9]}
    stool = {"id": "stool_2", "category": "stool", "position": [3.6, 2.75, 0.33], "size": [0.35, 0.35, 0.65]}
    box = {"id": "box_2", "category": "box", "position": [3.5, 3.5, 1.0], "size": [0.25, 0.25, 0.2]}
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG)
    clear = CFG.robot_radius + CFG.stop_margin

    def gap(g, o) -> float:  # m from the pose to the object's footprint
        (cx, cy, _), (sx, sy, _) = o["position"], o["size"]
        return math.hypot(max(abs(g.x - cx) - sx / 2, 0.0), max(abs(g.y - cy) - sy / 2, 0.0))

    for side in (True, False):
        got = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench, stool], nearest_side=side)
        assert got and all(gap(g, stool) >= clear and gap(g, bench) >= clear for g in got), (side, got[:3])
    # only the squeeze is left (walls close in on it): it is still a goal, not "no free spot"
    walled = occ.copy()
    rr, cc = np.mgrid[:100, :140]
    xs, ys = (cc + 0.5) * 0.05, (rr + 0.5) * 0.05
    walled[(ys > 3.92) | (xs > 4.22) | (xs < 2.9) | (ys < 2.5)] = True
    cm2 = build_costmap(walled, 0.05, (0.0, 0.0), CFG)
    squeezed = object_goal_candidates(box, cm2, (3.2, 3.0), CFG, others=[bench, stool])
    assert squeezed and any(gap(g, stool) < clear or gap(g, bench) < clear for g in squeezed)


def test_a_replan_keeps_the_goal_on_the_supports_nearest_side_when_the_far_side_is_a_shorter_drive():
    """A book 0.1 m nearer a desk's south edge is reached from the south (NE's goal is the reachable spot
    nearest it); a re-plan from beside the north side kept ranking by the drive and switched to the north
    (unseen-gen101-easy-02 stopped 2.6 m from its goal)."""
    from ten.tasks import Task
    ten, m, X, Y = _ten_in_a_walled_room()
    for lx, ly in ((-0.62, -0.34), (-0.62, 0.34), (0.62, -0.34), (0.62, 0.34)):  # the lidar sees the legs
        m.logodds[(np.abs(X - lx) < 0.03) & (np.abs(Y - ly) < 0.03)] = 3.0
    ten.maps.map = m
    ten.perception.objects = {
        "desk_1": {"id": "desk_1", "label": "desk", "position": [0.0, 0.0, 0.365], "size": [1.3, 0.74, 0.73],
                   "yaw": 0.0},
        "book_1": {"id": "book_1", "label": "book", "position": [0.0, -0.05, 0.76], "size": [0.25, 0.1, 0.06],
                   "yaw": 0.0}}
    ten.robot.odom_pose = (-1.5, 1.2, 0.0)
    ten.executor.task = t = Task("t1", "goto", target_id="book_1", state="planning")
    ten.executor.driver.plan()
    assert t.goal is not None and t.goal.y < -0.37, t.goal  # the south side, though the robot is north
    for p in ((-1.2, 0.9, 0.0), (-0.9, 0.6, -0.5), (0.3, 0.8, -1.5)):
        ten.robot.odom_pose = p
        ten.executor.driver.plan()
        assert t.goal.y < -0.37, (p, t.goal)
    ten.destroy()


def test_a_thing_near_a_benchs_far_edge_is_reached_from_that_side_first_then_from_the_seen_side():
    """NE's goal is the reachable spot nearest the thing: a box 10 cm behind the bench's centre line is reached
    from behind the bench although that side is never-seen; after a blocked try there it is ranked as any
    viewpoint (a seen spot counts 0.2 m nearer), which is the seen front."""
    occ = _room(100, 140)
    bench = {"id": "bench_1", "category": "bench", "position": [3.5, 3.4, 0.45], "size": [2.4, 0.8, 0.9]}
    box = {"id": "box_6", "category": "box", "position": [3.5, 3.5, 1.02], "size": [0.25, 0.25, 0.25]}
    rr, cc = np.mgrid[:100, :140]
    xs, ys = (cc + 0.5) * 0.05, (rr + 0.5) * 0.05
    occ[(np.abs(ys - 3.0) < 0.03) & (np.abs(xs - 3.5) < 1.2)] = True
    unknown = ys > 3.03
    cm = build_costmap(occ, 0.05, (0.0, 0.0), CFG, unknown)
    far = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench])[0]
    assert far.y > 3.8 + CFG.robot_radius and cm.is_unknown(far.x, far.y)
    seen = object_goal_candidates(box, cm, (3.5, 1.5), CFG, others=[bench], nearest_side=False)[0]
    assert seen.y < 3.0 and not cm.is_unknown(seen.x, seen.y)
