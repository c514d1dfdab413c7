"""ROS 2 bus backend over real DDS on loopback: nacbot Nodes, plain rclpy, and Cyclone DDS peers."""
from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.ros_clients import rosenv

REASON = rosenv.have_ros()
pytestmark = pytest.mark.skipif(REASON is not None, reason=REASON or "")
ENV = rosenv.apply() if REASON is None else {}
CLIENTS = Path(__file__).resolve().parent / "ros_clients"


@pytest.fixture
def buses():
    from agent.core.bus import make_bus
    made = []

    def factory(**kw):
        b = make_bus("ros2", **kw)
        made.append(b)
        return b
    yield factory
    for b in made:
        b.shutdown()


def wait(pred, timeout=10.0, poke=None) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        if poke:
            poke()
        time.sleep(0.05)
    return bool(pred())


def test_two_nodes_talk_over_dds_with_standard_types(buses):
    from agent.core.msgs import Image, Odometry, String, image_from_array, image_to_array, stamp
    from agent.core.node import Node
    from agent.core.bus.base import SENSOR_QOS
    a, b = buses(), buses()
    talker, listener = Node("talker", a), Node("listener", b)
    texts, odoms, images = [], [], []
    p_txt = talker.create_publisher(String, "/chat")
    p_odom = talker.create_publisher(Odometry, "/odom")
    p_img = talker.create_publisher(Image, "/camera/color/image_raw", SENSOR_QOS)
    listener.create_subscription(String, "/chat", texts.append)
    listener.create_subscription(Odometry, "/odom", odoms.append)
    listener.create_subscription(Image, "/camera/color/image_raw", images.append, SENSOR_QOS)
    a.start(), b.start()
    rgb = (np.arange(240 * 320 * 3) % 251).astype(np.uint8).reshape(240, 320, 3)
    o = Odometry(child_frame_id="base_link")
    o.pose.pose.position.x = 1.25

    def poke():
        p_txt.publish(String("hello"))
        p_odom.publish(o)
        p_img.publish(image_from_array(rgb, "rgb8", stamp(a.now(), "camera_link")))
    assert wait(lambda: texts and odoms and images, 15, poke)
    assert texts[0].data == "hello"
    assert odoms[0].pose.pose.position.x == 1.25 and odoms[0].child_frame_id == "base_link"
    assert np.array_equal(image_to_array(images[0]), rgb) and images[0].header.frame_id == "camera_link"
    names: list[str] = []

    def both_named() -> bool:  # graph discovery can trail the first messages on a loaded machine
        names[:] = a.node.get_node_names()
        return "talker" in names and "listener" in names
    wait(both_named, 10)
    assert "talker" in names and "listener" in names  # every nacbot Node is an rclpy node
    assert abs(a.now() - time.time()) < 5.0  # ROS (wall) clock


def test_latched_map_reaches_late_subscriber_and_services_cross_processes(buses):
    from agent.core.bus.base import LATCHED_QOS
    from agent.core.msgs import OccupancyGrid
    from agent.core.node import Node
    a, b = buses(), buses()
    ten = Node("ten", a)
    pub = ten.create_publisher(OccupancyGrid, "/map", LATCHED_QOS)
    ten.create_service("/ten/echo", lambda req: {"twice": req["n"] * 2})
    ten.create_service("/ten/broken", lambda req: 1 / 0)
    a.start(), b.start()
    grid = OccupancyGrid(data=np.array([-1, 0, 100, 50], np.int8))
    grid.info.width, grid.info.height = 2, 2
    pub.publish(grid)
    time.sleep(0.5)
    maps = []
    gui = Node("gui", b)
    gui.create_subscription(OccupancyGrid, "/map", maps.append, LATCHED_QOS)  # joins after the publish
    assert wait(lambda: maps, 10)
    assert maps[0].data.tolist() == [-1, 0, 100, 50] and maps[0].data.dtype == np.int8
    assert gui.call_async("/ten/echo", {"n": 21}).result(timeout=10) == {"twice": 42}
    with pytest.raises(RuntimeError, match="ZeroDivisionError"):
        gui.call_async("/ten/broken", {}).result(timeout=10)
    assert ten.call_async("/ten/echo", {"n": 2}).result(timeout=5) == {"twice": 4}  # same process: no DDS


def test_missing_service_fails_with_clear_error(buses):
    from agent.core.node import Node
    a = buses(service_timeout=1.0)
    n = Node("asker", a)
    a.start()
    with pytest.raises(LookupError, match="no service named '/nobody'"):
        n.call_async("/nobody", {}).result(timeout=10)


def test_actions_work_across_buses(buses):
    from agent.core.bus.actions import GoalStatus
    from agent.core.node import Node
    a, b = buses(), buses()
    server = Node("server", a)

    def on_goal(h):
        if not h.goal.get("ok"):
            return "bad goal"
        server.create_timer(0.2, lambda: h.active and h.succeed({"at": h.goal["ok"]}))
        return None
    server.create_action_server("/drive2", on_goal, lambda h: h.canceled())
    done = []
    client = Node("client", b).create_action_client("/drive2")
    a.start(), b.start()
    time.sleep(1.0)  # result/feedback topics discovered
    handle = client.send_goal({"ok": 7}, done_cb=lambda s, r: done.append((s, r))).result(timeout=10)
    assert handle.accepted
    status, result = handle.result.result(timeout=10)
    assert status == GoalStatus.SUCCEEDED and result == {"at": 7}
    rejected = client.send_goal({"ok": 0}).result(timeout=10)
    assert not rejected.accepted and rejected.reason == "bad goal"


def test_namespace_prefixes_every_topic(buses):
    from agent.core.msgs import String
    from agent.core.node import Node
    r1, r2, plain = buses(namespace="robot1"), buses(namespace="robot2"), buses()
    got1, got2, seen = [], [], []
    Node("a", r1).create_subscription(String, "/nac/user_text", got1.append)
    Node("b", r2).create_subscription(String, "/nac/user_text", got2.append)
    Node("c", plain).create_subscription(String, "/robot1/nac/user_text", seen.append)
    pub = Node("p", plain).create_publisher(String, "/robot1/nac/user_text")
    for b in (r1, r2, plain):
        b.start()
    assert wait(lambda: got1 and seen, 10, lambda: pub.publish(String("to robot1")))
    assert got1[0].data == "to robot1" and not got2
    assert r1.full_name("/cmd_vel") == "/robot1/cmd_vel" and r1.full_name("/robot1/cmd_vel") == "/robot1/cmd_vel"


def test_hostile_ros_input_is_rejected_with_reason(buses, caplog):
    """A raw rclpy node (no nacbot code) sends NaN goals, huge strings and a 1 kHz flood."""
    import rclpy
    from geometry_msgs.msg import PoseStamped as RosPoseStamped
    from std_msgs.msg import String as RosString
    from agent.core.msgs import PoseStamped, String
    from agent.core.node import Node
    a = buses()
    goals, texts = [], []
    n = Node("ten", a)
    n.create_subscription(PoseStamped, "/goal_pose", goals.append)
    n.create_subscription(String, "/nac/user_text", texts.append)
    a.start()
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx)
    try:
        raw = rclpy.create_node("hostile", context=ctx)
        gp = raw.create_publisher(RosPoseStamped, "/goal_pose", 10)
        tp = raw.create_publisher(RosString, "/nac/user_text", 1000)
        assert wait(lambda: gp.get_subscription_count() > 0 and tp.get_subscription_count() > 0, 10)
        bad = RosPoseStamped()
        bad.header.frame_id = "map"
        bad.pose.position.x = math.nan
        bad.pose.orientation.w = 1.0
        gp.publish(bad)
        tp.publish(RosString(data="x" * 1_000_000))
        time.sleep(1.2)  # the token buckets refill
        for i in range(1000):  # 1 kHz for a second
            tp.publish(RosString(data=f"flood {i}"))
            time.sleep(0.001)
        good = RosPoseStamped()
        good.header.frame_id = "map"
        good.pose.position.x = 1.0
        good.pose.orientation.w = 1.0
        time.sleep(0.5)
        gp.publish(good)
        assert wait(lambda: goals, 5)
        time.sleep(0.5)
    finally:
        rclpy.shutdown(context=ctx)
    assert len(goals) == 1 and goals[0].pose.position.x == 1.0  # NaN never reached node code
    assert all(len(t.data) < 4000 for t in texts)
    assert 1 <= len(texts) < 100  # flood cut to ~5 Hz (+ burst), not 1000 callbacks
    assert a.rejected["/goal_pose"] >= 1 and a.rejected["/nac/user_text"] >= 900
    logged = " ".join(r.getMessage() for r in caplog.records)
    assert "is nan (must be finite)" in logged and "limit 4000" in logged and "messages/s" in logged


def test_cyclone_dds_peer_is_wire_compatible(buses):
    """Independent DDS (cyclonedds, hand-written IDL) talks String and Odometry with nacbot's rclpy node."""
    from agent.core.msgs import Odometry, String
    from agent.core.node import Node
    from agent.core.bus.base import SENSOR_QOS
    a = buses()
    n = Node("sim", a)
    got = []
    n.create_subscription(String, "/nac/user_text", got.append)
    pub = n.create_publisher(Odometry, "/odom", SENSOR_QOS)
    o = Odometry(child_frame_id="base_link")
    o.header.frame_id = "odom"
    o.pose.pose.position.x, o.pose.pose.position.y = 0.5, -2.0
    n.create_timer(0.05, lambda: pub.publish(o))
    a.start()
    proc = subprocess.run([sys.executable, str(CLIENTS / "cyclone_client.py"), "--domain", ENV["ROS_DOMAIN_ID"],
                           "--timeout", "30"], env={**__import__("os").environ, **ENV},
                          capture_output=True, text=True, timeout=60)
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["odom_count"] >= 5 and out["child_frame_id"] == "base_link" and out["frame_id"] == "odom"
    assert (out["x"], out["y"]) == (0.5, -2.0)
    assert wait(lambda: got, 5) and got[0].data == "go to the red box"


def test_tf_without_tf2_msgs_is_bridged_over_dds(buses):
    """/tf reaches a second process-level bus and stays local too, with or without tf2_msgs."""
    from agent.core.msgs import TFMessage, TransformStamped, Transform, Vector3
    from agent.core.node import Node
    a, b = buses(), buses()
    local, remote = [], []
    pub = Node("sim", a).create_publisher(TFMessage, "/tf")
    Node("vlm", a).create_subscription(TFMessage, "/tf", local.append)
    Node("gui", b).create_subscription(TFMessage, "/tf", remote.append)
    a.start(), b.start()
    msg = TFMessage([TransformStamped(child_frame_id="base_link", transform=Transform(translation=Vector3(1, 2, 0)))])
    assert wait(lambda: local and remote, 10, lambda: pub.publish(msg))
    assert remote[0].transforms[0].child_frame_id == "base_link"
    assert remote[0].transforms[0].transform.translation.y == 2.0
    time.sleep(0.3)
    n_local = len(local)
    pub.publish(msg)
    time.sleep(0.5)
    assert len(local) == n_local + 1  # delivered once, not echoed back from DDS


def test_bad_callback_does_not_stop_the_bus(buses):
    from agent.core.msgs import String
    from agent.core.node import Node
    a = buses()
    n = Node("n", a)
    ok = []
    n.create_subscription(String, "/x", lambda m: 1 / 0)
    n.create_subscription(String, "/x", ok.append)
    pub = n.create_publisher(String, "/x")
    a.start()
    assert wait(lambda: len(ok) >= 2, 10, lambda: pub.publish(String("hi")))
    assert any(isinstance(e, ZeroDivisionError) for _, e in a.errors)


def test_call_soon_runs_on_the_executor_thread(buses):
    import threading
    a = buses()
    seen = []
    a.start()
    for _ in range(3):
        threading.Thread(target=lambda: a.call_soon(lambda: seen.append(threading.current_thread().name))).start()
    assert wait(lambda: len(seen) == 3, 5)
    assert set(seen) == {"nacbot-ros2"}
