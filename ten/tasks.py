"""Tasks of the TEN and how a directive (DESIGN §3 + extras) becomes one.

A :class:`Task` is a declared record: what was asked (id, kind, target, plan, the remaining sequence
steps, the action handle) and where its execution stands (an enum-typed state and the current leg:
goal, path, primitive, sub-step). Its states are the wire strings of ``/ten/status`` (``TaskState``
is a ``StrEnum``, so a state compares and serialises as its string).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np

from agent.core.payloads import ACTIVE_STATES as ACTIVE, TEN_STATES, TERMINAL_STATES as TERMINAL  # the one copy
from ten.behaviour import Behaviour
from ten.config import TenConfig
from ten.goals import GoalPose
from ten.primitives import Primitive, from_motion

__all__ = ["ACTIVE", "TERMINAL", "Task", "TaskKind", "TaskState", "task_from_directive"]


class TaskState(StrEnum):
    """The /ten/status states (DESIGN §2); the values are the contract's strings."""
    IDLE = "idle"
    PLANNING = "planning"
    NAVIGATING = "navigating"
    ROTATING = "rotating"
    MOVING = "moving"
    RECOVERING = "recovering"
    SEARCHING = "searching"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELED = "canceled"

    @property
    def active(self) -> bool:
        """True while the task is being carried out (the control step drives it)."""
        return self.value in ACTIVE

    @property
    def terminal(self) -> bool:
        """True for the three end states of a task id."""
        return self.value in TERMINAL


assert tuple(s.value for s in TaskState) == TEN_STATES, "TaskState must list the wire states in order"


class TaskKind(StrEnum):
    """What a task does: drive to a pose or object, a motion primitive, a search, a route, a stop, or
    a refused directive."""
    GOTO = "goto"
    MOVE = "move"
    SEARCH = "search"
    ROUTE = "route"
    STOP = "stop"
    INVALID = "invalid"


@dataclass(slots=True, eq=False)
class Task:
    """One directive or goal being executed (slots: no attribute beyond those declared here)."""
    # ---- what was asked
    id: str
    kind: TaskKind
    target_id: str | None = None   # the object driven to (a search sets it when it finds one)
    handle: Any = None             # action GoalHandle, if from the action server
    steps: list = field(default_factory=list)   # remaining sequence steps (directive dicts)
    target: dict = field(default_factory=dict)  # search: {category, attributes, room_area, ...} of the directive
    category: str | None = None    # search: the category looked for
    reason: str | None = None      # invalid: why the directive was refused
    plan: list = field(default_factory=list)    # route: plan concepts
    # ---- where execution stands
    state: TaskState = TaskState.PLANNING
    behaviour: Behaviour | None = None   # search / route: what chooses the sub-goals
    sub: str | None = None         # behaviour sub-step being executed: None | goto | primitive
    goal: GoalPose | None = None   # the pose driven to now
    path: np.ndarray | None = None  # (N, 2) map-frame path to ``goal``
    initial_len: float = 0.0       # m, length of the first path to this goal (progress is measured on it)
    primitive: Primitive | None = None   # move (or a behaviour's rotate/drive sub-step)
    blocked_since: float | None = None   # bus time a primitive's drive was first blocked
    scan: Primitive | None = None  # goto: an in-place look-around the VLMNode asked for (unstable target)
    scanned: set = field(default_factory=set)  # object ids already looked around for in this task
    sub_failed_at: tuple[float, float] | None = None  # where the last sub-goal of a behaviour was dropped
    tried_goals: list = field(default_factory=list)  # goto: (target id, x, y) of viewing poses that stayed blocked
    last_message: str | None = None  # the last behaviour message put on /ten/status (said once)

    def __setattr__(self, name: str, value: Any) -> None:
        """Keep ``state`` and ``kind`` enum-typed whoever sets them (behaviours name states as strings)."""
        if name == "state":
            value = TaskState(value)
        elif name == "kind":
            value = TaskKind(value)
        object.__setattr__(self, name, value)


def task_from_directive(d: dict, tid: str, objects: dict[str, dict], cfg: TenConfig) -> Task:
    """The Task for one directive; malformed ones become kind "invalid" with the reason in ``reason``."""
    intent = d.get("intent")
    if intent == "sequence":
        steps = [s for s in (d.get("steps") or []) if isinstance(s, dict)]
        if not steps:
            return Task(tid, TaskKind.INVALID, reason="sequence directive has no steps")
        t = task_from_directive(steps[0], tid, objects, cfg)
        t.steps = steps[1:]
        return t
    if intent == "move":
        try:
            return Task(tid, TaskKind.MOVE, primitive=from_motion(d.get("motion"), cfg))
        except ValueError as e:
            return Task(tid, TaskKind.INVALID, reason=str(e))
    if intent == "route":
        plan = d.get("plan")
        if not isinstance(plan, list) or not all(isinstance(c, str) for c in plan):
            return Task(tid, TaskKind.INVALID, reason="route directive needs 'plan': a list of plan concepts")
        return Task(tid, TaskKind.ROUTE, plan=list(plan))
    target = d.get("target") if isinstance(d.get("target"), dict) else {}
    oid = d.get("target_id")
    if intent in ("navigate", "find") and oid is not None and str(oid) in objects:
        return Task(tid, TaskKind.GOTO, target_id=str(oid))
    tp = d.get("target_point")  # a place, not an object (a room's free point, "between"): [x, y(, yaw)]
    if intent == "navigate" and oid is None and isinstance(tp, (list, tuple)) and len(tp) >= 2:
        yaw = float(tp[2]) if len(tp) > 2 else 0.0
        return Task(tid, TaskKind.GOTO, goal=GoalPose(float(tp[0]), float(tp[1]), yaw, kind="pose"))
    searchable = intent == "find" or (intent == "navigate" and cfg.navigate_search)
    cat = target.get("category") if isinstance(target.get("category"), str) and target["category"].strip() else None
    if cfg.find_search and ((intent == "find" and (cat or oid is not None)) or (searchable and cat)):
        room = d.get("room")  # the LLMNode's {name, id, polygon} of a room the request names
        extra = {"room_area": room} if isinstance(room, dict) and room.get("polygon") else {}
        return Task(tid, TaskKind.SEARCH, target_id=None if oid is None else str(oid), category=cat,
                    target=dict(target, **extra))
    why = "no target_id in the directive" if oid is None else f"object {oid!r} is not among the objects I know"
    return Task(tid, TaskKind.INVALID, target_id=None if oid is None else str(oid), reason=why)
