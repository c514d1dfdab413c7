"""Where the robot is, as the TEN knows it: odometry, the map->odom correction and the sensor mounts
from /tf, and a short odometry history to stamp camera frames with.

The TEN keeps the latest transform of each link (its /tf is the SimNode's or a localiser's, static
mounts plus map->odom) rather than ``agent.core.tf.TFBuffer``'s interpolating lookups: the bench's
episodes are chaotic, and the buffer's normalised quaternion->matrix and matrix->yaw round differently.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np

from agent.core.geometry import wrap
from agent.core.msgs import Odometry, Quaternion, TFMessage

Pose2 = tuple[float, float, float]  # x (m), y (m), yaw (rad)


def compose(a, b) -> Pose2:
    """Planar pose a ∘ b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def mount_matrix(tr, q) -> np.ndarray:
    """4x4 transform from a translation and an (x, y, z, w) quaternion, taken as unit (not normalised:
    ``agent.core.geometry.make_transform`` normalises first and so rounds differently)."""
    x, y, z, w = q.x, q.y, q.z, q.w
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = (tr.x, tr.y, tr.z)
    return T


class RobotState:
    """The TF state of the TEN: odometry pose and velocity, map->odom, base_link mounts, pose history."""

    def __init__(self, history: int = 200):
        self.odom_pose: Pose2 | None = None          # odom -> base_link, from /odom
        self.odom_vel: tuple[float, float] = (0.0, 0.0)  # (v m/s, w rad/s), from /odom
        self.T_map_odom: Pose2 = (0.0, 0.0, 0.0)     # map -> odom, from /tf (identity until a localiser says)
        self.mounts: dict[str, Pose2] = {}           # base_link -> sensor frame (planar), from /tf
        self.T_base_cam: np.ndarray | None = None    # base_link -> camera_link (4x4), from /tf
        self.last_tf_t: float | None = None          # bus time of the last finite /tf transform
        self._hist: deque[tuple[float, Pose2]] = deque(maxlen=history)  # (t, odom pose)

    @property
    def pose(self) -> Pose2 | None:
        """Robot pose in the map frame (map→odom ∘ odom→base_link)."""
        return None if self.odom_pose is None else compose(self.T_map_odom, self.odom_pose)

    def to_map(self, p: Pose2) -> Pose2:
        """An odom-frame pose in the map frame."""
        return compose(self.T_map_odom, p)

    def mount(self, frame: str) -> Pose2:
        """The planar pose of a sensor frame on the base (identity when /tf never named it)."""
        return self.mounts.get(frame, (0.0, 0.0, 0.0))

    def on_odom(self, msg: Odometry, now: float) -> bool:
        """Take an odometry message; False (and nothing kept) when any value is not finite."""
        p = msg.pose.pose
        vals = (p.position.x, p.position.y, p.orientation.yaw(), msg.twist.twist.linear.x, msg.twist.twist.angular.z)
        if not all(math.isfinite(v) for v in vals):
            return False
        self.odom_pose = vals[:3]
        self._hist.append((now, vals[:3]))
        self.odom_vel = vals[3:]
        return True

    def on_tf(self, msg: TFMessage, now: float) -> None:
        """Keep map->odom and the base_link mounts of a /tf message (non-finite transforms skipped)."""
        for tf in msg.transforms:
            tr, q = tf.transform.translation, tf.transform.rotation
            T = (tr.x, tr.y, Quaternion(q.x, q.y, q.z, q.w).yaw())
            if not all(math.isfinite(v) for v in T):
                continue
            self.last_tf_t = now
            parent, child = tf.header.frame_id.lstrip("/"), tf.child_frame_id.lstrip("/")
            if parent == "map" and child == "odom":
                self.T_map_odom = T
            elif parent == "base_link":
                self.mounts[child] = T
                if child == "camera_link":
                    self.T_base_cam = mount_matrix(tr, q)

    def pose_at(self, t: float) -> Pose2 | None:
        """Map-frame robot pose at bus time t (nearest odometry sample)."""
        if not self._hist:
            return self.pose
        best = min(self._hist, key=lambda s: abs(s[0] - t))
        return compose(self.T_map_odom, best[1])
