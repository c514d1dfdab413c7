"""Viewing poses for support surfaces (tables, desks, benches, shelves): small things stand on them.

The camera is low (0.40 m) and looks nearly level, so the top of a 0.75 m table is in view only from
about 1.5 m away or more; driving up to the table hides what stands on it. A search for a small thing
therefore looks at each remembered support surface once from a pose ``view_distance`` m from its edge
with a clear line of sight, reachable on the known map, facing it.
"""
from __future__ import annotations

import math

import numpy as np

from ten.costmap import Costmap
from ten.goals import footprint
from ten.relevance import canonical

SUPPORTS = frozenset({"table", "desk", "bench", "counter", "shelf", "bookshelf", "cabinet", "cart", "nightstand",
                      "dresser", "workbench", "sideboard", "coffee table", "tv stand", "stool"})
LARGE = SUPPORTS | {"sofa", "bed", "fridge", "wardrobe", "whiteboard", "door", "window", "tv", "sink", "toilet",
                    "chair", "plant", "bathtub", "shower", "oven"}
CAM_Z = 0.40          # m, camera height (SimConfig.cam_z): how high the robot looks from
UP_VIEW = math.radians(18.0)  # rad, above the horizon the top of the picture reaches (half vfov - pitch, less a margin)
MIN_VIEW, MAX_VIEW = 1.2, 2.8  # m from the support's edge
DIRECTIONS = 16


def wants_supports(target: dict) -> bool:
    """A small thing (not furniture): worth looking for on tables, desks and shelves."""
    cat = canonical(target.get("category"))
    return bool(cat) and cat not in LARGE


def is_support(obj: dict) -> bool:
    return canonical(obj.get("label") or obj.get("category")) in SUPPORTS and not obj.get("stale")


def view_distance(obj: dict) -> float:
    """m from the support's edge at which its top (and a small thing on it) is inside the picture."""
    pos, size = obj.get("position") or [0, 0, 0], obj.get("size") or [0, 0, 0]
    top = float(pos[2]) + float(size[2]) / 2 if len(pos) > 2 and len(size) > 2 else 0.75
    d = (top + 0.15 - CAM_Z) / math.tan(UP_VIEW)  # a 0.15 m thing standing on the top edge
    return float(min(MAX_VIEW, max(MIN_VIEW, d)))


def _clear(cm: Costmap, a: np.ndarray, b: np.ndarray) -> bool:
    """No occupied cell on the segment a -> b except within 0.3 m of b (the support itself)."""
    L = float(np.linalg.norm(b - a))
    n = max(2, int(L / (cm.resolution * 0.5)))
    for t in np.linspace(0.0, 1.0, n):
        if L * (1.0 - t) < 0.3:
            break
        p = a + (b - a) * t
        r, c = cm.world_to_cell(p[0], p[1])
        if not cm.inside(r, c) or cm.dist[r, c] <= 0.0:
            return False
    return True


def support_view(obj: dict, cm: Costmap, dist: np.ndarray) -> tuple[float, float, float, float] | None:
    """(x, y, yaw, geodesic m) of the nearest reachable pose that sees ``obj``'s top, or None."""
    try:
        c, half, yaw = footprint(obj)
    except ValueError:
        return None
    R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    d = view_distance(obj)
    best = None
    for k in range(DIRECTIONS):
        a = 2 * math.pi * k / DIRECTIONS
        u = np.array([math.cos(a), math.sin(a)])
        ul = R.T @ u  # the support's own frame: distance from the centre to its edge along u
        edge = float(min(half[0] / max(abs(ul[0]), 1e-9), half[1] / max(abs(ul[1]), 1e-9)))
        p = c + u * (edge + d)
        r, col = cm.world_to_cell(p[0], p[1])
        if not cm.inside(r, col) or not np.isfinite(dist[r, col]) or not np.isfinite(cm.weights[r, col]):
            continue
        g = float(dist[r, col])
        if best is not None and g >= best[3]:
            continue
        if not _clear(cm, p, c + u * edge):
            continue
        best = (float(p[0]), float(p[1]), math.atan2(c[1] - p[1], c[0] - p[0]), g)
    return best


def support_goals(objects: dict[str, dict], cm: Costmap, dist: np.ndarray, done: set[str],
                  inside=None) -> list[tuple[str, tuple[float, float, float, float]]]:
    """(object id, view) for each support not looked at yet (and, with ``inside(x, y)``, in that area),
    nearest first."""
    out = []
    for oid, o in objects.items():
        if oid in done or not isinstance(o, dict) or not is_support(o):
            continue
        p = o.get("position") or []
        if len(p) < 2 or (inside is not None and not inside(float(p[0]), float(p[1]))):
            continue
        v = support_view(o, cm, dist)
        if v is not None:
            out.append((oid, v))
    out.sort(key=lambda t: t[1][3])
    return out
