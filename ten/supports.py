"""Viewing poses for support surfaces (tables, desks, benches, shelves): small things stand on them.

The camera is low (0.40 m) and looks nearly level: what stands on a 0.75 m table shows above its
near edge only from about 1-2.5 m away, and only on the side it is near, so driving up to the table
hides it. A search for a small thing therefore looks at each side of each remembered support surface
once, from ``view_distance`` m in front of that side (reachable on the known map, clear line of sight);
a side the camera already faced from about that distance in passing counts as looked at. (A flat
thing far from every edge of a tall support -- a 3 cm laptop 0.3 m in on a 0.9 m bench -- shows only
from ~5 m, as a sliver under the perception's 30 px minimum: not findable with this camera.)
"""
from __future__ import annotations

import math

import numpy as np

from agent.core.geometry import wrap
from ten.costmap import Costmap
from ten.goals import footprint
from ten.relevance import canonical

SUPPORTS = frozenset({"table", "desk", "bench", "counter", "shelf", "bookshelf", "cabinet", "cart", "nightstand",
                      "dresser", "workbench", "sideboard", "coffee table", "tv stand", "stool"})
SMALL_THINGS = frozenset({"cup", "book", "laptop", "bottle", "keys", "phone", "remote", "plate", "bowl", "glass",
                          "vase", "pen", "tablet", "wallet", "can", "mouse", "keyboard", "clock", "camera"})
CAM_Z = 0.40          # m, camera height (SimConfig.cam_z): how high the robot looks from
UP_VIEW = math.radians(18.0)  # rad, above the horizon the top of the picture reaches (half vfov - pitch, less a margin)
MIN_VIEW, PREFERRED_VIEW, MAX_VIEW = 1.4, 2.4, 2.8  # m from the support's edge
DIRECTIONS = 16


def wants_supports(target: dict) -> bool:
    """A small thing that usually stands on furniture: worth looking for on tables, desks and shelves. (Not
    a box: as often on the floor, and support views then only cost time -- gen:101 'the blue box' took
    ~100 s of 300 looking at shelves and desks.)"""
    return canonical(target.get("category")) in SMALL_THINGS


def is_support(obj: dict) -> bool:
    return canonical(obj.get("label") or obj.get("category")) in SUPPORTS and not obj.get("stale")


def view_distance(obj: dict) -> float:
    """m from the support's edge to look from: far enough that the sight line over the near edge rises
    little (a 5 cm book 0.25 m in on a 0.73 m desk shows from >= 1.5 m), near enough that the top is
    inside the picture and a small thing is still a few dozen pixels."""
    pos, size = obj.get("position") or [0, 0, 0], obj.get("size") or [0, 0, 0]
    top = float(pos[2]) + float(size[2]) / 2 if len(pos) > 2 and len(size) > 2 else 0.75
    d = (top + 0.15 - CAM_Z) / math.tan(UP_VIEW)  # a 0.15 m thing standing on the top still in the picture
    return float(min(MAX_VIEW, max(PREFERRED_VIEW, d)))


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


def faces(obj: dict) -> list[tuple[np.ndarray, np.ndarray]]:
    """(face centre, outward unit normal) of the four sides of an object's yawed footprint."""
    c, half, yaw = footprint(obj)
    ux, uy = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
    return [(c + ux * half[0], ux), (c - ux * half[0], -ux), (c + uy * half[1], uy), (c - uy * half[1], -uy)]


def face_view(obj: dict, k: int, cm: Costmap, dist: np.ndarray) -> tuple[float, float, float, float] | None:
    """(x, y, yaw, geodesic m) of a pose in front of side ``k``, facing it: ``view_distance`` away, else nearer
    (down to ``MIN_VIEW``: small rooms), reachable on the known map with a clear line of sight to the side."""
    f, n = faces(obj)[k]
    d0 = view_distance(obj)
    for d in (d0, 0.75 * d0, MIN_VIEW):
        p = f + n * max(d, MIN_VIEW)
        r, col = cm.world_to_cell(p[0], p[1])
        if not cm.inside(r, col) or not np.isfinite(dist[r, col]) or not np.isfinite(cm.weights[r, col]):
            continue
        if not _clear(cm, p, f):
            continue
        return float(p[0]), float(p[1]), math.atan2(-n[1], -n[0]), float(dist[r, col])
    return None


def seen_sides(objects: dict[str, dict], pose, done: set) -> list[tuple[str, int]]:
    """Sides of supports the camera is looking at from about their viewing distance now (not yet in ``done``):
    in front of the side, within 25 degrees of the heading (the map's line of sight is not checked)."""
    out = []
    x, y, yaw = pose
    for oid, o in objects.items():
        if not isinstance(o, dict) or not is_support(o):
            continue
        try:
            fs = faces(o)
        except ValueError:
            continue
        d = view_distance(o)
        for k, (f, n) in enumerate(fs):
            if (oid, k) in done:
                continue
            rel = np.array([x, y]) - f
            ahead = float(rel @ n)
            if not (MIN_VIEW <= ahead <= d + 1.0) or abs(float(rel @ np.array([-n[1], n[0]]))) > 0.6 * ahead:
                continue
            bearing = math.atan2(f[1] - y, f[0] - x)
            if abs(wrap(bearing - yaw)) <= math.radians(25.0):  # the same float operations as the inline form
                out.append((oid, k))
    return out


def support_goals(objects: dict[str, dict], cm: Costmap, dist: np.ndarray, done: set,
                  inside=None) -> list[tuple[tuple[str, int], tuple[float, float, float, float]]]:
    """((object id, side), view) for each side of a support not looked at yet (and, with ``inside(x, y)``,
    standing in that area), nearest first."""
    out = []
    for oid, o in objects.items():
        if not isinstance(o, dict) or not is_support(o):
            continue
        p = o.get("position") or []
        if len(p) < 2 or (inside is not None and not inside(float(p[0]), float(p[1]))):
            continue
        for k in range(4):
            if (oid, k) in done:
                continue
            try:
                v = face_view(o, k, cm, dist)
            except ValueError:
                break
            if v is not None:
                out.append(((oid, k), v))
    out.sort(key=lambda t: t[1][3])
    return out
