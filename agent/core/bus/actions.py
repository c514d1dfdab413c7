"""Actions (goal, feedback, result, cancel) built on bus services and topics.

Semantics follow ROS 2 / Nav2: a server accepts or rejects a goal with a reason,
publishes feedback, and ends it SUCCEEDED, ABORTED (failed, with a reason) or
CANCELED; a new goal may preempt the running one. Payloads are plain dicts so
that any backend can carry them as JSON.
"""
from __future__ import annotations

import enum
import json
import logging
import uuid
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Any, Callable

from agent.core.msgs import String
from agent.core.payloads import ActionFeedback, ActionResult, PayloadError

_log = logging.getLogger("nacbot.actions")


class GoalStatus(str, enum.Enum):
    ACCEPTED = "accepted"
    EXECUTING = "executing"
    SUCCEEDED = "succeeded"
    ABORTED = "failed"
    CANCELED = "canceled"
    REJECTED = "rejected"

    @property
    def terminal(self) -> bool:
        return self in (GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.CANCELED, GoalStatus.REJECTED)


def _topic(name: str, part: str) -> str:
    return f"{name.rstrip('/')}/_action/{part}"


class GoalHandle:
    """Server side of one goal: the server calls feedback/succeed/abort/canceled."""

    def __init__(self, server: "ActionServer", goal_id: str, goal: dict):
        self.server = server
        self.goal_id = goal_id
        self.goal = goal
        self.status = GoalStatus.ACCEPTED
        self.cancel_requested = False

    @property
    def active(self) -> bool:
        return not self.status.terminal

    def publish_feedback(self, feedback: dict) -> None:
        if self.active:
            self.server._send("feedback", {"goal_id": self.goal_id, "feedback": feedback})

    def _finish(self, status: GoalStatus, result: dict) -> None:
        if not self.active:
            return
        self.status = status
        self.server._send("result", {"goal_id": self.goal_id, "status": status.value, "result": result})
        self.server._finished(self)

    def succeed(self, result: dict | None = None) -> None:
        self._finish(GoalStatus.SUCCEEDED, result or {})

    def abort(self, reason: str, result: dict | None = None) -> None:
        self._finish(GoalStatus.ABORTED, {"reason": reason, **(result or {})})

    def canceled(self, result: dict | None = None) -> None:
        self._finish(GoalStatus.CANCELED, result or {})


class ActionServer:
    """Serve an action named ``name`` on ``node``.

    ``on_goal(handle) -> str | None`` returns a rejection reason or None to accept
    (the server then owns the handle and finishes it later); ``on_cancel(handle)``
    is asked to stop the goal (it must finish it, typically with ``canceled``).
    """

    def __init__(self, node: Any, name: str, on_goal: Callable[[GoalHandle], str | None],
                 on_cancel: Callable[[GoalHandle], None]):
        self.node = node
        self.name = name
        self.on_goal = on_goal
        self.on_cancel = on_cancel
        self.goals: dict[str, GoalHandle] = {}
        node.create_service(_topic(name, "send_goal"), self._send_goal)
        node.create_service(_topic(name, "cancel_goal"), self._cancel_goal)

    def _send(self, part: str, payload: dict) -> None:
        self.node.bus.publish(self.node.resolve(_topic(self.name, part)), String(json.dumps(payload, default=float)))

    def _send_goal(self, req: dict) -> dict:
        h = GoalHandle(self, req["goal_id"], req["goal"])
        reason = self.on_goal(h)
        if reason:
            h.status = GoalStatus.REJECTED
            return {"accepted": False, "reason": reason}
        self.goals[h.goal_id] = h
        if h.active:
            h.status = GoalStatus.EXECUTING
        return {"accepted": True, "reason": ""}

    def _cancel_goal(self, req: dict) -> dict:
        h = self.goals.get(req.get("goal_id", ""))
        if h is None or not h.active:
            return {"accepted": False}
        h.cancel_requested = True
        self.on_cancel(h)
        return {"accepted": True}

    def _finished(self, h: GoalHandle) -> None:
        self.goals.pop(h.goal_id, None)


@dataclass
class ClientGoalHandle:
    """Client side of one goal: accepted?, feedback callback, result future."""
    goal_id: str
    accepted: bool = False
    reason: str = ""
    status: GoalStatus = GoalStatus.ACCEPTED
    result: Future = field(default_factory=Future)  # -> (GoalStatus, dict)
    _client: Any = None

    def cancel(self) -> Future:
        return self._client.cancel(self)


class ActionClient:
    """Send goals to an action server; non-blocking, results via callbacks/futures."""

    def __init__(self, node: Any, name: str):
        self.node = node
        self.name = name
        self._handles: dict[str, tuple[ClientGoalHandle, Callable[[dict], None] | None,
                                       Callable[[GoalStatus, dict], None] | None]] = {}
        node.create_subscription(String, _topic(name, "feedback"), self._on_feedback)
        node.create_subscription(String, _topic(name, "result"), self._on_result)

    def send_goal(self, goal: dict, feedback_cb: Callable[[dict], None] | None = None,
                  done_cb: Callable[[GoalStatus, dict], None] | None = None) -> Future:
        """Returns a Future of ClientGoalHandle (accepted or not)."""
        gid = uuid.uuid4().hex[:12]
        handle = ClientGoalHandle(goal_id=gid, _client=self)
        self._handles[gid] = (handle, feedback_cb, done_cb)
        out: Future = Future()

        def answered(f: Future) -> None:
            try:
                resp = f.result()
            except Exception as e:
                resp = {"accepted": False, "reason": f"action server unavailable: {e}"}
            handle.accepted = bool(resp.get("accepted"))
            handle.reason = resp.get("reason", "")
            if not handle.accepted:
                handle.status = GoalStatus.REJECTED
                self._handles.pop(gid, None)
                if not handle.result.done():
                    handle.result.set_result((GoalStatus.REJECTED, {"reason": handle.reason}))
                if done_cb:
                    self.node.bus.call_soon(lambda: done_cb(GoalStatus.REJECTED, {"reason": handle.reason}))
            out.set_result(handle)

        self.node.call_async(_topic(self.name, "send_goal"), {"goal_id": gid, "goal": goal}) \
            .add_done_callback(answered)
        return out

    def cancel(self, handle: ClientGoalHandle) -> Future:
        return self.node.call_async(_topic(self.name, "cancel_goal"), {"goal_id": handle.goal_id})

    def _on_feedback(self, msg: String) -> None:
        try:
            fb = ActionFeedback.decode(msg.data)
        except PayloadError as e:  # never fatal: the goal's result still comes
            _log.warning("ignoring bad %s feedback: %s", self.name, e)
            return
        entry = self._handles.get(fb.goal_id)
        if entry and entry[1]:
            entry[1](fb.feedback)

    def _on_result(self, msg: String) -> None:
        try:
            res = ActionResult.decode(msg.data)
        except PayloadError as e:  # the goal stays pending: its caller's own timeout ends it
            _log.warning("ignoring bad %s result: %s", self.name, e)
            return
        entry = self._handles.pop(res.goal_id, None)
        if not entry:
            return
        handle, _, done_cb = entry
        handle.status = GoalStatus(res.status)
        if not handle.result.done():
            handle.result.set_result((handle.status, res.result))
        if done_cb:
            done_cb(handle.status, res.result)
