"""Spatial relations from geometry over object dicts ({"position","size","yaw"?,"room"?}); a pure library.

Left/right and in-front/behind are as seen by the robot at `robot` = (x, y, yaw). Used by the
VLMNode's answers and importable by the LLMNode's grounding (no bus or node imports here).
"""
from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

Pose = Sequence[float]  # (x, y, yaw) in the map frame

NEAR_DIST = 1.0  # m, footprint gap for "near"
NEXT_TO_GAP = 0.5  # m, footprint gap for "next_to"
SIDE_MARGIN = 0.1  # m, lateral offset needed for left_of / right_of
DEPTH_MARGIN = 0.1  # m, range difference needed for in_front_of / behind
ON_TOL = 0.08  # m, gap between the bottom of the object and the top of its support
BETWEEN_WIDTH = 0.5  # fraction of the anchor distance allowed off the line for "between"


def _pos(o: dict) -> np.ndarray:
    p = o.get("position")
    if p is None or len(p) < 2:
        raise ValueError(f"object {o.get('id', o)!r} needs a 'position' [x, y, z]")
    p = [float(v) for v in p] + [0.0] * (3 - len(p))
    return np.asarray(p[:3])


def _size(o: dict) -> np.ndarray:
    s = o.get("size") or [0.0, 0.0, 0.0]
    return np.asarray([max(float(v), 0.0) for v in s][:3] + [0.0] * (3 - len(s)))


def footprint(o: dict) -> np.ndarray:
    """The 4 corners (4×2) of the object's yawed footprint rectangle."""
    c, s = _pos(o)[:2], _size(o)[:2] / 2.0
    yaw = float(o.get("yaw") or 0.0)
    r = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * s
    return corners @ r.T + c


def _cross(u: np.ndarray, v: np.ndarray) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


def _inside(p: np.ndarray, poly: np.ndarray) -> bool:
    signs = [_cross(poly[(i + 1) % 4] - poly[i], p - poly[i]) for i in range(4)]
    return all(v >= -1e-9 for v in signs) or all(v <= 1e-9 for v in signs)


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = 0.0 if not ab.any() else float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def gap(a: dict, b: dict) -> float:
    """Shortest horizontal distance between two footprints (0 when they overlap)."""
    pa, pb = footprint(a), footprint(b)
    if any(_inside(p, pb) for p in pa) or any(_inside(p, pa) for p in pb):
        return 0.0
    d = min(_seg_dist(p, pb[j], pb[(j + 1) % 4]) for p in pa for j in range(4))
    return min(d, min(_seg_dist(p, pa[j], pa[(j + 1) % 4]) for p in pb for j in range(4)))


def _zrange(o: dict) -> tuple[float, float]:
    z, h = _pos(o)[2], _size(o)[2] / 2.0
    return z - h, z + h


def near(a: dict, b: dict, dist: float = NEAR_DIST) -> bool:
    """Footprints within `dist` m of each other."""
    return gap(a, b) <= dist


def next_to(a: dict, b: dict, dist: float = NEXT_TO_GAP) -> bool:
    """Side by side: footprints within `dist` m, heights overlapping, neither on the other."""
    (a0, a1), (b0, b1) = _zrange(a), _zrange(b)
    return gap(a, b) <= dist and min(a1, b1) - max(a0, b0) > 0 and not on(a, b) and not on(b, a)


def _view(a: dict, b: dict, robot: Pose) -> tuple[float, float]:
    """(lateral offset of a from b, positive = left; range of a minus range of b) as seen from robot."""
    if robot is None or len(robot) < 2:
        raise ValueError("left/right/front/behind need the robot pose (x, y, yaw)")
    r = np.asarray(robot[:2], float)
    pa, pb = _pos(a)[:2], _pos(b)[:2]
    mid = (pa + pb) / 2.0 - r
    n = np.linalg.norm(mid)
    d = mid / n if n > 1e-9 else np.array([math.cos(robot[2]), math.sin(robot[2])])
    diff = pa - pb
    lateral = float(d[0] * diff[1] - d[1] * diff[0])
    return lateral, float(np.linalg.norm(pa - r) - np.linalg.norm(pb - r))


def left_of(a: dict, b: dict, robot: Pose, margin: float = SIDE_MARGIN) -> bool:
    """a appears left of b to the robot."""
    return _view(a, b, robot)[0] > margin


def right_of(a: dict, b: dict, robot: Pose, margin: float = SIDE_MARGIN) -> bool:
    """a appears right of b to the robot."""
    return _view(a, b, robot)[0] < -margin


def in_front_of(a: dict, b: dict, robot: Pose, margin: float = DEPTH_MARGIN) -> bool:
    """a is between the robot and b (nearer, and not far off to the side)."""
    lat, rng = _view(a, b, robot)
    return rng < -margin and abs(lat) <= max(1.0, float(np.max(_size(b)[:2]))) and near(a, b, 1.5)


def behind(a: dict, b: dict, robot: Pose, margin: float = DEPTH_MARGIN) -> bool:
    """a is farther than b along roughly the same line of sight."""
    lat, rng = _view(a, b, robot)
    return rng > margin and abs(lat) <= max(1.0, float(np.max(_size(b)[:2]))) and near(a, b, 1.5)


def on(a: dict, b: dict, tol: float = ON_TOL) -> bool:
    """a rests on b: a's bottom at b's top and a's centre over b's footprint."""
    a0, _ = _zrange(a)
    _, b1 = _zrange(b)
    return abs(a0 - b1) <= tol and _inside(_pos(a)[:2], footprint(b))


def under(a: dict, b: dict, tol: float = ON_TOL) -> bool:
    """a is below b's top with its centre inside b's footprint (a ball under a table), and not carrying b."""
    _, a1 = _zrange(a)
    _, b1 = _zrange(b)
    return a1 <= b1 - tol and _inside(_pos(a)[:2], footprint(b)) and not on(b, a)


def in_room(a: dict, room: str) -> bool:
    """a's room (scene metadata) is the named room (case-insensitive)."""
    r = a.get("room")
    want = str(room).replace("_", " ").lower().split()
    # "the office" names office_a and office_b alike; "office a" only office_a
    return isinstance(r, str) and bool(want) and set(want) <= set(r.replace("_", " ").lower().split())


def between(a: dict, b: dict, c: dict, width: float = BETWEEN_WIDTH) -> bool:
    """a lies on the segment b–c, within `width`·|bc| (at least 0.3 m) of the line."""
    pa, pb, pc = _pos(a)[:2], _pos(b)[:2], _pos(c)[:2]
    bc = pc - pb
    L = float(np.linalg.norm(bc))
    if L < 1e-6:
        return False
    t = float(np.dot(pa - pb, bc) / (L * L))
    off = abs(float(bc[0] * (pa - pb)[1] - bc[1] * (pa - pb)[0])) / L
    return 0.0 < t < 1.0 and off <= max(0.3, width * L)


BINARY: dict[str, Callable[..., bool]] = {"near": near, "next_to": next_to, "on": on, "under": under}
VIEW: dict[str, Callable[..., bool]] = {"left_of": left_of, "right_of": right_of,
                                        "in_front_of": in_front_of, "behind": behind}
RELATIONS = sorted([*BINARY, *VIEW, "in", "between"])


def holds(rel: str, a: dict, anchors: Sequence[dict | str], robot: Pose | None = None) -> bool:
    """Does relation `rel` hold between a and its anchor(s)? Unknown names list the choices."""
    if rel in BINARY:
        return BINARY[rel](a, _one(rel, anchors))
    if rel in VIEW:
        return VIEW[rel](a, _one(rel, anchors), robot)
    if rel == "in":
        anc = _one(rel, anchors)
        return in_room(a, anc if isinstance(anc, str) else (anc.get("room") or anc.get("label") or ""))
    if rel == "between":
        if len(anchors) != 2:
            raise ValueError(f"'between' needs 2 anchors, got {len(anchors)}")
        return between(a, anchors[0], anchors[1])
    raise ValueError(f"unknown relation {rel!r}; choices: {', '.join(RELATIONS)}")


def _one(rel: str, anchors: Sequence) -> dict:
    if len(anchors) != 1:
        raise ValueError(f"{rel!r} needs exactly 1 anchor, got {len(anchors)}")
    return anchors[0]


def all_relations(objects: Sequence[dict], robot: Pose | None = None) -> list[tuple[str, str, str]]:
    """Every (subject id, relation, anchor id) that holds between pairs of objects."""
    out = []
    for a in objects:
        for b in objects:
            if a is b:
                continue
            for name, fn in BINARY.items():
                if fn(a, b):
                    out.append((a["id"], name, b["id"]))
            if robot is not None:
                for name, fn in VIEW.items():
                    if fn(a, b, robot):
                        out.append((a["id"], name, b["id"]))
    return out


def order_left_to_right(objects: Sequence[dict], robot: Pose) -> list[dict]:
    """Objects sorted by bearing from the robot, leftmost first (for ordinals)."""
    x, y, yaw = float(robot[0]), float(robot[1]), float(robot[2])

    def bearing(o: dict) -> float:
        p = _pos(o)
        return math.atan2(math.sin(math.atan2(p[1] - y, p[0] - x) - yaw), math.cos(math.atan2(p[1] - y, p[0] - x) - yaw))
    return sorted(objects, key=bearing, reverse=True)
