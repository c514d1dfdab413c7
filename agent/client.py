"""A small client facade (in the manner of Nav2's simple commander) over the bus.

Used by `nacbot chat`, the page and the benchmark: send an utterance, wait for
its final reply and the robot's task to end, and collect what happened.

Each utterance goes out as an envelope ``{"text", "id"}`` (DESIGN §2) with an id unique to this
client and turn; a reply belongs to the turn whose id it names in ``in_reply_to``, never to
whichever turn happens to be open, so several clients (or pages) on one robot each get their own
answers, and a late result of an earlier turn (a preempted task) never ends the current one.
"""
from __future__ import annotations

import math
import threading
import time
import uuid
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

from agent.core.msgs import Bool, Odometry, String, Twist
from agent.core.node import Node
from agent.core.payloads import TERMINAL_STATES, Directive, PayloadError, Reply, SimPose, Status, decode_dict, user_text

TERMINAL = set(TERMINAL_STATES)


@dataclass
class TurnResult:
    """What one utterance led to (the JSON line of `nacbot chat`)."""
    utterance: str
    id: str = ""  # the request id sent in the envelope; replies name it in in_reply_to
    reply: str = ""
    reply_msg: dict = field(default_factory=dict)
    replies: list[dict] = field(default_factory=list)
    directive: dict | None = None
    status: str = "failed"
    robot_pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    target_id: str | None = None
    latency_ms: dict = field(default_factory=lambda: {"directive": None, "first_motion": None, "reply": None})
    ten_status: dict | None = None

    def to_json(self) -> dict:
        return {"utterance": self.utterance, "reply": self.reply, "directive": self.directive,
                "status": self.status, "robot_pose": [round(v, 4) for v in self.robot_pose],
                "target_id": self.target_id, "latency_ms": self.latency_ms}  # DESIGN §4: exactly these keys


class RobotClient(Node):
    """Talks to the LLMNode like any user would: /nac/user_text in, /nac/reply out."""

    def __init__(self, bus: Any, name: str = "client"):
        super().__init__(name, bus)
        self._lock = threading.Condition()
        self._turn: TurnResult | None = None
        self._t0 = 0.0
        self._final = False
        self.replies: list[dict] = []          # every reply seen, for pages with several tabs
        self.last_status: dict | None = None
        self.pose: list[float] = [0.0, 0.0, 0.0]       # ground truth when the sim offers it
        self.odom_pose: list[float] = [0.0, 0.0, 0.0]
        self._have_truth = False
        self._prefix = f"{name}-{uuid.uuid4().hex[:8]}"  # unique across clients, processes and restarts
        self._n = 0
        self._tids: set[str] = set()  # task ids the current turn's replies named
        self._directives: OrderedDict[str, tuple[float, dict]] = OrderedDict()  # id -> (monotonic, directive)
        self.text_pub = self.create_topic_publisher("/nac/user_text")
        self.estop_pub = self.create_topic_publisher("/estop")
        self.create_topic_subscription("/nac/reply", self._on_reply)
        self.create_topic_subscription("/llm/directive", self._on_directive)
        self.create_topic_subscription("/ten/status", self._on_status)
        self.create_topic_subscription("/cmd_vel", self._on_cmd)
        self.create_topic_subscription("/odom", self._on_odom)
        self.create_topic_subscription("/sim/pose", self._on_truth)
        self._seen_frame = threading.Event()
        self.create_topic_subscription("/vlm/detections", lambda m: self._seen_frame.set())

    # ------------------------------------------------------------ callbacks
    def _ms(self) -> float:
        return round((time.monotonic() - self._t0) * 1000.0, 1)

    def _on_reply(self, msg: String) -> None:
        try:
            d = decode_dict(Reply, msg.data)
        except PayloadError as e:  # still a reply: the turn ends with what came, as an error
            self.log.warning("bad /nac/reply: %s", e)
            d = {"text": str(msg.data)[:2000], "kind": "error"}
        with self._lock:
            self.replies.append(d)
            del self.replies[:-1000]  # bounded: a long-running page sees many
            t = self._turn
            if t is not None and not self._final and d.get("in_reply_to") == t.id:
                t.replies.append(d)
                tid = d.get("task_id")
                if isinstance(tid, str) and tid not in self._tids:
                    self._tids.add(tid)
                    self._bind_directive(t, tid)
                if t.latency_ms["reply"] is None:
                    t.latency_ms["reply"] = self._ms()
                final = d.get("final", d.get("kind") not in ("ack", "progress"))
                if final:
                    t.reply, t.reply_msg = d.get("text", ""), d
                    if isinstance(d.get("directive"), dict):  # the utterance's own directive
                        t.directive = d["directive"]
                    st = self.last_status or {}
                    if t.target_id is None and (st.get("goal") or {}).get("target_id"):
                        t.target_id = st["goal"]["target_id"]
                    t.status = self._status_of(d)
                    self._final = True
            self._lock.notify_all()

    def _status_of(self, reply: dict) -> str:
        kind = reply.get("kind")
        if kind == "clarify":
            return "clarify"
        if kind == "answer":
            return "answered"
        if kind == "result":
            if reply.get("status") in TERMINAL:  # the LLMNode said how it ended (canceled, lost: failed)
                return reply["status"]
            st = (self.last_status or {}).get("state")
            state = reply.get("state") or st
            return state if state in TERMINAL else "failed"
        return "failed"

    def _on_directive(self, msg: String) -> None:
        """Directives are kept by id: the turn learns its task id from its own replies, then claims them."""
        try:
            d = decode_dict(Directive, msg.data)
        except PayloadError as e:
            self.log.warning("ignoring bad /llm/directive: %s", e)
            return
        if not isinstance(d.get("id"), str):
            return
        with self._lock:
            self._directives[d["id"]] = (time.monotonic(), d)
            while len(self._directives) > 64:
                self._directives.popitem(last=False)
            t = self._turn
            tid = d["id"].split(".")[0]  # a sequence step's id is "<task id>.<step>"
            if t is not None and not self._final and tid in self._tids:
                self._bind_directive(t, tid)

    def _bind_directive(self, t: TurnResult, tid: str) -> None:
        """The first directive of task ``tid`` (one of this turn's) becomes the turn's (lock held)."""
        if t.latency_ms["directive"] is not None:
            return
        for did, (when, d) in self._directives.items():
            if did == tid or did.startswith(tid + "."):
                if t.directive is None:
                    t.directive = {k: v for k, v in d.items() if k not in ("id", "target_id")}
                t.target_id = t.target_id or d.get("target_id")
                t.latency_ms["directive"] = round((when - self._t0) * 1000.0, 1)
                return

    def _on_status(self, msg: String) -> None:
        try:
            st = decode_dict(Status, msg.data)
        except PayloadError as e:
            self.log.warning("ignoring bad /ten/status: %s", e)
            return
        self.last_status = st
        with self._lock:
            if self._turn is not None:
                self._turn.ten_status = self.last_status

    def _on_cmd(self, msg: Twist) -> None:
        t = self._turn
        if t is not None and t.latency_ms["first_motion"] is None and not self._final:
            if abs(msg.linear.x) > 1e-6 or abs(msg.angular.z) > 1e-6:
                t.latency_ms["first_motion"] = self._ms()

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose
        self.odom_pose = [p.position.x, p.position.y, p.orientation.yaw()]
        if not self._have_truth:
            self.pose = self.odom_pose

    def _on_truth(self, msg: String) -> None:
        try:
            self.pose = list(decode_dict(SimPose, msg.data)["pose"])
            self._have_truth = True
        except PayloadError:
            pass

    # ------------------------------------------------------------ API
    def ready(self) -> bool:
        """Has perception processed a first camera frame (the robot can see)?"""
        return self._seen_frame.is_set()

    def wait_ready(self, timeout: float = 120.0) -> bool:
        """Block until perception has processed a first camera frame (the robot can see)."""
        return self._seen_frame.wait(timeout)

    def send(self, utterance: str, mode: str | None = None, choice: str | None = None) -> str:
        """Start a turn (non-blocking); `wait()` collects it. Returns the request id sent.

        ``mode="conversation"`` asks the robot to answer only, never to move (DESIGN §2);
        ``choice`` answers a clarify reply with the ``id`` of one of its choices (as a page button
        does): the robot takes exactly that object and does not read ``utterance``.
        """
        with self._lock:
            self._n += 1
            rid = f"{self._prefix}-{self._n}"
            self._turn = TurnResult(utterance=utterance, id=rid)
            self._tids = set()
            self._final = False
            self._t0 = time.monotonic()
        self.text_pub.publish(String(user_text(utterance, id=rid, mode=mode or None, choice=choice)))
        return rid

    def wait(self, timeout: float = 300.0) -> TurnResult:
        """Block (off the bus thread) until the turn's final reply, or time out."""
        deadline = time.monotonic() + timeout
        with self._lock:
            while not self._final and time.monotonic() < deadline:
                self._lock.wait(0.05)
            t = self._turn
            if not self._final:
                t.reply = t.reply or "timed out waiting for the robot"
                t.status = "failed"
            self._turn = None
        t.robot_pose = [float(v) for v in self.pose]
        if any(isinstance(v, float) and math.isnan(v) for v in t.robot_pose):
            t.robot_pose = [0.0, 0.0, 0.0]
        return t

    def ask(self, utterance: str, timeout: float = 300.0, mode: str | None = None) -> TurnResult:
        """Send one utterance and wait for its final reply (see `send`)."""
        self.send(utterance, mode=mode)
        return self.wait(timeout)

    def estop(self, on: bool = True) -> None:
        self.estop_pub.publish(Bool(on))
