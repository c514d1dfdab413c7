"""TEN outputs about its tasks: /ten/status (with action feedback and the heartbeat) and /plan."""
from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from agent.core.msgs import Path, Pose, PoseStamped, Quaternion, json_msg, stamp
from ten.config import TenConfig
from ten.goals import GoalPose
from ten.health import SensorWatch
from ten.robot_state import RobotState
from ten.smoothing import path_length
from ten.tasks import ACTIVE, Task, TaskKind


def remaining_length(t: Task, pose) -> float:
    """Path length (m) still to drive for a goto task, from the closest path point."""
    if t.path is None or len(t.path) < 2:
        return math.hypot(t.goal.x - pose[0], t.goal.y - pose[1]) if t.goal else 0.0
    i = int(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)))
    return float(np.linalg.norm(t.path[i] - pose[:2]) + path_length(t.path[i:]))


class StatusPublisher:
    """Publishes /ten/status (contract keys + stamp, fault, heartbeat) and /plan; repeats the last status
    when nothing was said for a heartbeat period."""

    def __init__(self, pub_status, pub_plan, clock: Callable[[], float], cfg: TenConfig, robot: RobotState,
                 health: SensorWatch):
        self._pub_status, self._pub_plan, self._clock = pub_status, pub_plan, clock
        self.cfg = cfg
        self._robot = robot
        self._health = health
        self.last_t = -1e9               # bus time of the last /ten/status
        self._last: dict | None = None   # what /ten/status last carried (the heartbeat repeats it)

    def for_task(self, t: Task, state: str, message: str, reason: str | None = None) -> None:
        """The status of task ``t`` in ``state``: its goal, progress and the behaviour's extras; action
        feedback too while it is active."""
        pose = self._robot.pose
        odom_pose = self._robot.odom_pose
        goal = {"id": t.id, "target_id": t.target_id, "pose": t.goal.as_list() if t.goal else None}
        d: dict[str, Any] = {}
        if t.behaviour is not None:
            progress = float(t.behaviour.progress)
            d.update(t.behaviour.status_extra())
        elif t.goal is not None and pose is not None and t.kind == TaskKind.GOTO:
            rem = remaining_length(t, pose)
            d["distance_remaining"] = round(rem, 3)
            d["eta"] = round(rem / (0.8 * self.cfg.max_vel), 2)
            progress = 1.0 - rem / t.initial_len if t.initial_len > 0 else 0.0
        elif t.primitive is not None and odom_pose is not None and t.primitive.start is not None:
            total = abs(t.primitive.amount) or 1.0
            progress = 1.0 - abs(t.primitive.remaining(odom_pose)) / total
        else:
            progress = 0.0
        if state == "succeeded":
            progress = 1.0
        self.publish(state, goal, message, progress=progress, reason=reason, **d)
        if t.handle is not None and t.handle.active and str(state) in ACTIVE:
            t.handle.publish_feedback({"state": str(state), "progress": progress, **d})

    def publish(self, state: str, goal: dict | None, message: str, progress: float = 0.0,
                reason: str | None = None, heartbeat: bool = False, **extra: Any) -> None:
        """Publish /ten/status: the contract keys plus "stamp" (bus time, s), "fault" (a lost sensor or
        None) and "heartbeat" (true on the periodic repeat of an unchanged status)."""
        state = str(state)  # a TaskState is its wire string
        now = self._clock()
        d = {"state": state, "goal": goal, "progress": round(max(0.0, min(1.0, progress)), 3), "message": message}
        if reason:
            d["reason"] = reason
        d.update(extra)
        self._last = {"state": state, "goal": goal, "message": message, "progress": progress,
                      "reason": reason, **extra}
        d["stamp"] = round(now, 4)
        d["fault"] = self._health.fault
        if heartbeat:
            d["heartbeat"] = True
        self.last_t = now
        self._pub_status.publish(json_msg(d))

    def heartbeat(self) -> None:
        """Republish the last status (fresh stamp, "heartbeat": true) when nothing was published for a
        heartbeat period, so a listener can tell a quiet TEN from a dead one."""
        if self._last is not None and self._clock() - self.last_t >= self.cfg.status_heartbeat_period - 1e-6:
            self.publish(**self._last, heartbeat=True)

    def plan(self, pts: np.ndarray, g: GoalPose) -> None:
        """The path on /plan, built only while someone listens (~5 ms a path: the bench has no listener)."""
        if not self._pub_plan.has_subscribers():
            return
        now = self._clock()
        msg = Path(header=stamp(now, "map"))
        for i, (x, y) in enumerate(pts):
            yaw = g.yaw if i == len(pts) - 1 else math.atan2(pts[min(i + 1, len(pts) - 1)][1] - y,
                                                             pts[min(i + 1, len(pts) - 1)][0] - x)
            ps = PoseStamped(header=stamp(now, "map"))
            ps.pose = Pose()
            ps.pose.position.x, ps.pose.position.y = float(x), float(y)
            ps.pose.orientation = Quaternion.from_yaw(yaw)
            msg.poses.append(ps)
        self._pub_plan.publish(msg)
