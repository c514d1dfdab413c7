"""Pure-pursuit path follower: the baseline controller TEB is compared against."""
from __future__ import annotations

import math

import numpy as np

from ten.config import TenConfig
from ten.costmap import Costmap
from ten.teb import TebResult


class PurePursuit:
    """Steer toward the path point one lookahead ahead; slow down in curves and near the end."""

    name = "pure_pursuit"

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg

    def reset(self) -> None:
        """Stateless; present for the controller interface."""

    def plan(self, pose, vel, path: np.ndarray, cm: Costmap, goal_yaw: float | None = None) -> TebResult:
        """Command (v, w) following ``path`` (M, 2) from ``pose`` (x, y, yaw)."""
        path = np.asarray(path, np.float64)
        if path.ndim != 2 or path.shape[0] < 1 or path.shape[1] != 2 or not np.all(np.isfinite(path)):
            raise ValueError(f"path must be a finite (M, 2) array, got shape {path.shape}")
        x, y, th = (float(p) for p in pose)
        d = np.linalg.norm(path - (x, y), axis=1)
        i0 = int(np.argmin(d))
        L = self.cfg.lookahead
        j = i0
        while j < len(path) - 1 and np.hypot(path[j, 0] - x, path[j, 1] - y) < L:
            j += 1
        tx, ty = path[j]
        dx, dy = tx - x, ty - y
        lx = math.cos(th) * dx + math.sin(th) * dy
        ly = -math.sin(th) * dx + math.cos(th) * dy
        dist = math.hypot(lx, ly)
        if dist < 1e-6:
            return TebResult(0.0, 0.0, True, np.array([[x, y, th]]), np.zeros(0))
        alpha = math.atan2(ly, lx)
        remaining = float(d[i0] + np.linalg.norm(np.diff(path[i0:], axis=0), axis=1).sum())
        v = min(self.cfg.max_vel, max(0.04, remaining * 1.0))
        v *= max(0.2, math.cos(alpha)) if abs(alpha) < math.pi / 2 else 0.0
        curv = 2.0 * ly / (dist * dist)
        w = max(-self.cfg.max_ang, min(self.cfg.max_ang, v * curv if v > 0 else 1.5 * alpha))
        feasible = cm.distance_at(x + 0.1 * math.cos(th), y + 0.1 * math.sin(th)) > self.cfg.robot_radius
        return TebResult(v, w, feasible, np.array([[x, y, th], [tx, ty, math.atan2(dy, dx)]]), np.zeros(1))
