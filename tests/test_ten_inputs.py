"""The TEN's inputs through the real bus, without a world: typed decoding of /llm/directive, /vlm/objects and
/vlm/request_scan (agent.core.payloads), refusals with a clear status and no motion, and the Task record's
enum-typed, declared state."""
from __future__ import annotations

import json

import pytest

from agent.core.bus import InProcBus
from agent.core.msgs import String, Twist
from agent.core.node import Node
from ten.config import TenConfig
from ten.node import TaskExecutionNode
from ten.tasks import Task, TaskKind, TaskState


@pytest.fixture()
def rig():
    bus = InProcBus(realtime_factor=None)
    ten = TaskExecutionNode(bus, TenConfig())
    probe = Node("probe", bus)
    status: list[dict] = []
    cmds: list[tuple[float, float]] = []
    probe.create_subscription(String, "/ten/status", lambda m: status.append(json.loads(m.data)))
    probe.create_subscription(Twist, "/cmd_vel", lambda m: cmds.append((m.linear.x, m.angular.z)))
    pubs = {t: probe.create_publisher(String, t) for t in ("/llm/directive", "/vlm/objects", "/vlm/request_scan")}

    def send(topic: str, data: str) -> None:
        pubs[topic].publish(String(data))
        bus.spin_until(lambda: False, timeout=0.3)

    yield bus, ten, send, status, cmds
    ten.destroy()
    probe.destroy()


def test_malformed_directives_fail_clearly_and_the_robot_stays_stopped(rig):
    bus, ten, send, status, cmds = rig
    for data in ("not json", "[1, 2]", '"a string"'):
        n = len(status)
        send("/llm/directive", data)
        s = next(s for s in status[n:] if s["state"] == "failed")
        assert s["goal"] is None and s["message"].startswith("invalid directive: Directive: ") and s["reason"]
    # a JSON object that breaks the Directive model is refused under its own id, with the field named
    send("/llm/directive", json.dumps({"id": "k1", "intent": "move", "motion": {"kind": "spin", "amount": 1}}))
    s = next(s for s in status if (s.get("goal") or {}).get("id") == "k1")
    assert s["state"] == "failed" and s["message"].startswith("refused: Directive: motion.kind")
    # the TEN's own bounds keep their wording when the model would refuse too
    send("/llm/directive", json.dumps({"id": "k2", "intent": "move", "target": [1],
                                       "motion": {"kind": "forward", "amount": 40}}))
    s = next(s for s in status if (s.get("goal") or {}).get("id") == "k2")
    assert s["state"] == "failed" and "limit of 5 m" in s["reason"]
    # not the TEN's intent: no answer at all, even when malformed
    n = len(status)
    send("/llm/directive", json.dumps({"id": "k3", "intent": "dance", "target": 5}))
    assert not [s for s in status[n:] if (s.get("goal") or {}).get("id") == "k3"]
    assert ten.task is None and cmds and all(c == (0.0, 0.0) for c in cmds)
    assert not bus.errors


def test_object_memory_takes_only_valid_messages_and_bad_scan_requests_are_ignored(rig):
    bus, ten, send, status, cmds = rig
    box = {"id": "box_1", "label": "box", "confidence": 0.9, "position": [1.0, 0.0, 0.2]}
    send("/vlm/objects", json.dumps([box]))
    assert set(ten.objects) == {"box_1"}
    send("/vlm/objects", json.dumps([{"id": "cup_1", "label": "cup", "position": [1.0, 0.0]}]))  # breaks the model
    send("/vlm/objects", json.dumps({"objects": [box]}))   # not the contract's list
    send("/vlm/objects", "{bad")
    assert set(ten.objects) == {"box_1"}                     # the last good memory is kept
    for data in ("{bad", json.dumps({"reason": "no id"}), json.dumps({"object_id": ["a"]})):
        send("/vlm/request_scan", data)
    send("/vlm/request_scan", json.dumps({"object_id": "box_1"}))  # valid, but no task is driving to it
    assert ten.task is None and not bus.errors


def test_task_state_is_an_enum_of_the_wire_strings_and_the_record_is_declared():
    t = Task("a", "goto")
    assert t.state is TaskState.PLANNING and t.kind is TaskKind.GOTO
    t.state = "searching"                      # behaviours name their state as a string
    assert t.state is TaskState.SEARCHING and t.state == "searching" and json.dumps(t.state) == '"searching"'
    assert t.state.active and not t.state.terminal and TaskState.CANCELED.terminal
    with pytest.raises(ValueError):
        t.state = "dancing"
    with pytest.raises(ValueError):
        Task("b", "teleport")
    with pytest.raises(AttributeError):
        t.labels = "x"                         # slots: no attribute beyond the declared ones
