"""Bus envelopes (action feedback/result) are decoded by agent.core.payloads: a bad one is logged and
ignored, the goal still ends with its real result, and no callback fails."""
from __future__ import annotations

import logging

from agent.core.bus import InProcBus
from agent.core.bus.actions import GoalStatus
from agent.core.msgs import String
from agent.core.node import Node


def test_malformed_action_feedback_and_result_are_ignored_and_the_real_result_lands(caplog) -> None:
    bus = InProcBus(realtime_factor=None)
    server_node, client_node = Node("srv", bus), Node("cli", bus)
    held = {}

    def on_goal(h):
        held["h"] = h
        return None
    server_node.create_action_server("/drive", on_goal, lambda h: h.canceled())
    client = client_node.create_action_client("/drive")
    fb, done = [], []
    fut = client.send_goal({"x": 1}, feedback_cb=fb.append, done_cb=lambda s, r: done.append((s, r)))
    bus.spin_until(fut.done, timeout=1.0)
    gid = fut.result().goal_id
    with caplog.at_level(logging.WARNING):
        for topic, data in (("/drive/_action/feedback", "{not json"),
                            ("/drive/_action/feedback", '{"feedback": {"x": 1}}'),
                            ("/drive/_action/result", f'{{"goal_id": "{gid}", "status": "done"}}'),
                            ("/drive/_action/result", '[1, 2]')):
            bus.publish(topic, String(data))
        while bus.spin_once(max_wait=0.01):  # deliver everything queued
            pass
    assert fb == [] and done == [] and not fut.result().result.done()   # nothing taken from the bad ones
    assert "ActionResult: status" in caplog.text and "ActionFeedback: goal_id" in caplog.text
    held["h"].publish_feedback({"remaining": 0.5})
    held["h"].succeed({"at": 1})
    bus.spin_until(lambda: bool(done), timeout=1.0)
    assert fb == [{"remaining": 0.5}] and done == [(GoalStatus.SUCCEEDED, {"at": 1})]
    assert bus.errors == []
