"""TEN inputs that start tasks: /llm/directive, /goal_pose (RViz/Nav2 style) and the navigate_to_pose action."""
from __future__ import annotations

import json
import math

from agent.core.msgs import PoseStamped, String
from ten.bounds import directive_violation
from ten.goals import GoalPose
from agent.core.geometry import wrap
from ten.tasks import Task, task_from_directive


def compose(a, b) -> tuple[float, float, float]:
    """Planar pose a ∘ b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


class GoalInputs:
    """Mixin of the TaskExecutionNode: turns directives, goal poses and action goals into Tasks."""

    def _on_directive(self, msg: String) -> None:
        try:
            d = json.loads(msg.data)
            if not isinstance(d, dict):
                raise ValueError("directive is not a JSON object")
        except ValueError as e:
            self._publish_status("failed", None, f"invalid directive: {e}", reason=str(e))
            return
        tid = str(d.get("id") or f"directive-{next(self._ids)}")
        intent = d.get("intent")
        if intent == "stop":
            if self.task is not None:
                self._finish("canceled", "stopped by request")
            self._send_cmd(0.0, 0.0)
            self._status_for(Task(tid, "stop"), "succeeded", "stopped")
            self._publish_status("idle", None, "stopped")
            return
        if intent not in ("navigate", "find", "move", "route", "sequence"):
            return  # describe, chat, ... are not the TEN's
        why = directive_violation(d, self.cfg, self._outside_map)
        if why:
            why = why if len(why) <= 200 else why[:197] + "..."  # refused whoever sent it; the running task (if any) is left as it was
            self.log.warning("refused directive %s: %s", tid, why)
            self._status_for(Task(tid, "invalid"), "failed", f"refused: {why}", reason=why)
            return
        if self.fault:
            why = f"{self.fault}: I cannot drive until it is back"
            self._status_for(Task(tid, "invalid"), "failed", why, reason=why)
            return
        self._start(self._task_from_directive(d, tid))

    def _task_from_directive(self, d: dict, tid: str) -> Task:
        return task_from_directive(d, tid, self.objects, self.cfg)

    def _on_goal_pose(self, msg: PoseStamped) -> None:
        p = msg.pose
        g = (p.position.x, p.position.y, p.orientation.yaw())
        tid = f"goal_pose-{next(self._ids)}"
        if not all(math.isfinite(v) for v in g):
            self._status_for(Task(tid, "goto"), "failed", "goal pose is not finite", reason="goal pose is not finite")
            return
        if msg.header.frame_id.lstrip("/") == "odom":
            g = compose(self.T_map_odom, g)
        why = self._outside_map(g[0], g[1]) or (f"{self.fault}: I cannot drive until it is back" if self.fault else None)
        if why:
            self.log.warning("rejected /goal_pose: %s", why)
            self._status_for(Task(tid, "goto"), "failed", why, reason=why)
            return
        self._start(Task(tid, "goto", goal=GoalPose(*g, kind="pose")))

    def _outside_map(self, x: float, y: float) -> str | None:
        """A reason when (x, y) lies outside the area the map covers (or, before the first scan, the square
        the map will cover around the robot), else None."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return f"the goal ({x}, {y}) is not finite"
        m = self.map
        if m is None:
            pose, half = self.pose, self.cfg.map_size / 2.0
            if pose is not None and (abs(x - pose[0]) > half or abs(y - pose[1]) > half):
                return f"the goal ({x:.1f}, {y:.1f}) is more than {half:.0f} m from me, outside my map"
            return None
        h, w = m.shape
        x0, y0 = m.origin
        x1, y1 = x0 + w * m.resolution, y0 + h * m.resolution
        if x0 <= x <= x1 and y0 <= y <= y1:
            return None
        return (f"the goal ({x:.1f}, {y:.1f}) is outside my map "
                f"(x {x0:.1f}..{x1:.1f} m, y {y0:.1f}..{y1:.1f} m)")

    def _on_action_goal(self, handle) -> str | None:
        goal = handle.goal if isinstance(handle.goal, dict) else {}
        if self.safety.estop:
            return "emergency stop is active"
        if self.fault:
            return f"{self.fault}: I cannot drive until it is back"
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
            task = Task(tid, "goto", goal=GoalPose(x, y, yaw, kind="pose"), handle=handle)
        elif "object_id" in goal:
            oid = str(goal["object_id"])
            if oid not in self.objects:
                return f"unknown object {oid!r}"
            task = Task(tid, "goto", target_id=oid, handle=handle)
        else:
            return "goal needs 'pose': [x, y, yaw] or 'object_id'"
        self.bus.call_soon(lambda: self._start(task))
        return None

    def _on_action_cancel(self, handle) -> None:
        if self.task is not None and self.task.handle is handle:
            self._finish("canceled", "canceled by the client")
        else:
            handle.canceled()

