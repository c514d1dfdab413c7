"""The camera the TEN learns at run time (TF + camera_info) decides support views and what floor counts as seen;
goal poses rank by the way there, not the straight line."""
from __future__ import annotations

import math

import numpy as np
import pytest

from sim.config import SimConfig
from ten.camera import CameraMount
from ten.config import TenConfig
from ten.costmap import build_costmap
from ten.frontiers import geodesic
from ten.goals import object_goal_candidates
from ten.isom import InterestMap
from ten.supports import face_view, faces, seen_sides, support_goals, view_distance, view_range
from vlmnode import synthetic as syn

W, H = 320, 240
K = syn.intrinsics(W, H, 65.0)


def mount(z: float, pitch: float) -> CameraMount:
    return CameraMount.from_model(syn.base_to_optical(0.03, 0.0, z, pitch), K, W, H)


def table(top: float, sx: float = 1.2, sy: float = 0.8) -> dict:
    return {"id": "t1", "label": "table", "position": [0.0, 0.0, top / 2], "size": [sx, sy, top], "yaw": 0.0}


def test_mount_from_tf_and_intrinsics_matches_the_sim_config():
    c = SimConfig()
    cam = CameraMount.from_model(syn.base_to_optical(c.cam_x, c.cam_y, c.cam_z, c.cam_pitch_deg),
                                 syn.intrinsics(c.width, c.height, c.hfov_deg), c.width, c.height)
    assert cam.z == pytest.approx(c.cam_z) and math.degrees(cam.pitch) == pytest.approx(c.cam_pitch_deg)
    vfov = 2 * math.degrees(math.atan((c.height / 2) / ((c.width / 2) / math.tan(math.radians(c.hfov_deg / 2)))))
    assert math.degrees(cam.half_up + cam.half_down) == pytest.approx(vfov, abs=0.01)
    assert 1.1 < mount(1.0, 15.0).floor_from() < 1.3 and 0.6 < mount(0.4, 5.0).floor_from() < 0.8
    assert CameraMount.from_model(np.full((4, 4), np.nan), K, W, H) is None
    assert CameraMount.from_model(np.eye(4), K, W, 0) is None


def test_support_view_distances_follow_the_camera_height():
    high, low = mount(1.0, 15.0), mount(0.4, 5.0)
    desk, bench, shelf = table(0.75), table(0.9), table(1.8, 0.4, 1.2)
    # a 1.0 m camera looks down on a desk and a bench: near poses show the top; the low one must stand back
    assert view_range(desk, high)[0] < 1.0 and view_range(bench, high)[0] < 1.0
    assert view_range(desk, low)[0] > 1.5 and view_range(bench, low)[0] > 2.3
    assert view_distance(desk, high, 0.8) < view_distance(desk, low, 0.8)
    # a 2.4 m side must fit the view's width: farther than a 0.8 m end
    assert view_distance(bench, high, 2.4) > view_distance(bench, high, 0.8) + 1.0
    # the top of a 1.8 m shelf is above either picture at any distance a cup still shows
    assert view_range(shelf, high) is None and view_range(shelf, low) is None
    # a pitched-up camera whose picture never reaches below the horizon sees no table top
    assert view_range(desk, mount(1.0, -40.0)) is None


def test_support_views_and_sides_seen_use_the_camera_given():
    cfg = TenConfig()
    t = table(0.75)
    occ = np.zeros((200, 200), bool)
    occ[92:108, 88:112] = True
    cm = build_costmap(occ, 0.05, (-5.0, -5.0), cfg)
    dist = np.where(np.isfinite(cm.weights), 1.0, np.inf).astype(np.float32)
    high, low = mount(1.0, 15.0), mount(0.4, 5.0)
    xh, _, _, _ = face_view(t, 1, cm, dist, high)
    xl, _, _, _ = face_view(t, 1, cm, dist, low)
    assert -0.6 - xh < -0.6 - xl - 0.5  # nearer with the high camera
    assert support_goals({"t1": t}, cm, dist, set(), None) == []  # camera not known yet: no views
    f, n = faces(t)[1]
    near = (float(f[0] + n[0] * 0.9), 0.0, 0.0)
    assert seen_sides({"t1": t}, near, set(), high) == [("t1", 1)]
    assert seen_sides({"t1": t}, near, set(), low) == []  # too near for a low camera to see the top
    assert seen_sides({"t1": t}, near, set(), None) == []


def test_floor_right_in_front_of_a_high_camera_is_not_counted_as_seen():
    res = 0.05
    free, occ = np.ones((200, 200), bool), np.zeros((200, 200), bool)
    origin = (-5.0, -5.0)
    T = syn.planar(0.0, 0.0, 0.0) @ syn.base_to_optical(0.0, 0.0, 1.0, 15.0)

    def seen_at(m: InterestMap, x: float) -> bool:
        r, c = m.cell(x, 0.0)
        return bool(m.seen[r, c])
    with_rows = InterestMap(free.shape, res, origin)
    with_rows.update(free, occ, T, K, W, [], 0.0, height=H)
    assert not seen_at(with_rows, 0.6) and seen_at(with_rows, 1.5) and seen_at(with_rows, 4.0)
    cols_only = InterestMap(free.shape, res, origin)
    cols_only.update(free, occ, T, K, W, [], 0.0)
    assert seen_at(cols_only, 0.6)  # without the image height only columns and range count (the old test)


def test_stop_poses_rank_by_the_way_there_not_the_straight_line():
    """A wall between the robot and a box, open only at its south end: the standoff pose nearest in a
    straight line (the box's west side, just behind the wall) is the farthest by path; the south side is
    nearer by path and comes first with the way field."""
    cfg = TenConfig()
    occ = np.zeros((100, 100), bool)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = True
    occ[20:, 36:38] = True  # a wall at x = 1.8-1.9 from y = 1.0 to the north wall
    box = {"id": "box_1", "position": [2.5, 2.5, 0.15], "size": [0.3, 0.3, 0.3]}
    occ[47:53, 47:53] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), cfg)
    robot = (1.0, 2.5)
    way = geodesic(np.isfinite(cm.weights), cm.world_to_cell(*robot), 0.05)
    line = object_goal_candidates(box, cm, robot, cfg)[0]
    by_way = object_goal_candidates(box, cm, robot, cfg, path_dist=way)[0]
    assert line.x < 2.35  # the west side: nearest in a straight line
    assert by_way.y < 2.35  # the south side
    r, c = cm.world_to_cell(by_way.x, by_way.y)
    r0, c0 = cm.world_to_cell(line.x, line.y)
    assert way[r, c] < way[r0, c0] - 0.2


def test_the_ten_learns_its_camera_from_tf_and_camera_info():
    import logging

    from agent.core.geometry import matrix_to_quat
    from agent.core.msgs import CameraInfo, Header, Quaternion, TFMessage, Transform, TransformStamped, Vector3
    from ten.map_state import MapState
    from ten.perception_inputs import PerceptionIntake
    from ten.robot_state import RobotState
    cfg, robot = TenConfig(), RobotState()
    intake = PerceptionIntake(cfg, robot, MapState(cfg), logging.getLogger("test"))
    T = syn.base_to_optical(0.03, 0.0, 1.0, 15.0)
    intake.on_camera_info(CameraInfo(height=H, width=W, k=[float(v) for v in K.ravel()]))
    assert intake.camera() is None  # no mount yet
    q = matrix_to_quat(T[:3, :3])
    robot.on_tf(TFMessage([TransformStamped(Header(frame_id="base_link"), "camera_link",
                                            Transform(Vector3(*T[:3, 3]), Quaternion(*q)))]), 0.0)
    cam = intake.camera()
    assert cam.z == pytest.approx(1.0) and math.degrees(cam.pitch) == pytest.approx(15.0, abs=1e-6)
    assert cam.half_up == pytest.approx(mount(1.0, 15.0).half_up) and cam.f == pytest.approx(K[1, 1])


def test_a_look_around_is_worth_only_what_the_camera_can_see_from_there():
    """The floor within the camera's blind distance of the robot is never seen from where it stands: it
    must not make a look-around look worthwhile."""
    res, origin = 0.05, (-5.0, -5.0)
    free, occ = np.ones((200, 200), bool), np.zeros((200, 200), bool)
    m = InterestMap(free.shape, res, origin)
    for yaw in np.linspace(0, 2 * np.pi, 12, endpoint=False):  # a full look-around from (0, 0)
        m.update(free, occ, syn.planar(0.0, 0.0, yaw) @ syn.base_to_optical(0.0, 0.0, 1.0, 15.0), K, W, [], 0.0,
                 height=H)
    assert 0.95 < m.near_range < 1.2
    assert m.unseen_around(free, occ, 0.0, 0.0, 4.0) > 2.0  # the blind disc around the robot
    assert m.unseen_around(free, occ, 0.0, 0.0, 4.0, m.near_range) < 0.5  # nothing another look-around adds


def test_a_tv_against_a_wall_is_approached_from_its_own_room_not_the_corridor_behind():
    """A TV on a cabinet against a wall: no standoff pose is free, and the nearest viewpoint (the camera sees
    over the cabinet, so no sight line is asked for) is in the corridor behind the wall, 0.3 m away in a
    straight line; with the floor plan only viewpoints inside the TV's room are used."""
    from ten.rooms import RoomArea
    cfg = TenConfig()
    occ = np.zeros((100, 100), bool)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = True
    occ[50:52, :] = True  # a wall y = 2.5-2.6 with a door at x = 4.0-4.6
    occ[50:52, 80:92] = False
    occ[52:62, 24:56] = True  # the cabinet x = 1.2-2.8, y = 2.6-3.1 under the TV
    tv = {"id": "tv_1", "label": "tv", "position": [2.0, 2.75, 0.8], "size": [1.0, 0.08, 0.6], "yaw": 0.0}
    cm = build_costmap(occ, 0.05, (0.0, 0.0), cfg)
    corridor = RoomArea("corridor", "corridor", np.array([[0, 0], [5, 0], [5, 2.55], [0, 2.55]], float))
    living = RoomArea("living", "living room", np.array([[0, 2.55], [5, 2.55], [5, 5], [0, 5]], float))
    robot = (2.0, 1.0)  # in the corridor
    blind = object_goal_candidates(tv, cm, robot, cfg)
    assert blind and blind[0].kind == "viewpoint" and blind[0].y < 2.5  # behind the wall
    got = object_goal_candidates(tv, cm, robot, cfg, rooms=[corridor, living])
    assert got and all(living.contains(g.x, g.y) for g in got)  # in the living room (beside the cabinet)
    door = {"id": "door_1", "label": "door", "position": [4.3, 2.55, 1.0], "size": [0.6, 0.05, 2.0], "yaw": 0.0}
    assert object_goal_candidates(door, cm, robot, cfg, rooms=[corridor, living])[0].y < 2.55  # either side
