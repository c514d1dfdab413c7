"""Every reply to its own asker (issue K): envelopes, in_reply_to, bad payloads, conversation mode,
choice ids, and the LLMNode's watch on the TEN and perception.

The real LLMNode runs on a real in-process bus; a test node plays the VLM's object memory and the
TEN's status (as tests/test_llm_node.py does), and a real SAPIEN world is used where the robot
must actually drive. Bus time only advances through timers, so the watch tests give the bus a
steady /odom beat (as the base driver does) and wait on bus time with ``spin_until``.
"""
from __future__ import annotations

import json
from typing import Any

import pytest

from agent.core.bus import InProcBus
from agent.client import RobotClient
from agent.llm.config import LlmConfig
from agent.llm.node import LOST_TEN, LLMNode
from agent.core.msgs import Odometry, String, json_msg
from agent.core.node import Node
from test_llm_node import DEMO

OBJECTS = DEMO[:6]  # the LLMNode tests' memory without the sofa


class Rig:
    """Bus + LLMNode + a tester node that plays the VLM (memory, detections) and the TEN (status)."""

    def __init__(self, objects: list[dict] = OBJECTS, cfg: LlmConfig | None = None, beat: bool = False):
        self.bus = InProcBus(realtime_factor=None)
        self.node = LLMNode(self.bus, cfg or LlmConfig())
        self.t = Node("tester", self.bus)
        self.replies: list[dict] = []
        self.directives: list[dict] = []
        self.t.create_subscription(String, "/nac/reply", lambda m: self.replies.append(json.loads(m.data)))
        self.t.create_subscription(String, "/llm/directive", self._on_directive)
        self.pub_text = self.t.create_publisher(String, "/nac/user_text")
        self.pub_status = self.t.create_publisher(String, "/ten/status")
        self.pub_det = self.t.create_publisher(String, "/vlm/detections")
        self.pub_odom = self.t.create_publisher(Odometry, "/odom")
        self.t.create_publisher(String, "/vlm/objects").publish(json_msg(objects))
        self.pub_det.publish(json_msg({"stamp": 0.0, "perception": "simulator ground truth", "objects": []}))
        self.pub_odom.publish(Odometry())
        self.ten_alive = True   # the played TEN sends a stamped heartbeat each second while alive
        self.vlm_alive = True   # the played VLM sends detections 3 times a second while alive
        self.stop_at: float | None = None
        if beat:  # the base driver's /odom beat (20 Hz): bus time advances, the LLMNode's watch runs
            self.t.create_timer(0.05, lambda: self.pub_odom.publish(Odometry()))
            self.t.create_timer(1.0, self._heartbeat)
            self.t.create_timer(1 / 3, lambda: self.vlm_alive and self.pub_det.publish(
                json_msg({"stamp": self.bus.now(), "perception": "simulator ground truth", "objects": []})))
        self.spin()

    def _on_directive(self, m: String) -> None:
        d = json.loads(m.data)
        self.directives.append(d)
        if d["intent"] == "stop" and self.stop_at is None:
            self.stop_at = self.bus.now()

    def _heartbeat(self) -> None:
        if not self.ten_alive:
            return
        active = [d for d in self.directives if d["intent"] != "stop"]
        goal = {"id": active[-1]["id"]} if active else None
        state = "searching" if active and active[-1]["intent"] == "find" else ("navigating" if active else "idle")
        self.pub_status.publish(json_msg({"state": state, "goal": goal, "progress": 0.1, "message": "",
                                          "stamp": self.bus.now(), "heartbeat": True}))

    def spin(self) -> None:
        for _ in range(30):
            if not self.bus._drain():
                break

    def send(self, payload: Any) -> list[dict]:
        """Publish anything on /nac/user_text (a dict becomes an envelope); the replies it caused."""
        n = len(self.replies)
        self.pub_text.publish(String(json.dumps(payload)) if isinstance(payload, dict) else payload)
        self.spin()
        return self.replies[n:]

    def status(self, gid: str, state: str, message: str = "") -> list[dict]:
        n = len(self.replies)
        self.pub_status.publish(json_msg({"state": state, "goal": {"id": gid}, "progress": 0.5, "message": message}))
        self.spin()
        return self.replies[n:]

    def motions(self) -> list[dict]:
        return [d for d in self.directives if d["intent"] != "stop"]


def test_two_interleaved_askers_each_get_only_their_own_replies():
    r = Rig()
    a = r.send({"text": "go to the red box", "id": "alice-1"})
    b = r.send({"text": "where is the blue box", "id": "bob-1"})
    assert [x["kind"] for x in a] == ["ack"] and a[0]["in_reply_to"] == "alice-1"
    assert len(b) == 1 and b[0]["in_reply_to"] == "bob-1" and b[0]["kind"] == "answer" and "box" in b[0]["text"]
    c = r.send({"text": "what are you doing", "id": "bob-2"})
    assert c[0]["in_reply_to"] == "bob-2" and "red box" in c[0]["text"]
    res = r.status(r.motions()[-1]["id"], "succeeded")  # the TEN finishes alice's task after bob's turns
    assert len(res) == 1 and res[0]["in_reply_to"] == "alice-1" and res[0]["final"] and "reached" in res[0]["text"]
    assert all(x["in_reply_to"] in ("alice-1", "bob-1", "bob-2") for x in r.replies)


def test_two_robot_clients_match_replies_by_in_reply_to_not_order():
    r = Rig()
    alice, bob = RobotClient(r.bus, name="alice"), RobotClient(r.bus, name="bob")
    aid = alice.send("go to the red box")
    bid = bob.send("where is the blue box")
    r.spin()
    bt = bob.wait(timeout=0.0)  # bob's answer came; alice's ack is not bob's
    assert bt.id == bid and bt.status == "answered" and "blue box" in bt.reply
    assert [x["in_reply_to"] for x in bt.replies] == [bid]
    r.status(r.motions()[-1]["id"], "succeeded")
    at = alice.wait(timeout=0.0)
    assert at.id == aid and at.reply.startswith("I reached the red box")
    assert [x["kind"] for x in at.replies] == ["ack", "result"] and all(x["in_reply_to"] == aid for x in at.replies)
    assert at.directive["intent"] == "navigate" and at.target_id == "box_red"
    assert aid != bid and len({alice.send("hello"), alice.send("hello")}) == 2  # ids are unique per turn
    r.spin()
    alice.wait(timeout=0.0)
    bob.send("go to the chair")
    r.spin()
    q = bob.wait(timeout=0.0)
    assert q.status == "clarify" and sorted(c["id"] for c in q.reply_msg["choices"]) == ["chair_1", "chair_2"]
    bob.send("the black one", choice="chair_2")  # a button: the id, never the words
    r.spin()
    assert bob.wait(timeout=0.0).replies[0]["kind"] == "ack" and r.motions()[-1]["target_id"] == "chair_2"


def test_preempted_task_result_goes_to_its_asker():
    r = Rig()
    r.send({"text": "go to the red box", "id": "a1"})
    out = r.send({"text": "turn left 90 degrees", "id": "b1"})
    stopped = [x for x in out if x["kind"] == "result"]
    assert len(stopped) == 1 and stopped[0]["in_reply_to"] == "a1" and stopped[0]["status"] == "canceled"
    assert "because of your new request" in stopped[0]["text"] and "red box" in stopped[0]["text"]
    acks = [x for x in out if x["kind"] == "ack"]
    assert len(acks) == 1 and acks[0]["in_reply_to"] == "b1"
    out = r.send({"text": "stop", "id": "c1"})
    assert {x["in_reply_to"] for x in out if "Stopped:" in x["text"]} == {"b1"}
    assert [x["in_reply_to"] for x in out if x["text"] == "Stopped."] == ["c1"]


def test_bracket_bomb_is_refused_not_a_crash():
    from agent.core.bus.ros_convert import request_id
    bomb = '{"id": "b1", "x": ' + "[" * 5000 + "]" * 5000 + "}"  # nested deep enough to exhaust json's stack
    assert request_id(bomb) == "b1"  # read by its field when the JSON cannot be parsed
    assert request_id("{" * 5000) is None
    r = Rig(cfg=LlmConfig(max_chars=20_000))  # long enough to reach the envelope parser
    out = r.send(String(bomb))
    assert len(out) == 1 and out[0]["final"] and out[0]["kind"] in ("error", "answer") and r.directives == []
    assert r.send({"text": "go to the red box", "id": "ok"})[0]["kind"] == "ack"


def test_plain_text_still_works_and_has_no_in_reply_to():
    r = Rig()
    out = r.send(String("go to the red box"))
    assert out[0]["kind"] == "ack" and out[0].get("in_reply_to") is None
    assert r.motions()[-1]["target_id"] == "box_red"
    out = r.send(String('{"not": "an envelope"}'))  # JSON-looking text is refused, not parsed into motion
    assert len(out) == 1 and out[0]["kind"] == "error" and "envelope" in out[0]["text"]
    assert len(r.motions()) == 1


@pytest.mark.parametrize("payload, rid, why", [
    (None, None, "got nothing"),
    (7, None, "got int"),
    ({"text": "go to the red box", "id": "d1"}, "d1", "got dict"),  # a dict where a String belongs
    (String(None), None, "held nothing"),
    (String(12), None, "held int"),
    (String({"text": "go to the red box", "id": "d2"}), "d2", "held dict"),
    (String('{"text": 5, "id": "d3"}'), "d3", '"text" must be a string'),
    (String('{"text": ["turn", "left"], "id": 9}'), 9, '"text" must be a string'),
    (String('{"text": "turn left", "id": {"x": 1}}'), None, "request id"),
    (String('{"text": "turn left", "id": "d4", "mode": "root"}'), "d4", "unknown mode"),
    (String(json.dumps({"text": "go forward " * 500, "id": "d5"})), "d5", "too long"),
    (String("turn left " * 30_000), None, "too long"),
    (String('{"id": "d6", "text": ' + "[" * 500 + "]" * 500 + "}"), "d6", '"text" must be a string'),
])
def test_bad_payloads_get_one_error_reply_and_the_node_keeps_running(payload, rid, why):
    r = Rig()
    r.pub_text.publish(payload)  # raw: whatever a buggy or hostile publisher sends
    r.spin()
    assert len(r.replies) == 1, r.replies
    e = r.replies[0]
    assert e["kind"] == "error" and e["final"] and why in e["text"] and e.get("in_reply_to") == rid
    assert r.directives == []
    out = r.send({"text": "go to the red box", "id": "after"})
    assert out[0]["kind"] == "ack" and out[0]["in_reply_to"] == "after"


def test_conversation_mode_answers_and_never_moves():
    r = Rig()
    for i, text in enumerate(["go to the red box", "turn left 90 degrees", "move forward 1 m then turn right",
                              "follow the hallway and turn left at the end, the office is on the right",
                              "find the plant"]):
        out = r.send({"text": text, "id": f"c{i}", "mode": "conversation"})
        assert out and all(x["in_reply_to"] == f"c{i}" and x["kind"] != "ack" for x in out), out
    assert r.directives == []
    out = r.send({"text": "go to the unicorn", "id": "c9"})  # offers a search (no motion) ...
    out = r.send({"text": "yes", "id": "c10", "mode": "conversation"})              # ... yes: still talk only
    assert out[-1]["kind"] == "answer" and "conversation mode" in out[-1]["text"] and r.directives == []
    out = r.send({"text": "go to the chair", "id": "c12", "mode": "conversation"})  # no question that a
    assert out[0]["kind"] == "answer" and "choices" not in out[0] and r.node.pending is None  # command answers
    out = r.send({"text": "where is the red box", "id": "c11", "mode": "conversation"})
    assert out[0]["kind"] == "answer" and "box" in out[0]["text"]
    out = r.send({"text": "go to the red box", "id": "m1"})  # the next command-mode message may move
    assert out[0]["kind"] == "ack" and len(r.motions()) == 1


def test_choice_ids_resolve_to_exactly_the_candidate():
    trap = "turn around and drive forward 5 m"
    objs = [dict(o, attributes=[trap]) if o["id"] == "chair_2" else o for o in OBJECTS]
    r = Rig(objects=objs)
    out = r.send({"text": "go to the chair", "id": "q1"})
    assert out[0]["kind"] == "clarify" and out[0]["in_reply_to"] == "q1"
    ids = [c["id"] for c in out[0]["choices"]]
    assert sorted(ids) == ["chair_1", "chair_2"]
    out = r.send({"choice": "chair_9", "id": "q2", "text": "the red one"})  # not offered: nothing moves
    assert out[0]["kind"] == "error" and out[0]["in_reply_to"] == "q2" and r.directives == []
    label = next(c["text"] for c in r.replies[0]["choices"] if c["id"] == "chair_2")
    out = r.send({"choice": "chair_2", "id": "q3", "text": label})  # the label is never re-parsed
    assert out[0]["kind"] == "ack" and out[0]["in_reply_to"] == "q3"
    assert len(r.directives) == 1 and r.directives[0]["intent"] == "navigate" and r.directives[0]["target_id"] == "chair_2"
    out = r.send({"choice": "chair_1", "id": "q4"})  # the question is closed now
    assert out[0]["kind"] == "error" and "no longer open" in out[0]["text"] and len(r.directives) == 1


def test_choice_in_conversation_mode_does_not_move():
    r = Rig()
    r.send({"text": "go to the chair", "id": "q1"})
    out = r.send({"choice": "chair_1", "id": "q2", "mode": "conversation"})
    assert out[0]["kind"] == "answer" and out[0]["in_reply_to"] == "q2" and r.directives == []


def test_ten_silence_stops_the_task_tells_its_asker_and_refuses_motion():
    cfg = LlmConfig()
    r = Rig(cfg=cfg, beat=True)
    r.bus.spin_until(lambda: r.node.ten.heard is not None, timeout=3.0)
    out = r.send({"text": "go to the red box", "id": "a1"})
    assert out[0]["kind"] == "ack" and r.motions()[-1]["target_id"] == "box_red"
    r.bus.spin_until(lambda: False, timeout=3.0)  # the TEN reports: the task keeps running
    assert not r.node.task.done and r.stop_at is None
    r.send({"text": "where is the blue box", "id": "b1"})  # someone else talks meanwhile
    r.ten_alive = False
    last = r.node.ten.heard
    assert r.bus.spin_until(lambda: r.stop_at is not None, timeout=10.0)
    lost = [x for x in r.replies if x["text"] == LOST_TEN]
    assert len(lost) == 1 and lost[0]["in_reply_to"] == "a1" and lost[0]["final"] and lost[0]["kind"] == "result"
    assert lost[0]["status"] == "failed" and "no status" in lost[0]["reason"]
    assert cfg.ten_silence_s <= r.stop_at - last <= cfg.ten_silence_s + 0.1  # on the next /odom after the limit
    assert r.node.task.done
    n = len(r.directives)
    out = r.send({"text": "turn left 90 degrees", "id": "a2"})
    assert out[0]["kind"] == "error" and "lost my task execution" in out[0]["text"] and out[0]["in_reply_to"] == "a2"
    assert len(r.directives) == n
    out = r.send({"text": "what can you do", "id": "a3"})  # talking still works
    assert out[0]["kind"] == "answer"
    r.ten_alive = True
    assert r.bus.spin_until(lambda: r.node.ten.lost is None, timeout=3.0)
    out = r.send({"text": "turn left 90 degrees", "id": "a4"})
    assert out[0]["kind"] == "ack" and r.motions()[-1]["intent"] == "move"


def test_silent_ten_at_request_time_refuses_motion():
    r = Rig(beat=True)
    r.bus.spin_until(lambda: r.node.ten.heard is not None, timeout=3.0)
    r.ten_alive = False
    r.bus.spin_until(lambda: False, timeout=4.0)
    out = r.send({"text": "go to the red box", "id": "x1"})
    assert out[0]["kind"] == "error" and "lost my task execution" in out[0]["text"] and r.motions() == []


def test_perception_silence_during_a_search_is_said_once():
    cfg = LlmConfig()
    r = Rig(objects=[], cfg=cfg, beat=True)
    out = r.send({"text": "find the plant", "id": "f1"})
    assert out[0]["kind"] == "ack" and r.motions()[-1]["intent"] == "find"
    r.bus.spin_until(lambda: False, timeout=cfg.perception_silence_s + 1.0)
    assert not [x for x in r.replies if "camera frames" in x["text"]]  # perception alive: nothing to say
    r.vlm_alive = False
    assert r.bus.spin_until(lambda: any("camera frames" in x["text"] for x in r.replies),
                            timeout=cfg.perception_silence_s + 2.0)
    r.bus.spin_until(lambda: False, timeout=3 * cfg.perception_silence_s)
    said = [x for x in r.replies if "camera frames" in x["text"]]
    assert len(said) == 1 and said[0]["kind"] == "progress" and not said[0]["final"] and said[0]["in_reply_to"] == "f1"
    assert not r.node.task.done  # a search without eyes is reported, not ended


def test_config_rejects_non_positive_silence():
    with pytest.raises(ValueError, match="ten_silence_s"):
        LlmConfig(ten_silence_s=0.0)
    with pytest.raises(ValueError, match="perception_silence_s"):
        LlmConfig(perception_silence_s=float("nan"))


# ---------------------------------------------------------------- ROS 2 bus: the inbound rate limit
def _ros_reason() -> str | None:
    from tests.ros_clients import rosenv
    return rosenv.have_ros()


@pytest.mark.skipif(_ros_reason() is not None, reason=str(_ros_reason()))
def test_ros2_rate_limit_answers_every_dropped_request_and_spares_own_publishers():
    """A raw rclpy client floods /nac/user_text: every request gets exactly one reply naming it."""
    import time

    from tests.ros_clients import rosenv
    rosenv.apply()
    import rclpy
    from std_msgs.msg import String as RosString
    from agent.core.bus import make_bus
    bus = make_bus("ros2")
    try:
        LLMNode(bus, LlmConfig(use_embeddings=False))
        seen: list[str] = []
        Node("recorder", bus).create_subscription(String, "/nac/user_text", lambda m: seen.append(m.data))
        page = RobotClient(bus, name="page")  # an in-process publisher, like the page's GuiNode
        bus.start()
        ctx = rclpy.context.Context()
        rclpy.init(context=ctx)
        try:
            from rclpy.executors import SingleThreadedExecutor
            raw = rclpy.create_node("flooder", context=ctx)
            ex = SingleThreadedExecutor(context=ctx)
            ex.add_node(raw)
            replies: list[dict] = []
            raw.create_subscription(RosString, "/nac/reply", lambda m: replies.append(json.loads(m.data)), 100)
            pub = raw.create_publisher(RosString, "/nac/user_text", 100)
            end = time.monotonic() + 15
            while (pub.get_subscription_count() < 2 or raw.count_publishers("/nac/reply") < 1) and time.monotonic() < end:
                ex.spin_once(timeout_sec=0.05)
            time.sleep(0.5)  # the reply reader matches before the burst goes out
            pub.publish(RosString(data=json.dumps({"text": "x" * 5000, "id": "big"})))  # over the 4000 limit
            end = time.monotonic() + 10
            while not any(r.get("in_reply_to") == "big" for r in replies) and time.monotonic() < end:
                ex.spin_once(timeout_sec=0.05)
            big = [r for r in replies if r.get("in_reply_to") == "big"]
            assert len(big) == 1 and big[0]["kind"] == "error" and "limit 4000" in big[0]["text"], replies
            replies.clear()
            time.sleep(0.3)  # the bucket refills the token the long one took
            ids = [f"ros-{i}" for i in range(20)]
            for rid in ids:
                pub.publish(RosString(data=json.dumps({"text": "hello", "id": rid})))
            for _ in range(6):
                pub.publish(RosString(data="hello"))  # plain text: refused ones are answered too
            end = time.monotonic() + 20
            while len([r for r in replies if r.get("final")]) < 26 and time.monotonic() < end:
                ex.spin_once(timeout_sec=0.05)
            mine = [page.send(f"hello number {i}") for i in range(12)]  # well over the 5/s burst
            end = time.monotonic() + 20
            while sum(1 for r in page.replies if r.get("in_reply_to") in mine) < 12 and time.monotonic() < end:
                time.sleep(0.05)
        finally:
            rclpy.shutdown(context=ctx)
        finals = [r for r in replies if r.get("final")]
        by_id = {rid: [r for r in finals if r.get("in_reply_to") == rid] for rid in ids}
        assert all(len(v) == 1 for v in by_id.values()), by_id  # one reply per request, none shifted
        dropped = [rid for rid, v in by_id.items() if "too many requests" in v[0]["text"]]
        answered = [rid for rid, v in by_id.items() if v[0]["kind"] == "answer"]
        assert len(dropped) + len(answered) == 20 and len(dropped) >= 10
        plain = [r for r in finals if r.get("in_reply_to") is None]
        assert len(plain) == 6 and sum("too many requests" in r["text"] for r in plain) >= 5
        refused = len(dropped) + sum("too many requests" in r["text"] for r in plain) + 1  # + the long one
        assert bus.rejected["/nac/user_text"] == refused  # counted once, though two subscriptions saw each
        page_replies = [r for r in page.replies if r.get("in_reply_to") in mine]
        assert len(page_replies) == 12 and all(r["kind"] == "answer" for r in page_replies)  # never rate-limited
        assert len(seen) == len(answered) + len(plain) - sum("too many requests" in r["text"] for r in plain) + 12
    finally:
        bus.shutdown()


# ---------------------------------------------------------------- the whole robot (SAPIEN world)
def test_world_two_askers_preemption_and_a_dead_ten(make_system):
    """Real world and nodes: two people talk while the robot drives; then the TEN dies mid-task."""
    from ten.node import TaskExecutionNode
    system, alice, rec = make_system()
    bob = RobotClient(system.bus, name="bob")
    directives: list[tuple[float, dict]] = []
    watcher = Node("directive_watch", system.bus)
    watcher.create_subscription(String, "/llm/directive",
                                lambda m: directives.append((system.bus.now(), json.loads(m.data))))
    aid = alice.send("go to the red box")
    assert system.bus_wait(lambda: len(rec.moving_cmds()) > 3, timeout=120)
    b = bob.ask("where are you", timeout=120)  # bob asks while alice's task runs
    assert b.status == "answered" and b.replies and all(x["in_reply_to"] == b.id for x in b.replies)
    a = alice.wait(timeout=300)
    assert a.id == aid and a.status == "succeeded", a.to_json()
    assert [x["kind"] for x in a.replies][0] == "ack" and all(x["in_reply_to"] == aid for x in a.replies)
    assert not [x for x in a.replies if "where" in x["text"].lower() and x["kind"] == "answer"]

    # preemption: alice's new task is stopped by bob's request; its result goes to alice
    aid2 = alice.send("turn left 720 degrees")
    assert system.bus_wait(lambda: any(d["intent"] == "move" for _, d in directives), timeout=60)
    b2 = bob.ask("turn right 30 degrees", timeout=120)
    assert b2.status == "succeeded", b2.to_json()
    a2 = alice.wait(timeout=5)
    assert a2.id == aid2 and a2.status == "canceled" and "because of your new request" in a2.reply

    # the TEN dies while a task runs: the LLMNode stops, tells the task's asker, refuses motion
    ten = next(n for n in system.nodes if isinstance(n, TaskExecutionNode))
    alice.send("turn left 720 degrees")
    assert system.bus_wait(lambda: sum(d["intent"] == "move" for _, d in directives) >= 3, timeout=60)
    system.bus.call_soon(ten.destroy)  # on the bus thread: no more status, no more /cmd_vel
    a3 = alice.wait(timeout=120)
    assert a3.reply == LOST_TEN and a3.reply_msg["in_reply_to"] == a3.id and a3.status == "failed", a3.to_json()
    stops = [d for _, d in directives if d["intent"] == "stop"]
    assert stops, "the LLMNode sent a stop directive"
    b3 = bob.ask("go to the red box", timeout=60)
    assert b3.status == "failed" and "lost my task execution" in b3.reply and b3.reply_msg["in_reply_to"] == b3.id
    assert bob.ask("what can you do", timeout=60).status == "answered"  # talking still works


# ---------------------------------------------------------------- many clients at once
QUESTIONS = {"where is the table": "table", "where is the red box": "red box", "where is the blue box": "blue box",
             "where is the door": "door", "where is the sofa": "sofa"}
SOFA = {"id": "sofa_1", "label": "sofa", "confidence": 0.9, "attributes": ["grey"], "position": [-1.5, 1.0, 0.4], "size": [2.0, 0.9, 0.8],
        "room": "living room"}


def misrouted(clients: int = 20, requests: int = 5) -> tuple[int, int, list[str]]:
    """``clients`` RobotClients on threads, ``requests`` questions each, all at once on one LLMNode.

    A turn is misrouted when its final reply does not answer its own question. Returns
    (misrouted, turns, examples). `python -m tests.test_reply_routing` prints the figure.
    """
    import random
    import threading
    bus = InProcBus(realtime_factor=None)
    LLMNode(bus, LlmConfig(use_embeddings=False))
    Node("vlm", bus).create_publisher(String, "/vlm/objects").publish(json_msg(OBJECTS + [SOFA]))
    cs = [RobotClient(bus, name=f"page{i}") for i in range(clients)]
    bus.start()
    bad: list[str] = []
    lock = threading.Lock()

    def user(i: int) -> None:
        rnd = random.Random(i)
        for _ in range(requests):
            q = rnd.choice(sorted(QUESTIONS))
            r = cs[i].ask(q, timeout=60)
            if QUESTIONS[q] not in r.reply or r.status != "answered":
                with lock:
                    bad.append(f"{q!r} -> {r.reply[:60]!r}")
    threads = [threading.Thread(target=user, args=(i,)) for i in range(clients)]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=300)
    finally:
        bus.shutdown()
    return len(bad), clients * requests, bad[:5]


def test_twenty_clients_five_requests_each_none_misrouted():
    bad, total, examples = misrouted(20, 5)
    print(f"misrouted replies: {bad} of {total}")
    assert bad == 0, examples


def ten_loss_latency() -> dict:
    """Bus seconds from the TEN's death mid-drive to the LLMNode's "lost" reply (the faults harness)."""
    from agent.bench import suite_faults as F
    h = F._harness(600.0)
    try:
        assert F._ready(h) and h.drive_far(), "the robot never drove"
        last_status = max(t for t, _ in h.status)
        t0 = h.now
        h.node("TaskExecutionNode").destroy()
        h.run_for(4.0, until=lambda: any(d.get("text") == LOST_TEN for _, d in h.replies))
        t_lost, d = next((t, d) for t, d in h.replies if d.get("text") == LOST_TEN)
        row = h.after(t0, 4.0)
        return {"lost_reply_after_ten_death_s": round(t_lost - t0, 3),
                "lost_reply_after_last_status_s": round(t_lost - last_status, 3),
                "in_reply_to": d.get("in_reply_to"), "status": d.get("status"),
                "base_stop_latency_s": row["stop_latency_s"], "distance_after_m": row["distance_after_m"]}
    finally:
        h.system.shutdown()


if __name__ == "__main__":  # the figures: python -m tests.test_reply_routing
    for n in (2, 20):
        b, tot, ex = misrouted(n, 5 if n == 20 else 10)
        print(json.dumps({"clients": n, "turns": tot, "misrouted": b, "examples": ex}))
    print(json.dumps({"ten_loss": ten_loss_latency()}))
