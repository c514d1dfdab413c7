"""Spatial relations between remembered objects: on / under versus beside, near, left of, ... and walls.

One predicate for grounding ("the box beside the table") and for answers ("what is on the counter?"), so
that "on" and "beside"/"next to" differ everywhere: a thing standing on the anchor is on it, never beside it.
"""
from __future__ import annotations

import math

from agent.core.geometry import to_local
from agent.llm.rooms import seg_dist

STRUCTURE = ("door", "window", "wall")  # parts of the building: never on or under anything
SIDE_RELATIONS = ("near", "next_to", "left_of", "right_of", "in_front_of", "behind")
ON_GAP = 0.15  # m, how far outside the anchor's footprint a thing's centre may be and still be on it (perception noise)


def xy(o: dict) -> tuple[float, float]:
    p = o.get("position") or [0.0, 0.0, 0.0]
    return float(p[0]), float(p[1])


def _z(o: dict) -> float:
    p = o.get("position") or [0.0, 0.0, 0.0]
    return float(p[2]) if len(p) > 2 else 0.0


def _size(o: dict) -> tuple[float, float, float]:
    s = o.get("size") or [0.4, 0.4, 0.4]
    return float(s[0]), float(s[1]), float(s[2]) if len(s) > 2 else 0.4


def local(o: dict, px: float, py: float) -> tuple[float, float]:
    """A point in the object's own axes (its ``yaw``; 0 when unknown)."""
    cx, cy = xy(o)
    return to_local(px, py, cx, cy, float(o.get("yaw") or 0.0))


def gap(c: dict, a: dict) -> float:
    """Distance (m) between the two footprints (boxes along their own axes), 0 when they overlap."""
    hx, hy = _size(a)[0] / 2, _size(a)[1] / 2
    lx, ly = local(a, *xy(c))
    d_a = math.hypot(max(abs(lx) - hx, 0.0), max(abs(ly) - hy, 0.0))
    return max(0.0, d_a - 0.5 * min(_size(c)[0], _size(c)[1]))


def over_footprint(c: dict, a: dict, margin: float = ON_GAP) -> bool:
    """c's centre lies above or below a's footprint."""
    hx, hy = _size(a)[0] / 2 + margin, _size(a)[1] / 2 + margin
    lx, ly = local(a, *xy(c))
    return abs(lx) <= hx and abs(ly) <= hy


def is_on(c: dict, a: dict) -> bool:
    """c stands on a: above a's footprint and its bottom near or above a's top."""
    if c is a or str(c.get("label")) in STRUCTURE or not over_footprint(c, a):
        return False
    top_a = _z(a) + _size(a)[2] / 2
    bottom_c = _z(c) - _size(c)[2] / 2
    (cx, cy, _), (ax, ay, _) = _size(c), _size(a)
    # its bottom at the anchor's top, or (perception's boxes are loose) its centre above it and it smaller
    return bottom_c >= top_a - 0.15 or (_z(c) >= top_a and cx * cy <= ax * ay)


def robot_frame(o: dict, pose: tuple[float, float, float]) -> tuple[float, float]:
    """(ahead, left) of an object in the robot frame, metres."""
    x, y = xy(o)
    dx, dy = x - pose[0], y - pose[1]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return c * dx + s * dy, -s * dx + c * dy


def relation_distance(c: dict, a: dict, rtype: str, pose, near_max: float) -> float | None:
    """How well c stands in relation ``rtype`` to anchor a (smaller is better; None: it does not)."""
    if c is a or (c.get("id") is not None and c.get("id") == a.get("id")):
        return None
    if rtype == "on":
        return gap(c, a) if is_on(c, a) else None
    if rtype == "under":
        return gap(c, a) if over_footprint(c, a) and _z(c) < _z(a) and not is_on(c, a) else None
    if rtype in SIDE_RELATIONS and (is_on(c, a) or is_on(a, c) or
                                    (over_footprint(c, a) and _z(c) < _z(a))):
        return None  # on it, holding it or under it: not beside it
    d = gap(c, a)
    if rtype in ("near", "next_to", "in"):
        lim = near_max if rtype != "next_to" else min(near_max, 1.0)
        return d if d <= lim else None
    if rtype in ("left_of", "right_of"):
        _, cl = robot_frame(c, pose)
        _, al = robot_frame(a, pose)
        ok = (cl > al) if rtype == "left_of" else (cl < al)
        return d if ok and d <= 2 * near_max else None
    if rtype in ("in_front_of", "behind"):
        rc = math.hypot(xy(c)[0] - pose[0], xy(c)[1] - pose[1])
        ra = math.hypot(xy(a)[0] - pose[0], xy(a)[1] - pose[1])
        ok = (rc < ra) if rtype == "in_front_of" else (rc > ra)
        return d if ok and d <= near_max else None
    return None


def wall_distance(c: dict, walls: list[tuple]) -> float:
    """Gap (m) from an object's footprint to the nearest wall segment (inf without walls)."""
    if not walls:
        return math.inf
    x, y = xy(c)
    r = 0.5 * min(_size(c)[0], _size(c)[1])
    return max(0.0, min(seg_dist(x, y, a, b) for a, b in walls) - r)
