"""Tasks of the TEN and how a directive (DESIGN §3 + extras) becomes one."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from agent.core.payloads import ACTIVE_STATES as ACTIVE, TERMINAL_STATES as TERMINAL  # the one copy
from ten.config import TenConfig
from ten.goals import GoalPose
from ten.primitives import Primitive, from_motion


@dataclass
class Task:
    """One directive or goal being executed."""
    id: str
    kind: str                      # goto | move | search | route | stop | invalid
    target_id: str | None = None
    goal: GoalPose | None = None
    candidates: list = field(default_factory=list)
    primitive: Primitive | None = None
    state: str = "planning"
    handle: Any = None             # action GoalHandle, if from the action server
    path: np.ndarray | None = None
    initial_len: float = 0.0
    label: str | None = None       # for search: category to look for; for invalid: the reason
    steps: list = field(default_factory=list)  # remaining sequence steps
    blocked_since: float | None = None
    target: dict = field(default_factory=dict)  # search: {category, attributes, ...} of the directive
    plan: list = field(default_factory=list)    # route: plan concepts
    behaviour: Any = None          # search / route: the Behaviour driving sub-goals
    sub: str | None = None         # behaviour sub-step being executed: None | goto | primitive
    scan: Primitive | None = None  # goto: an in-place look-around the VLMNode asked for (unstable target)
    scanned: set = field(default_factory=set)  # object ids already looked around for in this task
    sub_failed_at: tuple[float, float] | None = None  # where the last sub-goal of a behaviour was dropped
    tried_goals: list = field(default_factory=list)  # goto: (target id, x, y) of viewing poses that stayed blocked


def task_from_directive(d: dict, tid: str, objects: dict[str, dict], cfg: TenConfig) -> Task:
    """The Task for one directive; malformed ones become kind "invalid" with the reason in ``label``."""
    intent = d.get("intent")
    if intent == "sequence":
        steps = [s for s in (d.get("steps") or []) if isinstance(s, dict)]
        if not steps:
            return Task(tid, "invalid", label="sequence directive has no steps")
        t = task_from_directive(steps[0], tid, objects, cfg)
        t.steps = steps[1:]
        return t
    if intent == "move":
        try:
            return Task(tid, "move", primitive=from_motion(d.get("motion"), cfg))
        except ValueError as e:
            return Task(tid, "invalid", label=str(e))
    if intent == "route":
        plan = d.get("plan")
        if not isinstance(plan, list) or not all(isinstance(c, str) for c in plan):
            return Task(tid, "invalid", label="route directive needs 'plan': a list of plan concepts")
        return Task(tid, "route", plan=list(plan))
    target = d.get("target") if isinstance(d.get("target"), dict) else {}
    oid = d.get("target_id")
    if intent in ("navigate", "find") and oid is not None and str(oid) in objects:
        return Task(tid, "goto", target_id=str(oid))
    tp = d.get("target_point")  # a place, not an object (a room's free point, "between"): [x, y(, yaw)]
    if intent == "navigate" and oid is None and isinstance(tp, (list, tuple)) and len(tp) >= 2:
        yaw = float(tp[2]) if len(tp) > 2 else 0.0
        return Task(tid, "goto", goal=GoalPose(float(tp[0]), float(tp[1]), yaw, kind="pose"))
    searchable = intent == "find" or (intent == "navigate" and cfg.navigate_search)
    cat = target.get("category") if isinstance(target.get("category"), str) and target["category"].strip() else None
    if cfg.find_search and ((intent == "find" and (cat or oid is not None)) or (searchable and cat)):
        room = d.get("room")  # the LLMNode's {name, id, polygon} of a room the request names
        extra = {"room_area": room} if isinstance(room, dict) and room.get("polygon") else {}
        return Task(tid, "search", target_id=None if oid is None else str(oid), label=cat,
                    target=dict(target, **extra), primitive=Primitive("rotate", 2 * math.pi, cfg))
    why = "no target_id in the directive" if oid is None else f"object {oid!r} is not among the objects I know"
    return Task(tid, "invalid", target_id=None if oid is None else str(oid), label=why)
