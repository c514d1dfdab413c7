"""Goal poses from objects: stand off the object's surface by robot radius + margin, facing it.

Candidates lie on the object's footprint rectangle grown by the standoff; each
faces the nearest surface point (thesis Eq. 3.6: heading toward the object
surface). Free candidates are ranked by distance from the robot. When none is
free, the nearest free pose (within ``goal_search_radius`` of the surface) with
a clear line of sight to the object is used instead.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ten.config import TenConfig
from ten.costmap import Costmap


@dataclass
class GoalPose:
    """A goal G = (x, y, theta) and how it was found."""
    x: float
    y: float
    yaw: float
    kind: str = "standoff"  # standoff | viewpoint | approach (nearest reachable, no clear view) | pose

    def as_list(self) -> list[float]:
        return [round(self.x, 4), round(self.y, 4), round(self.yaw, 4)]


def footprint(obj: dict) -> tuple[np.ndarray, np.ndarray, float]:
    """(centre xy, half sizes, yaw) of an object dict with "position" and optional "size", "yaw"."""
    pos = obj.get("position")
    if not isinstance(pos, (list, tuple)) or len(pos) < 2:
        raise ValueError(f"object {obj.get('id')!r} has no usable position: {pos!r}")
    c = np.array([float(pos[0]), float(pos[1])])
    size = obj.get("size") or [0.2, 0.2]
    half = np.maximum(np.array([float(size[0]), float(size[1])]) / 2.0, 0.01)
    yaw = float(obj.get("yaw") or 0.0)
    if not (np.all(np.isfinite(c)) and np.all(np.isfinite(half)) and math.isfinite(yaw)):
        raise ValueError(f"object {obj.get('id')!r} has non-finite geometry")
    return c, half, yaw


def nearest_surface_point(c: np.ndarray, half: np.ndarray, yaw: float, p: np.ndarray) -> np.ndarray:
    """Closest point of the (rotated) rectangle to p (p itself if inside)."""
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    q = R.T @ (p - c)
    return c + R @ np.clip(q, -half, half)


def standoff_candidates(obj: dict, standoff: float, spacing: float = 0.05) -> list[GoalPose]:
    """Poses on the footprint grown by ``standoff``, each facing the nearest surface point."""
    c, half, yaw = footprint(obj)
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    pts = []
    hx, hy = half
    for axis, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):  # straight sides
        L = hy if axis == 0 else hx
        k = max(1, int(2 * L / spacing))
        for t in np.linspace(-L, L, k + 1):
            if axis == 0:
                base, normal = np.array([sign * hx, t]), np.array([sign, 0.0])
            else:
                base, normal = np.array([t, sign * hy]), np.array([0.0, sign])
            pts.append((base + standoff * normal, base))
    for cx, cy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):  # rounded corners
        a0 = math.atan2(cy, cx)
        corner = np.array([cx * hx, cy * hy])
        for a in np.linspace(a0 - math.pi / 4, a0 + math.pi / 4, 5):
            pts.append((corner + standoff * np.array([math.cos(a), math.sin(a)]), corner))
    out = []
    for p, s in pts:
        pw = c + R @ p
        sw = c + R @ s
        out.append(GoalPose(float(pw[0]), float(pw[1]), math.atan2(sw[1] - pw[1], sw[0] - pw[0]), "standoff"))
    return out


def _line_of_sight(cm: Costmap, a: np.ndarray, b: np.ndarray, ignore: np.ndarray | None) -> bool:
    n = int(np.linalg.norm(b - a) / (cm.resolution * 0.5)) + 2
    for t in np.linspace(0.0, 1.0, n):
        p = a + (b - a) * t
        r, c = cm.world_to_cell(p[0], p[1])
        if not cm.inside(r, c):
            return False
        if cm.dist[r, c] <= 0.0 and not (ignore is not None and ignore[r, c]):
            return False
    return True


ELEVATED_Z = 0.35  # m, an object whose bottom is higher than this sits on something (lidar at 0.17 m)


def object_goal_candidates(obj: dict, cm: Costmap, robot_xy, cfg: TenConfig, limit: int = 5,
                           reachable: np.ndarray | None = None) -> list[GoalPose]:
    """Ranked goal poses for an object (best first); empty when nothing reachable-looking exists.

    ``reachable`` (H, W bool), when given, keeps only poses the robot can drive to from
    where it is (a desk against a wall has free but enclosed spots behind it).
    """
    standoff = cfg.robot_radius + cfg.standoff_margin
    robot = np.asarray(robot_xy[:2], np.float64)

    def ok_cell(x: float, y: float) -> bool:
        if not cm.is_free(x, y):
            return False
        if reachable is None:
            return True
        r, c = cm.world_to_cell(x, y)
        return bool(cm.inside(r, c) and reachable[r, c])

    cands = [g for g in standoff_candidates(obj, standoff) if ok_cell(g.x, g.y)]
    if cands:
        cands.sort(key=lambda g: math.hypot(g.x - robot[0], g.y - robot[1]))
        return cands[:limit]
    # fallback: the nearest free pose that sees the object
    c, half, yaw = footprint(obj)
    H, W = cm.shape
    rad = cfg.goal_search_radius + float(np.linalg.norm(half))
    r0, c0 = cm.world_to_cell(c[0] - rad, c[1] - rad)
    r1, c1 = cm.world_to_cell(c[0] + rad, c[1] + rad)
    r0, c0, r1, c1 = max(r0, 0), max(c0, 0), min(r1, H - 1), min(c1, W - 1)
    if r1 < r0 or c1 < c0:
        return []
    rr, cc = np.mgrid[r0:r1 + 1, c0:c1 + 1]
    xs, ys = cm.cell_to_world(rr, cc)
    free = np.isfinite(cm.weights[r0:r1 + 1, c0:c1 + 1])
    if reachable is not None:
        free &= reachable[r0:r1 + 1, c0:c1 + 1]
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    q = np.stack([xs - c[0], ys - c[1]], -1) @ R  # object frame
    dq = np.maximum(np.abs(q) - half, 0.0)
    dsurf = np.hypot(dq[..., 0], dq[..., 1])
    ok = free & (dsurf >= standoff - 1e-6) & (dsurf <= standoff + cfg.goal_search_radius)
    ignore = np.zeros(cm.shape, bool)  # the object's own cells do not block the view
    grow = half + 2 * cm.resolution
    qa = np.stack([xs - c[0], ys - c[1]], -1) @ R
    ignore[r0:r1 + 1, c0:c1 + 1] = np.all(np.abs(qa) <= grow, axis=-1)
    idx = np.argwhere(ok)
    order = np.argsort(dsurf[ok] + 0.1 * np.hypot(xs[ok] - robot[0], ys[ok] - robot[1]))
    # something standing on furniture (a monitor on a desk) is seen over what the lidar maps around it:
    # the 2-D sight line through the desk's legs does not hide it from the camera
    pos, size = obj.get("position") or [0, 0, 0], obj.get("size") or [0, 0, 0]
    elevated = len(pos) > 2 and len(size) > 2 and float(pos[2]) - float(size[2]) / 2 > ELEVATED_Z
    out: list[GoalPose] = []
    for k in order[:1500]:
        i, j = idx[k]
        p = np.array([xs[i, j], ys[i, j]])
        s = nearest_surface_point(c, half, yaw, p)
        if elevated or _line_of_sight(cm, p, s, ignore):
            out.append(GoalPose(float(p[0]), float(p[1]), math.atan2(s[1] - p[1], s[0] - p[0]), "viewpoint"))
            if len(out) >= limit:
                break
    if not out and len(idx):
        # last resort: no clear sight line on the map (an estimate still half-seen, hard against a wall):
        # the reachable spot nearest the object, facing it; the caller says it is only as close as it got
        i, j = idx[order[0]]
        p = np.array([xs[i, j], ys[i, j]])
        s = nearest_surface_point(c, half, yaw, p)
        out.append(GoalPose(float(p[0]), float(p[1]), math.atan2(s[1] - p[1], s[0] - p[0]), "approach"))
    return out
