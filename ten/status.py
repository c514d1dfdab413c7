"""TEN outputs: /ten/status (and action feedback), /plan, /map, and Nav2 map files."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from agent.core.msgs import OccupancyGrid, Path, Pose, PoseStamped, Quaternion, json_msg, stamp
from ten.goals import GoalPose
from ten.mapping import OccupancyMap
from ten.smoothing import path_length
from ten.tasks import ACTIVE, Task


def remaining_length(t: Task, pose) -> float:
    """Path length (m) still to drive for a goto task, from the closest path point."""
    if t.path is None or len(t.path) < 2:
        return math.hypot(t.goal.x - pose[0], t.goal.y - pose[1]) if t.goal else 0.0
    i = int(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)))
    return float(np.linalg.norm(t.path[i] - pose[:2]) + path_length(t.path[i:]))


class StatusOutputs:
    """Mixin of the TaskExecutionNode: everything it publishes about tasks, plans and the map."""

    def _status_for(self, t: Task, state: str, message: str, reason: str | None = None) -> None:
        pose = self.pose
        goal = {"id": t.id, "target_id": t.target_id, "pose": t.goal.as_list() if t.goal else None}
        d: dict[str, Any] = {}
        if t.behaviour is not None:
            progress = float(t.behaviour.progress)
            d.update(t.behaviour.status_extra())
        elif t.goal is not None and pose is not None and t.kind == "goto":
            rem = remaining_length(t, pose)
            d["distance_remaining"] = round(rem, 3)
            d["eta"] = round(rem / (0.8 * self.cfg.max_vel), 2)
            progress = 1.0 - rem / t.initial_len if t.initial_len > 0 else 0.0
        elif t.primitive is not None and self.odom_pose is not None and t.primitive.start is not None:
            total = abs(t.primitive.amount) or 1.0
            progress = 1.0 - abs(t.primitive.remaining(self.odom_pose)) / total
        else:
            progress = 0.0
        if state == "succeeded":
            progress = 1.0
        self._publish_status(state, goal, message, progress=progress, reason=reason, **d)
        if t.handle is not None and t.handle.active and state in ACTIVE:
            t.handle.publish_feedback({"state": state, "progress": progress, **d})

    def _publish_status(self, state: str, goal: dict | None, message: str, progress: float = 0.0,
                        reason: str | None = None, heartbeat: bool = False, **extra: Any) -> None:
        """Publish /ten/status: the contract keys plus "stamp" (bus time, s), "fault" (a lost sensor or
        None) and "heartbeat" (true on the periodic repeat of an unchanged status)."""
        d = {"state": state, "goal": goal, "progress": round(max(0.0, min(1.0, progress)), 3), "message": message}
        if reason:
            d["reason"] = reason
        d.update(extra)
        self._last_status = {"state": state, "goal": goal, "message": message, "progress": progress,
                             "reason": reason, **extra}
        d["stamp"] = round(self.now(), 4)
        d["fault"] = self.fault
        if heartbeat:
            d["heartbeat"] = True
        self._last_status_t = self.now()
        self.pub_status.publish(json_msg(d))

    def _publish_plan(self, pts: np.ndarray, g: GoalPose) -> None:
        """The path on /plan, built only while someone listens (~5 ms a path: the bench has no listener)."""
        if not self.pub_plan.has_subscribers():
            return
        msg = Path(header=stamp(self.now(), "map"))
        for i, (x, y) in enumerate(pts):
            yaw = g.yaw if i == len(pts) - 1 else math.atan2(pts[min(i + 1, len(pts) - 1)][1] - y,
                                                             pts[min(i + 1, len(pts) - 1)][0] - x)
            ps = PoseStamped(header=stamp(self.now(), "map"))
            ps.pose = Pose()
            ps.pose.position.x, ps.pose.position.y = float(x), float(y)
            ps.pose.orientation = Quaternion.from_yaw(yaw)
            msg.poses.append(ps)
        self.pub_plan.publish(msg)

    def map_message(self) -> OccupancyGrid | None:
        """The current map as a nav_msgs/OccupancyGrid (None before the first scan)."""
        m = self.map
        if m is None:
            return None
        msg = OccupancyGrid(header=stamp(self.now(), "map"))
        msg.info.resolution = m.resolution
        msg.info.height, msg.info.width = m.shape
        msg.info.origin.position.x, msg.info.origin.position.y = m.origin
        msg.data = m.to_ros_data()
        return msg

    def _publish_map(self) -> None:
        msg = self.map_message()
        if msg is not None:
            self.pub_map.publish(msg)

    def save_map(self, path_yaml: str) -> tuple[str, str]:
        """Write the map as Nav2 map_server PGM + YAML."""
        from ten.mapio import save_map
        msg = self.map_message()
        if msg is None:
            raise RuntimeError("no map yet: no scan has been received")
        return save_map(path_yaml, msg.data, msg.info.width, msg.info.height, msg.info.resolution,
                        (*self.map.origin, 0.0))

    def load_map(self, path_yaml: str) -> None:
        """Start from a saved map (replaces the current grid)."""
        from ten.mapio import load_map
        d = load_map(path_yaml)
        if self.map is None:
            self.map = OccupancyMap(self.cfg)
        self.map.load_ros_data(d["data"], d["width"], d["height"], d["resolution"], d["origin"][:2])
        self._ensure_costmap(force=True)
