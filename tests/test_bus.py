"""The in-process bus: ordering, timers on bus time, latched topics, services, actions."""
from __future__ import annotations

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.bus.actions import GoalStatus
from agent.core.msgs import String
from agent.core.node import Node


def test_pubsub_and_timer_order():
    bus = InProcBus(realtime_factor=None)
    node = Node("t", bus)
    got: list[tuple[float, str]] = []
    node.create_subscription(String, "/x", lambda m: got.append((bus.now(), m.data)))
    pub = node.create_publisher(String, "/x")
    node.create_timer(0.1, lambda: pub.publish(String("tick")))
    bus.spin_until(lambda: len(got) >= 3, timeout=5.0)
    assert [g[1] for g in got] == ["tick"] * 3
    assert abs(got[0][0] - 0.1) < 1e-9 and abs(got[2][0] - 0.3) < 1e-9


def test_latched_topic_reaches_late_subscriber():
    bus = InProcBus(realtime_factor=None)
    node = Node("t", bus)
    node.create_publisher(String, "/map", LATCHED_QOS).publish(String("m1"))
    got = []
    node.create_subscription(String, "/map", lambda m: got.append(m.data), LATCHED_QOS)
    bus.spin_until(lambda: bool(got), timeout=1.0)
    assert got == ["m1"]


def test_failing_callback_does_not_stop_bus():
    bus = InProcBus(realtime_factor=None)
    node = Node("t", bus)
    got = []
    node.create_subscription(String, "/x", lambda m: 1 / 0)
    node.create_subscription(String, "/x", lambda m: got.append(m.data))
    bus.publish("/x", String("a"))
    bus.spin_until(lambda: bool(got), timeout=1.0)
    assert got == ["a"] and len(bus.errors) == 1


def test_service_call_from_other_thread():
    bus = InProcBus(realtime_factor=None)
    node = Node("t", bus)
    node.create_service("/add", lambda req: req["a"] + req["b"])
    node.create_timer(0.05, lambda: None)
    bus.start()
    try:
        assert bus.call("/add", {"a": 2, "b": 3}, timeout=2.0) == 5
    finally:
        bus.shutdown()


def test_action_accept_feedback_cancel_and_reject():
    bus = InProcBus(realtime_factor=None)
    server_node, client_node = Node("srv", bus, namespace="robot1"), Node("cli", bus, namespace="robot1")
    active = {}

    def on_goal(h):
        if h.goal.get("bad"):
            return "bad goal"
        active["h"] = h
        h.publish_feedback({"remaining": 1.0})
        return None

    server_node.create_action_server("navigate", on_goal, lambda h: h.canceled({"why": "asked"}))
    client = client_node.create_action_client("navigate")
    fb, done = [], []
    fut = client.send_goal({"x": 1}, feedback_cb=fb.append, done_cb=lambda s, r: done.append((s, r)))
    bus.spin_until(lambda: fut.done() and bool(fb), timeout=1.0)
    handle = fut.result()
    assert handle.accepted and fb == [{"remaining": 1.0}]
    handle.cancel()
    bus.spin_until(lambda: bool(done), timeout=1.0)
    assert done[0][0] == GoalStatus.CANCELED
    fut2 = client.send_goal({"bad": True})
    bus.spin_until(fut2.done, timeout=1.0)
    assert not fut2.result().accepted and fut2.result().reason == "bad goal"
