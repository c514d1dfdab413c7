"""TEB local planner: a timed elastic band of poses (x, y, theta) and time intervals dT.

The band from the robot pose to a local goal 3 m along the global path is
optimised (projected L-BFGS in numba, warm-started from the last band) for the weighted sum of
smoothness ||x_{k+1} - 2 x_k + x_{k-1}||^2, obstacle potential phi(d(x_k)) from
the costmap distance field, dynamics (v^2/vmax^2 + w^2/wmax^2 with penalties past
the velocity/acceleration limits), time sum(dT) and the diff-drive
non-holonomic constraint. The first band edge gives the command (v, w).
The cost, its analytic gradient and the minimiser live in ten.teb_band (numba).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from agent.core.geometry import wrap
from ten.config import TenConfig
from ten.costmap import Costmap
from ten.teb_band import _lbfgs


@dataclass
class TebResult:
    """Command from the band plus whether the optimised band is collision-free."""
    v: float
    w: float
    feasible: bool
    band: np.ndarray  # (N, 3) poses
    dt: np.ndarray    # (N-1,) s
    reason: str = ""


def local_goal(path: np.ndarray, pose, horizon: float) -> tuple[np.ndarray, int, bool]:
    """Point on the path ``horizon`` m past the point nearest the robot; (point, index, is_path_end)."""
    d = np.linalg.norm(path - np.asarray(pose[:2]), axis=1)
    i0 = int(np.argmin(d))
    seg = np.linalg.norm(np.diff(path[i0:], axis=0), axis=1)
    s = np.cumsum(seg)
    j = int(np.searchsorted(s, horizon))
    idx = min(i0 + j + 1, len(path) - 1) if len(seg) else i0
    return path[idx], idx, idx == len(path) - 1


class TebPlanner:
    """Warm-started timed elastic band; call :meth:`plan` once per control cycle."""

    name = "teb"

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.t = cfg.teb
        self.band: np.ndarray | None = None
        self.dt: np.ndarray | None = None
        self.last_band_size = 0
        self.P = np.array([self.t.w_smooth, self.t.w_obstacle, self.t.w_velocity, self.t.w_limits,
                           self.t.w_time, self.t.w_kinematic, self.t.w_forward,
                           cfg.max_vel, cfg.max_ang, cfg.max_acc, self.t.obstacle_clearance], np.float64)

    def reset(self) -> None:
        self.band = None
        self.dt = None

    def _initial_band(self, pose, goal_xyt, path: np.ndarray, i_goal: int) -> tuple[np.ndarray, np.ndarray]:
        """Band poses from the warm band if it still fits, else along the global path."""
        d = np.linalg.norm(path[: i_goal + 1] - np.asarray(pose[:2]), axis=1)
        i0 = int(np.argmin(d))
        pts = np.vstack([np.asarray(pose[:2])[None], path[i0 + 1: i_goal + 1]])
        if self.band is not None and np.linalg.norm(self.band[-1, :2] - goal_xyt[:2]) < 0.3:
            k = int(np.argmin(np.linalg.norm(self.band[:, :2] - np.asarray(pose[:2]), axis=1)))
            pts = np.vstack([np.asarray(pose[:2])[None], self.band[k + 1:-1, :2], np.asarray(goal_xyt[:2])[None]])
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        L = float(s[-1])
        n = int(np.clip(math.ceil(L / self.t.pose_spacing) + 1, self.t.min_poses, self.t.max_poses))
        q = np.linspace(0.0, L, n)
        xs = np.interp(q, s, pts[:, 0]) if L > 1e-9 else np.full(n, pose[0])
        ys = np.interp(q, s, pts[:, 1]) if L > 1e-9 else np.full(n, pose[1])
        xs[-1], ys[-1] = goal_xyt[0], goal_xyt[1]
        th = np.empty(n)
        th[0] = pose[2]
        for k in range(1, n - 1):
            th[k] = math.atan2(ys[k + 1] - ys[k - 1], xs[k + 1] - xs[k - 1])
        th[-1] = goal_xyt[2]
        dt = np.full(n - 1, max(L / max(n - 1, 1) / self.cfg.max_vel, self.t.dt_min))
        return np.stack([xs, ys, th], axis=1), dt

    def plan(self, pose, vel, path: np.ndarray, cm: Costmap, goal_yaw: float | None = None) -> TebResult:
        """Optimise the band along ``path`` (M, 2) and return the first command."""
        pose = np.asarray(pose, np.float64)
        path = np.asarray(path, np.float64)
        if path.ndim != 2 or path.shape[0] < 1 or path.shape[1] != 2 or not np.all(np.isfinite(path)):
            raise ValueError(f"path must be a finite (M, 2) array, got shape {path.shape}")
        if not np.all(np.isfinite(pose)):
            raise ValueError(f"pose must be finite, got {pose}")
        gp, ig, is_end = local_goal(path, pose, self.t.horizon)
        if is_end and goal_yaw is not None:
            g_th = float(goal_yaw)
        else:
            j0, j1 = max(ig - 3, 0), min(ig + 3, len(path) - 1)
            g_th = math.atan2(path[j1, 1] - path[j0, 1], path[j1, 0] - path[j0, 0]) if j1 > j0 else pose[2]
        goal = np.array([gp[0], gp[1], g_th])
        band, dt = self._initial_band(pose, goal, path, ig)
        N = len(band)
        m = N - 2
        # unwrap headings so the optimiser sees continuous angles
        th = band[:, 2].copy()
        for k in range(1, N):
            th[k] = th[k - 1] + wrap(th[k] - th[k - 1])
        z0 = np.concatenate([band[1:-1, 0], band[1:-1, 1], th[1:-1], dt])
        lo = np.concatenate([np.full(3 * m, -np.inf), np.full(N - 1, self.t.dt_min)])
        hi = np.concatenate([np.full(3 * m, np.inf), np.full(N - 1, self.t.dt_max)])
        z, _ = _lbfgs(z0, lo, hi, self.t.iterations, N, pose[0], pose[1], pose[2], goal[0], goal[1], th[-1],
                      float(vel[0]), self.P, cm.dist, cm.origin[0], cm.origin[1], cm.resolution)
        out = np.empty((N, 3))
        out[0] = (pose[0], pose[1], pose[2])
        out[-1] = (goal[0], goal[1], th[-1])
        out[1:-1, 0], out[1:-1, 1], out[1:-1, 2] = z[:m], z[m:2 * m], z[2 * m:3 * m]
        dts = z[3 * m:]
        self.band, self.dt, self.last_band_size = out, dts, N
        dx, dy = out[1, 0] - out[0, 0], out[1, 1] - out[0, 1]
        v = (dx * math.cos(pose[2]) + dy * math.sin(pose[2])) / dts[0]
        w = wrap(out[1, 2] - out[0, 2]) / dts[0]
        v = float(np.clip(v, -self.cfg.max_vel, self.cfg.max_vel))
        w = float(np.clip(w, -self.cfg.max_ang, self.cfg.max_ang))
        r_hit = self.cfg.robot_radius
        dmin = min(cm.distance_at(p[0], p[1]) for p in out[1:min(N, 6)])
        feasible = dmin > r_hit
        return TebResult(v, w, feasible, out, dts, "" if feasible else
                         f"band passes {dmin:.2f} m from an obstacle (robot radius {r_hit:.3f} m)")


def warmup() -> None:
    """Compile or load the band cost so the first cycle is fast."""
    cfg = TenConfig()
    from ten.costmap import build_costmap
    cm = build_costmap(np.zeros((20, 20), bool), 0.05, (0.0, 0.0), cfg)
    TebPlanner(cfg).plan((0.2, 0.5, 0.0), (0.0, 0.0), np.array([[0.2, 0.5], [0.8, 0.5]]), cm)


warmup()
