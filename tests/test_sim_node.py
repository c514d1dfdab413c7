"""SimNode on the in-process bus: topics, rates, stamps, TF chain, cmd_vel handling, collisions (real SAPIEN)."""
from __future__ import annotations

import dataclasses
import json
import math
from collections import defaultdict

import numpy as np
import pytest

from agent.core.bus import LATCHED_QOS, SENSOR_QOS, InProcBus
from agent.core.msgs import (CameraInfo, Image, LaserScan, Odometry, String, TFMessage, Twist, Vector3,
                        image_to_array)
from agent.core.node import Node
from sim.camera import view_change
from sim.config import SimConfig
from sim.node import SimNode
from sim.testing import shared_world


class _Recorder(Node):
    """Collects everything the SimNode publishes."""

    def __init__(self, bus):
        super().__init__("rec", bus)
        self.got: dict[str, list] = defaultdict(list)
        for t, typ, q in [("/odom", Odometry, None), ("/tf", TFMessage, None), ("/scan", LaserScan, SENSOR_QOS),
                          ("/camera/color/image_raw", Image, SENSOR_QOS), ("/camera/depth/image_raw", Image, SENSOR_QOS),
                          ("/camera/segmentation/image_raw", Image, SENSOR_QOS),
                          ("/camera/color/camera_info", CameraInfo, SENSOR_QOS), ("/sim/objects", String, LATCHED_QOS),
                          ("/sim/collisions", String, None), ("/sim/pose", String, None)]:
            self.create_subscription(typ, t, lambda m, t=t: self.got[t].append(m), *( [q] if q else []))
        self.cmd = self.create_publisher(Twist, "/cmd_vel")


@pytest.fixture(scope="module")
def rig():
    world = shared_world("demo")
    world.set_pose(*world.scene.start)
    world.collisions.clear()
    bus = InProcBus(realtime_factor=None)
    # these tests drive with single commands: the base watchdog (tests/test_safety_base.py) is set long here
    sim = SimNode(bus, world.scene, dataclasses.replace(world.cfg, cmd_timeout=1e3), world=world)
    rec = _Recorder(bus)
    bus.spin_until(lambda: False, timeout=1.0)  # one simulated second
    yield bus, sim, rec
    rec.destroy()
    sim.destroy()


def _stamp(m) -> float:
    return m.header.stamp.to_sec()


def test_rates_over_one_second(rig):
    bus, sim, rec = rig
    g = rec.got
    assert 19 <= len(g["/odom"]) <= 21 and 19 <= len(g["/tf"]) <= 21
    assert 4 <= len(g["/scan"]) <= 6  # 5 Hz default
    assert 2 <= len(g["/camera/color/image_raw"]) <= 4  # 3 Hz default
    assert len(g["/camera/color/image_raw"]) == len(g["/camera/depth/image_raw"]) == \
        len(g["/camera/segmentation/image_raw"]) == len(g["/camera/color/camera_info"])
    assert len(g["/sim/objects"]) == 1 and not bus.errors


def test_camera_messages_share_stamps_and_match_info(rig):
    _, sim, rec = rig
    g = rec.got
    rgb, depth, seg, info = (g["/camera/color/image_raw"][-1], g["/camera/depth/image_raw"][-1],
                             g["/camera/segmentation/image_raw"][-1], g["/camera/color/camera_info"][-1])
    assert _stamp(rgb) == _stamp(depth) == _stamp(seg) == _stamp(info)
    assert (rgb.encoding, depth.encoding, seg.encoding) == ("rgb8", "32FC1", "32SC1")
    assert rgb.header.frame_id == depth.header.frame_id == info.header.frame_id == "camera_link"
    assert (info.width, info.height) == (rgb.width, rgb.height) == (320, 240)
    assert np.allclose(np.array(info.k).reshape(3, 3), sim.world.K)
    d = image_to_array(depth)
    s = image_to_array(seg)
    assert d.shape == (240, 320) and d.dtype == np.float32 and s.dtype == np.int32
    assert image_to_array(rgb).shape == (240, 320, 3)
    ids = {o["seg_id"] for o in json.loads(g["/sim/objects"][0].data)["objects"]}
    assert set(np.unique(s)) - {0} <= ids and len(set(np.unique(s)) - {0}) >= 3


def test_tf_chain_and_odometry(rig):
    _, sim, rec = rig
    tf = rec.got["/tf"][-1]
    pairs = {(t.header.frame_id, t.child_frame_id) for t in tf.transforms}
    assert {("map", "odom"), ("odom", "base_link"), ("base_link", "camera_link")} <= pairs
    cam = next(t for t in tf.transforms if t.child_frame_id == "camera_link").transform
    q = np.array([cam.rotation.x, cam.rotation.y, cam.rotation.z, cam.rotation.w])
    assert np.linalg.norm(q) == pytest.approx(1.0)
    x, y, z, w = q  # rotation matrix from the quaternion equals T_base_camera's
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(R, sim.world.T_base_camera[:3, :3], atol=1e-6)
    od = rec.got["/odom"][-1]
    assert od.header.frame_id == "odom" and od.child_frame_id == "base_link"
    assert od.pose.pose.position.x == pytest.approx(sim.world.scene.start[0])
    scan = rec.got["/scan"][-1]
    assert len(scan.ranges) == 360 and scan.range_max == 3.5 and scan.range_min == 0.12
    pose = json.loads(rec.got["/sim/pose"][-1].data)
    assert set(pose) == {"t", "pose"} and pose["pose"][0] == pytest.approx(sim.world.scene.start[0])


def test_cmd_vel_drives_and_garbage_stops(rig):
    bus, sim, rec = rig
    sim.world.set_pose(1.0, 1.0, 0.0)
    rec.cmd.publish(Twist(linear=Vector3(0.2, 0, 0), angular=Vector3(0, 0, 0)))
    bus.spin_until(lambda: False, timeout=1.0)
    x1 = sim.world.pose[0]
    assert x1 > 1.1 and sim.world.velocity[0] == pytest.approx(0.2)
    rec.cmd.publish(Twist(linear=Vector3(float("nan"), 0, 0), angular=Vector3(0, 0, 0)))
    bus.spin_until(lambda: False, timeout=1.0)
    assert sim.world.cmd == (0.0, 0.0) and sim.world.velocity == (0.0, 0.0)
    rec.cmd.publish(Twist(linear=Vector3(0.2, 0, 0)))
    bus.spin_until(lambda: sim.world.velocity[0] > 0.1, timeout=1.0)
    bus.publish("/cmd_vel", String("go fast"))  # wrong type on the topic
    bus.publish("/cmd_vel", Twist(linear=Vector3("x", 0, 0)))  # garbage field
    bus.spin_until(lambda: False, timeout=1.0)
    assert sim.world.cmd == (0.0, 0.0) and sim.world.velocity == (0.0, 0.0)
    assert not bus.errors and sim._bad_cmds == 3


def test_collision_published(rig):
    bus, sim, rec = rig
    sim.world.set_pose(1.0, 1.0, -math.pi / 2)
    n0 = len(rec.got["/sim/collisions"])
    rec.cmd.publish(Twist(linear=Vector3(0.22, 0, 0)))
    bus.spin_until(lambda: len(rec.got["/sim/collisions"]) > n0, timeout=10.0)
    ev = json.loads(rec.got["/sim/collisions"][-1].data)
    assert ev["with"] == "wall_south" and len(ev["position"]) == 2 and ev["t"] > 0
    assert sim.world.pose[1] >= 0.05 + sim.world.cfg.radius - 1e-4
    rec.cmd.publish(Twist())
    bus.spin_until(lambda: False, timeout=0.2)


def _frames_while(cmd: tuple[float, float], adaptive: bool, seconds: float = 3.0) -> tuple[int, float]:
    """Camera frames (and the largest gap between them, s of bus time) while the robot drives ``cmd`` (v, w)."""
    world = shared_world("demo")
    world.set_pose(1.0, 1.0, 0.0)
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, world.scene, dataclasses.replace(world.cfg, cmd_timeout=1e3, camera_adaptive=adaptive),
                  world=world)
    rec = _Recorder(bus)
    arrived: list[float] = []  # bus time of each colour image (stamps just below a whole second read 1 s early)
    rec.create_subscription(Image, "/camera/color/image_raw", lambda m: arrived.append(bus.now()), SENSOR_QOS)
    try:
        rec.cmd.publish(Twist(linear=Vector3(cmd[0], 0, 0), angular=Vector3(0, 0, cmd[1])))
        bus.spin_until(lambda: False, timeout=seconds)
        n = sim.timing["renders"]  # frames made (the last one may still be on its way when the spin ends)
        assert n - 1 <= len(arrived) <= n and 8 <= sim.timing["camera_skipped"] + n <= 10  # 3 s of 3 Hz ticks
        assert all(abs(len(rec.got[t]) - len(arrived)) <= 1 for t in ("/camera/depth/image_raw", "/camera/color/camera_info"))
        assert not bus.errors
        return n, float(max(np.diff(arrived))) if len(arrived) > 1 else seconds
    finally:
        rec.cmd.publish(Twist())
        bus.spin_until(lambda: False, timeout=0.2)
        rec.destroy()
        sim.destroy()


def test_camera_rate_adapts_to_motion():
    """Creeping (little new in view): about camera_min_hz; standing still or turning fast: every 3 Hz tick;
    adaptive off: every tick whatever the motion."""
    full, _ = _frames_while((0.0, 0.0), adaptive=True)  # still: the cached picture, every tick
    assert 8 <= full <= 10
    slow, gap = _frames_while((0.03, 0.0), adaptive=True)  # 3 cm/s, 1 deg/tick turned: nothing new
    assert 3 <= slow <= 5 and gap == pytest.approx(1.0 / SimConfig().camera_min_hz, abs=0.35)
    assert _frames_while((0.03, 0.0), adaptive=False)[0] == full
    turning, _ = _frames_while((0.0, 1.5), adaptive=True)  # 29 deg per tick: a new view every tick
    assert turning >= full - 1


def test_view_change_and_camera_rate_config():
    """Travel and turn in units of their thresholds (turns wrap at pi); bad rate settings are refused."""
    assert view_change((0.0, 0.0, 0.0), (0.15, 0.0, 0.0), 0.15, 10.0) == pytest.approx(1.0)
    assert view_change((0.0, 0.0, math.pi - 0.05), (0.0, 0.0, -math.pi + 0.05), 0.15, 10.0) == pytest.approx(
        math.degrees(0.1) / 10.0)
    for bad in ({"camera_min_hz": 0.0}, {"camera_move_m": -1.0}, {"camera_turn_deg": float("nan")},
                {"camera_adaptive": "yes"}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            SimConfig(**bad).validate()
