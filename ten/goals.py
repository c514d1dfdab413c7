"""Goal poses from objects: stand off the object's surface by robot radius + margin, facing it.

Candidates lie on the object's footprint rectangle grown by the standoff; each
faces the nearest surface point (thesis Eq. 3.6: heading toward the object
surface). Free candidates are ranked by the length of the way there (``path_dist``,
the geodesic from the robot, when given: a pose 0.6 m away behind a stool is 1.6 m
of driving; else the straight line), never-seen cells after seen ones; none may lie
inside another known floor-standing object (the lidar maps only a desk's front edge,
so the cells under a box on a bench look unknown, hence optimistically free). With the
floor plan's rooms, poses inside the room the object stands in are used when there are
any: a TV on a cabinet against a wall, or a whiteboard on it, is 0.3 m from the
corridor behind that wall in a straight line. When none is free, the nearest free pose
(within ``goal_search_radius`` of the surface) with a clear line of sight to the
object is used instead.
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


def surface_distance(obj: dict, x: float, y: float) -> float:
    """Distance (m) from (x, y) to the object's footprint (0 inside); raises ValueError on bad geometry."""
    c, half, yaw = footprint(obj)
    p = np.array([x, y], float)
    return float(np.linalg.norm(p - nearest_surface_point(c, half, yaw, p)))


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
PASSABLE = frozenset({"door", "doorway", "rug", "carpet", "mat"})  # objects a robot drives over or through
UNKNOWN_PENALTY = 1.0  # m, a candidate on never-seen cells ranks as if this much farther
VIEW_UNKNOWN_PENALTY = 0.2  # m of surface distance, the same for fallback viewpoints (ranked by nearness)
CLEARANCE_SLACK = 0.02  # m beyond the safety stop's reach: poses closer to an obstacle only when no other exists
SIDE_TOLERANCE = 0.05  # m, viewpoints this close in nearness to a thing on furniture are its nearest side
ELEVATED_UNKNOWN_PENALTY = 0.05  # m, a never-seen spot there (the far side is seen last, often never)


def elevated(obj: dict) -> bool:
    """True for a thing standing on furniture (bottom above ELEVATED_Z): a cup on a table, a monitor on a desk."""
    pos, size = obj.get("position") or [0, 0, 0], obj.get("size") or [0, 0, 0]
    try:
        return len(pos) > 2 and len(size) > 2 and float(pos[2]) - float(size[2]) / 2 > ELEVATED_Z
    except (TypeError, ValueError):
        return False


def _standing(obj: dict) -> bool:
    """True for an object that stands on the floor and blocks the robot (not a door, not on a shelf)."""
    if str(obj.get("label") or obj.get("category") or "").lower() in PASSABLE or obj.get("stale"):
        return False
    pos, size = obj.get("position") or [], obj.get("size") or []
    if len(pos) < 2 or len(size) < 2:
        return False
    bottom = float(pos[2]) - float(size[2]) / 2 if len(pos) > 2 and len(size) > 2 else 0.0
    return bottom <= ELEVATED_Z


def _blocker_mask(others: list[dict], xs: np.ndarray, ys: np.ndarray, grow: float,
                  robot: np.ndarray) -> np.ndarray:
    """Points (xs, ys) inside another floor-standing object's footprint grown by ``grow``.

    An estimate that contains the robot itself is wrong (the robot stands there) and is skipped.
    """
    blocked = np.zeros(np.shape(xs), bool)
    for o in others:
        if not _standing(o):
            continue
        try:
            c, half, yaw = footprint(o)
        except ValueError:
            continue
        R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        if np.all(np.abs(R.T @ (robot - c)) <= half + grow):
            continue
        q = np.stack([np.asarray(xs) - c[0], np.asarray(ys) - c[1]], -1) @ R
        blocked |= np.all(np.abs(q) <= half + grow, axis=-1)
    return blocked


def home_room(obj: dict, rooms: list | None):
    """The plan room (``ten.rooms.RoomArea``) holding the object's centre; None without a plan, for an
    object in no room, and for doors (they join two rooms)."""
    pos = obj.get("position") or []
    label = str(obj.get("label") or obj.get("category") or "").lower()
    if not rooms or len(pos) < 2 or label in PASSABLE:
        return None
    return next((r for r in rooms if r.contains(float(pos[0]), float(pos[1]))), None)


def way_to(cm: Costmap, path_dist: np.ndarray | None, robot: np.ndarray, g: GoalPose) -> float:
    """m of driving from the robot to ``g``: the geodesic where ``path_dist`` reaches it, else the straight
    line (after every geodesic one when a field is given: beyond its bound or not reached)."""
    line = math.hypot(g.x - robot[0], g.y - robot[1])
    if path_dist is None:
        return line
    r, c = cm.world_to_cell(g.x, g.y)
    d = float(path_dist[r, c]) if cm.inside(r, c) else math.inf
    return d if math.isfinite(d) else WAY_BEYOND + line


WAY_BEYOND = 1e3  # m added to the straight line of a pose the geodesic field does not reach


def object_goal_candidates(obj: dict, cm: Costmap, robot_xy, cfg: TenConfig, limit: int = 5,
                           reachable: np.ndarray | None = None,
                           others: list[dict] | None = None,
                           path_dist: np.ndarray | None = None, rooms: list | None = None,
                           nearest_side: bool = True) -> list[GoalPose]:
    """Ranked goal poses for an object (best first); empty when nothing reachable-looking exists.

    ``reachable`` (H, W bool), when given, keeps only poses the robot can drive to from
    where it is (a desk against a wall has free but enclosed spots behind it). ``others``:
    the other known objects; no pose lies inside a floor-standing one (the bench under a box).
    ``path_dist`` (H, W m, inf where not reached): the way from the robot, which ranks the
    standoff poses (a bounded field: poses beyond its bound rank after, by straight line).
    ``rooms``: the floor plan's ``ten.rooms.RoomArea``; poses outside the object's room rank last.
    ``nearest_side``: a thing on furniture is reached at the support's side nearest it even when that side
    is never-seen (False after a blocked try: then ranked as any viewpoint, where a seen spot counts 0.2 m
    nearer).
    """
    home = home_room(obj, rooms)
    standoff = cfg.robot_radius + cfg.standoff_margin
    robot = np.asarray(robot_xy[:2], np.float64)
    clear = cfg.robot_radius + cfg.stop_margin + CLEARANCE_SLACK  # m, room for the safety stop

    def ok_cell(x: float, y: float) -> bool:
        if not cm.is_free(x, y):
            return False
        if reachable is None:
            return True
        r, c = cm.world_to_cell(x, y)
        return bool(cm.inside(r, c) and reachable[r, c])

    others = others or []
    cands = [g for g in standoff_candidates(obj, standoff) if ok_cell(g.x, g.y)]
    if cands and others:
        gx, gy = np.array([g.x for g in cands]), np.array([g.y for g in cands])
        inside = _blocker_mask(others, gx, gy, cfg.robot_radius, robot)
        close = _blocker_mask(others, gx, gy, clear, robot)  # no room for the safety stop (as below)
        cands = [g for g, n in zip(cands, close) if not n] or [g for g, b in zip(cands, inside) if not b]
    if cands and home is not None:
        cands = [g for g in cands if home.contains(g.x, g.y)] or cands  # not from behind the room's wall
    if cands:
        roomy = [g for g in cands if cm.distance_at(g.x, g.y) >= clear]
        cands = roomy or cands  # a pose the safety stop lets the robot drive into, when there is one
        cands.sort(key=lambda g: way_to(cm, path_dist, robot, g)
                   + (UNKNOWN_PENALTY if cm.is_unknown(g.x, g.y) else 0.0))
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
    on_top = elevated(obj)
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    q = np.stack([xs - c[0], ys - c[1]], -1) @ R  # object frame
    dq = np.maximum(np.abs(q) - half, 0.0)
    dsurf = np.hypot(dq[..., 0], dq[..., 1])
    ok = free & (dsurf >= standoff - 1e-6) & (dsurf <= standoff + cfg.goal_search_radius)
    if others:
        # beside remembered furniture, as much room as the safety stop needs, when such spots exist: the lidar
        # sees a stool or a table as legs, so a spot squeezed between a stool and a bench looked free and the
        # safety stop blocked every try (nav-lab-hard-09); and a never-seen far side (no obstacle cells yet)
        # would look nearer to a thing on furniture than the seen side by that margin
        tight = ok & ~_blocker_mask(others, xs, ys, cfg.robot_radius, robot)
        roomy_objs = tight & ~_blocker_mask(others, xs, ys, clear, robot)
        ok = roomy_objs if roomy_objs.any() else tight
    if home is not None:  # viewpoints inside the object's room, when there are any
        same = ok & home.mask(cm.shape, cm.resolution, cm.origin)[r0:r1 + 1, c0:c1 + 1]
        ok = same if same.any() else ok
    roomy = ok & (cm.dist[r0:r1 + 1, c0:c1 + 1] >= clear)
    if roomy.any():
        ok = roomy  # spots the safety stop lets the robot drive into, when there are any
    ignore = np.zeros(cm.shape, bool)  # the object's own cells do not block the view
    grow = half + 2 * cm.resolution
    qa = np.stack([xs - c[0], ys - c[1]], -1) @ R
    ignore[r0:r1 + 1, c0:c1 + 1] = np.all(np.abs(qa) <= grow, axis=-1)
    idx = np.argwhere(ok)
    unseen = cm.unknown[r0:r1 + 1, c0:c1 + 1][ok] if cm.unknown is not None else np.zeros(len(idx), bool)
    # nearness to the object first (a viewpoint counts only within 1 m of it); a never-seen spot costs a little
    near = dsurf[ok]
    key = near + 0.1 * np.hypot(xs[ok] - robot[0], ys[ok] - robot[1])
    if on_top and nearest_side and near.size:
        # a cup on a table is reached at the table's side nearest the cup, not the side first seen (the far
        # side is never-seen until walked round): 3 of the 20 nav failures at 7b2ae38 stopped on a far side
        key = key + ELEVATED_UNKNOWN_PENALTY * unseen + 10.0 * (near > near.min() + SIDE_TOLERANCE)
    else:  # and a thing on furniture whose nearest side failed once: by nearness, seen spots a little first
        key = key + VIEW_UNKNOWN_PENALTY * unseen
    order = np.argsort(key, kind="stable")
    # something standing on furniture (a monitor on a desk) is seen over what the lidar maps around it:
    # the 2-D sight line through the desk's legs does not hide it from the camera
    out: list[GoalPose] = []
    for k in order[:1500]:
        i, j = idx[k]
        p = np.array([xs[i, j], ys[i, j]])
        s = nearest_surface_point(c, half, yaw, p)
        if on_top or _line_of_sight(cm, p, s, ignore):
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
