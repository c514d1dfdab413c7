"""TEN inputs that start tasks: /llm/directive (decoded with ``agent.core.payloads.Directive``, then the
TEN's own bounds), /goal_pose (RViz/Nav2 style) and the navigate_to_pose action."""
from __future__ import annotations

import itertools
import logging
import math
from typing import Callable

from agent.core.msgs import PoseStamped, String
from agent.core.payloads import MOTION_INTENTS, Directive, JsonAny, PayloadError, decode_dict
from ten.bounds import directive_violation
from ten.config import TenConfig
from ten.executor import TaskExecutor
from ten.goals import GoalPose
from ten.health import SensorWatch
from ten.map_state import MapState
from ten.perception_inputs import PerceptionIntake
from ten.robot_state import RobotState, compose
from ten.safety import SafetyFilter
from ten.status import StatusPublisher
from ten.tasks import Task, TaskKind, TaskState

__all__ = ["GoalIntake", "compose"]


def decode_directive(data: str) -> tuple[dict | None, PayloadError | None]:
    """(the directive's own dict, why it breaks the Directive model or None); the dict is None when the
    message is not a JSON object at all (then the error says so)."""
    try:
        return decode_dict(Directive, data), None
    except PayloadError as e:
        try:  # a JSON object that breaks the model still names its id and intent: the refusal goes to that id
            return decode_dict(JsonAny, data), e
        except PayloadError:
            return None, e


class GoalIntake:
    """Turns directives, goal poses and action goals into Tasks for the executor; refuses what is out of
    bounds, off the map, or comes while a sensor is lost (the running task is then left as it was)."""

    def __init__(self, cfg: TenConfig, log: logging.Logger, call_soon: Callable[[Callable[[], None]], None],
                 robot: RobotState, maps: MapState, perception: PerceptionIntake, safety: SafetyFilter,
                 health: SensorWatch, status: StatusPublisher, executor: TaskExecutor):
        self.cfg = cfg
        self._log, self._call_soon = log, call_soon
        self._robot, self._maps, self._perception = robot, maps, perception
        self._safety, self._health, self._status, self._executor = safety, health, status, executor
        self._ids = itertools.count(1)  # numbers the ids of goals that came without one

    def _outside_map(self, x: float, y: float) -> str | None:
        return self._maps.outside(x, y, self._robot.pose)

    def _fault_reason(self) -> str | None:
        fault = self._health.fault
        return f"{fault}: I cannot drive until it is back" if fault else None

    def on_directive(self, msg: String) -> None:
        d, bad = decode_directive(msg.data)
        if d is None:
            self._status.publish("failed", None, f"invalid directive: {bad}", reason=str(bad))
            return
        tid = str(d.get("id") or f"directive-{next(self._ids)}")
        intent = d.get("intent")
        if intent == "stop":
            self._executor.stop()
            self._status.for_task(Task(tid, TaskKind.STOP), TaskState.SUCCEEDED, "stopped")
            self._status.publish("idle", None, "stopped")
            return
        if intent not in MOTION_INTENTS:
            return  # describe, chat, ... are not the TEN's
        why = directive_violation(d, self.cfg, self._outside_map) or (str(bad) if bad else None)
        if why:
            why = why if len(why) <= 200 else why[:197] + "..."  # refused whoever sent it; the running task (if any) is left as it was
            self._log.warning("refused directive %s: %s", tid, why)
            self._status.for_task(Task(tid, TaskKind.INVALID), TaskState.FAILED, f"refused: {why}", reason=why)
            return
        why = self._fault_reason()
        if why:
            self._status.for_task(Task(tid, TaskKind.INVALID), TaskState.FAILED, why, reason=why)
            return
        self._executor.start(self._executor.task_from_directive(d, tid))

    def on_goal_pose(self, msg: PoseStamped) -> None:
        p = msg.pose
        g = (p.position.x, p.position.y, p.orientation.yaw())
        tid = f"goal_pose-{next(self._ids)}"
        if not all(math.isfinite(v) for v in g):
            self._status.for_task(Task(tid, TaskKind.GOTO), TaskState.FAILED, "goal pose is not finite",
                                  reason="goal pose is not finite")
            return
        if msg.header.frame_id.lstrip("/") == "odom":
            g = self._robot.to_map(g)
        why = self._outside_map(g[0], g[1]) or self._fault_reason()
        if why:
            self._log.warning("rejected /goal_pose: %s", why)
            self._status.for_task(Task(tid, TaskKind.GOTO), TaskState.FAILED, why, reason=why)
            return
        self._executor.start(Task(tid, TaskKind.GOTO, goal=GoalPose(*g, kind="pose")))

    def on_action_goal(self, handle) -> str | None:
        """A navigate_to_pose goal ({"pose": [x, y, yaw]} or {"object_id"}): None when accepted, else why not."""
        goal = handle.goal if isinstance(handle.goal, dict) else {}
        if self._safety.estop:
            return "emergency stop is active"
        if self._health.fault:
            return self._fault_reason()
        tid = str(goal.get("id") or f"action-{handle.goal_id}")
        if "pose" in goal:
            try:
                x, y, yaw = (float(v) for v in goal["pose"])
            except (TypeError, ValueError):
                return "goal 'pose' must be [x, y, yaw]"
            if not all(math.isfinite(v) for v in (x, y, yaw)):
                return "goal pose is not finite"
            why = self._outside_map(x, y)
            if why:
                return why
            task = Task(tid, TaskKind.GOTO, goal=GoalPose(x, y, yaw, kind="pose"), handle=handle)
        elif "object_id" in goal:
            oid = str(goal["object_id"])
            if oid not in self._perception.objects:
                return f"unknown object {oid!r}"
            task = Task(tid, TaskKind.GOTO, target_id=oid, handle=handle)
        else:
            return "goal needs 'pose': [x, y, yaw] or 'object_id'"
        self._call_soon(lambda: self._executor.start(task))
        return None
