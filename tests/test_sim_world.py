"""World: rendering, intrinsics/extrinsics consistency, lidar, diff-drive motion, collisions (real SAPIEN)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from sim.config import SimConfig
from sim.groundtruth import visible_objects
from sim.testing import shared_world
from sim.world import World


@pytest.fixture(scope="module")
def world() -> World:
    return shared_world("demo")


@pytest.fixture
def fresh(world):
    world.set_pose(*world.scene.start)
    world.collisions.clear()
    yield world
    world.set_pose(*world.scene.start)


def _T_map_cam(world: World, pose) -> np.ndarray:
    x, y, yaw = pose
    T = np.eye(4)
    T[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T[:2, 3] = [x, y]
    return T @ world.T_base_camera


def _backproject(world, depth, mask, pose) -> np.ndarray:
    v, u = np.nonzero(mask)
    d = depth[v, u].astype(np.float64)
    rays = np.linalg.inv(world.K) @ np.vstack([u, v, np.ones_like(u)]).astype(np.float64)
    p_cam = rays * d
    T = _T_map_cam(world, pose)
    return (T[:3, :3] @ p_cam + T[:3, 3:4]).T


def test_render_outputs_and_objects_in_view_at_start(fresh):
    rgb, depth, seg = fresh.render()
    c = fresh.cfg
    assert rgb.shape == (c.height, c.width, 3) and rgb.dtype == np.uint8
    assert depth.shape == (c.height, c.width) and depth.dtype == np.float32
    assert seg.shape == (c.height, c.width) and seg.dtype == np.int32
    lut = fresh.scene.by_seg_id()
    in_view = {lut[i] for i in np.unique(seg) if i in lut and (seg == i).sum() > 30}
    assert {"table_1", "chair_1", "chair_2", "box_1"} <= in_view
    assert "box_3" not in in_view  # the red box is in the kitchen, not in view at start
    assert np.all(depth[seg > 0] > 0)


def test_a_frame_from_the_same_pose_is_reused_exactly_and_a_moved_one_is_not(fresh):
    """The scene is static but for the robot: the same camera pose gives the same picture (not re-rendered),
    as independent arrays; any other pose renders anew."""
    x, y, yaw = fresh.scene.start
    a = fresh.render()
    b = fresh.render()
    assert all(np.array_equal(p, q) for p, q in zip(a, b))
    b[1][:] = -1.0  # a caller scribbling on its copy changes nothing for the next one
    c = fresh.render()
    assert np.array_equal(a[1], c[1])
    turned = fresh.render((x, y, yaw + 0.5))
    assert not np.array_equal(a[2], turned[2])
    back = fresh.render((x, y, yaw))
    assert all(np.array_equal(p, q) for p, q in zip(a, back))


def test_colours_match_attributes(fresh):
    rgb, _, seg = fresh.render()
    sid = {o.id: o.seg_id for o in fresh.scene.objects}
    red = rgb[seg == sid["chair_1"]].astype(int)  # red chair
    blue = rgb[seg == sid["chair_2"]].astype(int)  # blue chair
    assert np.median(red[:, 0]) > 1.8 * np.median(red[:, 2])
    assert np.median(blue[:, 2]) > 1.8 * np.median(blue[:, 0])


def test_intrinsics_match_hfov(world):
    c = world.cfg
    fx = world.K[0, 0]
    assert 2 * math.degrees(math.atan(c.width / 2 / fx)) == pytest.approx(c.hfov_deg, abs=1e-6)
    assert world.K[0, 2] == pytest.approx(c.width / 2 - 0.5) and world.K[1, 1] == fx
    R = world.T_base_camera[:3, :3]
    assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
    p = math.radians(c.cam_pitch_deg)  # optical z looks forward, pitched down by cam_pitch_deg
    assert np.allclose(R[:, 2], [math.cos(p), 0.0, -math.sin(p)]) and np.allclose(R[:, 0], [0.0, -1.0, 0.0])
    assert world.T_base_camera[2, 3] == pytest.approx(c.cam_z)


def test_depth_backprojects_onto_known_box_faces(fresh):
    """Pixels of the green floor box, back-projected with K and T_base_camera, lie on its faces."""
    rgb, depth, seg = fresh.render()
    box = fresh.scene.object("box_2")
    mask = (seg == box.seg_id)
    assert mask.sum() > 200
    pts = _backproject(fresh, depth, mask, fresh.pose)
    lo = np.array(box.position) - np.array(box.size) / 2
    hi = np.array(box.position) + np.array(box.size) / 2
    assert box.yaw == 0.0
    inside = np.all((pts >= lo - 0.01) & (pts <= hi + 0.01), axis=1)
    assert inside.mean() > 0.98
    # on the surface: the distance to the nearest face is small
    face_d = np.minimum(np.abs(pts - lo), np.abs(pts - hi)).min(axis=1)
    assert np.percentile(face_d, 98) < 0.01
    # the table top is at 0.75 m: pixels of the table landing near that height exist and are within its footprint
    t = fresh.scene.object("table_1")
    tp = _backproject(fresh, depth, seg == t.seg_id, fresh.pose)
    assert np.all(np.abs(tp[:, 0] - t.position[0]) <= t.size[0] / 2 + 0.01)
    assert tp[:, 2].max() == pytest.approx(0.75, abs=0.01)


def test_floor_pixels_backproject_to_z0(fresh):
    _, depth, seg = fresh.render()
    h = depth.shape[0]
    mask = np.zeros_like(seg, dtype=bool)
    mask[h - 20:, :] = True
    mask &= (seg == 0) & (depth > 0)
    pts = _backproject(fresh, depth, mask, fresh.pose)
    assert len(pts) > 100 and np.abs(pts[:, 2]).max() < 0.01


def test_scan_hits_walls_and_furniture_at_known_ranges(fresh):
    r = fresh.scan()
    assert r.shape == (360,) and r.dtype == np.float32
    assert r[180] == pytest.approx(0.8 - 0.05, abs=1e-4)  # west wall inner face at x = 0.05
    assert r[0] == pytest.approx(2.6 - 0.8, abs=1e-4)  # table_1 footprint starts at x = 2.6
    fresh.set_pose(5.0, 1.0, math.pi / 2)  # ray 0 looks north across the living room: beyond 3.5 m
    r = fresh.scan()
    assert np.isinf(r[0]) and r[270] == pytest.approx(1.0 - 0.05, abs=1e-4)


def test_limits_and_acceleration(fresh):
    fresh.set_pose(1.5, 1.0, 0.0)
    fresh.set_cmd_vel(5.0, -10.0)
    assert fresh.cmd == (fresh.cfg.max_lin, -fresh.cfg.max_ang)
    fresh.step(0.02)
    v, w = fresh.velocity
    assert v == pytest.approx(fresh.cfg.max_lin_acc * 0.02) and w == pytest.approx(-fresh.cfg.max_ang_acc * 0.02)
    fresh.set_cmd_vel(float("nan"), 1.0)
    assert fresh.cmd == (0.0, 0.0)


def test_exact_diff_drive_arc(fresh):
    fresh.set_pose(1.5, 1.0, 0.0)
    fresh.set_cmd_vel(0.1, 0.5)
    for _ in range(50):  # reach the commanded speed
        fresh.step(0.02)
    assert fresh.velocity == pytest.approx((0.1, 0.5))
    x, y, th = fresh.pose
    for _ in range(50):
        fresh.step(0.02)
    th1 = th + 0.5 * 1.0
    ex = x + 0.1 / 0.5 * (math.sin(th1) - math.sin(th))
    ey = y - 0.1 / 0.5 * (math.cos(th1) - math.cos(th))
    assert fresh.pose[0] == pytest.approx(ex, abs=1e-9) and fresh.pose[1] == pytest.approx(ey, abs=1e-9)
    assert fresh.odom_pose == pytest.approx(fresh.pose)  # no noise configured


def test_driving_into_wall_stops_at_contact_and_records_one_event(fresh):
    fresh.set_pose(1.0, 1.0, -math.pi / 2)  # facing the south wall (inner face y = 0.05)
    fresh.set_cmd_vel(0.22, 0.0)
    ys = []
    for _ in range(400):
        fresh.step(0.02)
        ys.append(fresh.pose[1])
    r = fresh.cfg.radius
    assert min(ys) >= 0.05 + r - 1e-4  # never passes into the wall
    assert fresh.pose[1] == pytest.approx(0.05 + r, abs=2e-3)  # stopped at contact
    assert fresh.velocity == (0.0, 0.0)
    assert len(fresh.collisions) == 1
    ev = fresh.collisions[0]
    assert ev.with_ == "wall_south" and ev.position[1] == pytest.approx(0.05 + r, abs=2e-3)
    assert ev.to_json()["with"] == "wall_south"
    # backing off and pushing again is a new contact
    fresh.set_cmd_vel(-0.2, 0.0)
    for _ in range(50):
        fresh.step(0.02)
    assert fresh.pose[1] > 0.05 + r + 0.05
    fresh.set_cmd_vel(0.22, 0.0)
    for _ in range(200):
        fresh.step(0.02)
    assert len(fresh.collisions) == 2
    # turning in place while touching is not a collision
    fresh.set_cmd_vel(0.0, 1.0)
    for _ in range(50):
        fresh.step(0.02)
    assert len(fresh.collisions) == 2


def test_furniture_blocks_and_is_named(fresh):
    fresh.set_pose(2.0, 2.5, 0.0)  # table_1 starts at x = 2.6
    fresh.set_cmd_vel(0.22, 0.0)
    for _ in range(300):
        fresh.step(0.02)
    assert fresh.pose[0] == pytest.approx(2.6 - fresh.cfg.radius, abs=2e-3)
    assert [e.with_ for e in fresh.collisions] == ["table_1"]


def test_set_pose_into_obstacle_is_refused(fresh):
    with pytest.raises(ValueError, match="table_1"):
        fresh.set_pose(3.2, 2.5, 0.0)


def test_visible_objects_by_segmentation(fresh):
    seen = visible_objects(fresh, fresh.scene.start)
    assert "table_1" in seen and "box_3" not in seen
    kitchen = visible_objects(fresh, (7.0, 1.2, 0.0))  # looking east at the red box
    assert "box_3" in kitchen


def test_odometry_noise_is_seeded():
    def drive(seed):
        w = World("demo", SimConfig(odom_noise=0.05, odom_drift=0.02, seed=seed))
        w.set_cmd_vel(0.2, 0.3)
        for _ in range(200):
            w.step(0.02)
        out = (w.pose, w.odom_pose)
        w.close()
        return out
    (p1, o1), (p2, o2), (p3, o3) = drive(1), drive(1), drive(2)
    assert p1 == p2 and o1 == o2  # same seed, same odometry
    assert o1 != o3 and p1 == p3  # noise changes odometry, never the true motion
    assert math.dist(p1[:2], o1[:2]) > 1e-4
