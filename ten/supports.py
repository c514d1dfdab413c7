"""Viewing poses for support surfaces (tables, desks, benches, shelves): small things stand on them.

How far from a side to stand follows from the camera the TEN knows at run time (:class:`ten.camera.CameraMount`
from TF and camera_info), never from a constant. A top below the lens (a 0.75 m table under a 1.0 m camera)
is seen whole from anywhere its near edge is inside the picture, so the pose is as near as lets the side fit
the view's width; a top above the lens (a shelf, or any table under a low camera) needs the sight line over
the near edge to clear a small thing a few dozen cm in, and the thing's top to be under the picture's top
edge. Beyond ``max_view`` a small thing is fewer than ``SMALL_PX`` pixels. A side with no distance meeting
all of these is not worth a visit (with a 1.0 m camera pitched 15 deg: the top of a 1.8 m shelf). A search
for a small thing looks at each side of each remembered support once, from that distance (reachable on the
known map, clear line of sight); a side the camera already faced from within the range in passing counts.
"""
from __future__ import annotations

import math

import numpy as np

from agent.core.geometry import wrap
from ten.camera import CameraMount
from ten.costmap import Costmap
from ten.goals import footprint
from ten.relevance import canonical

SUPPORTS = frozenset({"table", "desk", "bench", "counter", "shelf", "bookshelf", "cabinet", "cart", "nightstand",
                      "dresser", "workbench", "sideboard", "coffee table", "tv stand", "stool"})
SMALL_THINGS = frozenset({"cup", "book", "laptop", "bottle", "keys", "phone", "remote", "plate", "bowl", "glass",
                          "vase", "pen", "tablet", "wallet", "can", "mouse", "keyboard", "clock", "camera"})
MIN_VIEW = 0.8        # m from the side: room to stand in front of it (footprint + inflation + a turn)
ITEM_TALL = 0.15      # m, the tallest small thing whose top must still be in the picture
ITEM_LOW, ITEM_IN = 0.05, 0.25  # m, a low thing (a book) this far in from the edge must show over it
EDGE_MARGIN = math.radians(3.0)  # rad kept inside the image edges
VIEW_SLACK = 0.1      # m, a robot this far off the range (its goal tolerance) still faces the side from it
SMALL_FACE, SMALL_PX = 0.007, 40  # m^2 a cup shows (7 x 10 cm); px it should still cover at the farthest view


def wants_supports(target: dict) -> bool:
    """A small thing that usually stands on furniture: worth looking for on tables, desks and shelves. (Not
    a box: as often on the floor, and support views then only cost time -- gen:101 'the blue box' took
    ~100 s of 300 looking at shelves and desks.)"""
    return canonical(target.get("category")) in SMALL_THINGS


def is_support(obj: dict) -> bool:
    return canonical(obj.get("label") or obj.get("category")) in SUPPORTS and not obj.get("stale")


def support_top(obj: dict) -> float:
    """m, height of the support's top (its box's top; 0.75 m when the size is not known)."""
    pos, size = obj.get("position") or [0, 0, 0], obj.get("size") or [0, 0, 0]
    return float(pos[2]) + float(size[2]) / 2 if len(pos) > 2 and len(size) > 2 else 0.75


def max_view(cam: CameraMount) -> float:
    """m beyond which a cup-sized thing covers fewer than ``SMALL_PX`` pixels."""
    return cam.f * math.sqrt(SMALL_FACE / SMALL_PX)


def view_range(obj: dict, cam: CameraMount) -> tuple[float, float] | None:
    """(nearest, farthest) m from a side of the support that show its top and what stands on it, or None
    when no distance does (the top too far above or below the picture)."""
    top, lo, hi = support_top(obj), MIN_VIEW, max_view(cam)
    if top < cam.z:  # the near edge of the top must be above the bottom image edge
        a = cam.bottom_depression - EDGE_MARGIN
        if a <= 0:
            return None
        lo = max(lo, (cam.z - top) / math.tan(a))
    else:  # looking up at the top: a low thing a little way in shows over the near edge only from afar
        lo = max(lo, (top - cam.z) * ITEM_IN / ITEM_LOW)
    if top + ITEM_TALL > cam.z:  # the top of a tall thing on it must be under the top image edge
        a = cam.top_elevation - EDGE_MARGIN
        if a <= 0:
            return None
        lo = max(lo, (top + ITEM_TALL - cam.z) / math.tan(a))
    return (lo, hi) if lo <= hi else None


def view_distance(obj: dict, cam: CameraMount, side: float = 0.0) -> float | None:
    """m from the support's edge to look from: the nearest distance in :func:`view_range` (most pixels) at
    which a side ``side`` m long fits the view's width; None when the top cannot be seen."""
    rng = view_range(obj, cam)
    if rng is None:
        return None
    fit = (side / 2.0) / math.tan(max(cam.half_h - EDGE_MARGIN, 0.1))
    return float(min(rng[1], max(rng[0], fit)))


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


def side_length(obj: dict, k: int) -> float:
    """m, length of side ``k`` of :func:`faces` (sides 0, 1 are across the x half-size, 2, 3 across y)."""
    _, half, _ = footprint(obj)
    return float(2.0 * (half[1] if k < 2 else half[0]))


def face_view(obj: dict, k: int, cm: Costmap, dist: np.ndarray,
              cam: CameraMount) -> tuple[float, float, float, float] | None:
    """(x, y, yaw, geodesic m) of a pose in front of side ``k``, facing it: ``view_distance`` away, else
    nearer or farther within :func:`view_range` (small rooms, clutter), reachable on the known map with a
    clear line of sight to the side; None when none is, or the top cannot be seen."""
    f, n = faces(obj)[k]
    d0, rng = view_distance(obj, cam, side_length(obj, k)), view_range(obj, cam)
    if d0 is None or rng is None:
        return None
    for d in dict.fromkeys((d0, max(rng[0], 0.75 * d0), rng[0], min(rng[1], 1.25 * d0))):
        p = f + n * d
        r, col = cm.world_to_cell(p[0], p[1])
        if not cm.inside(r, col) or not np.isfinite(dist[r, col]) or not np.isfinite(cm.weights[r, col]):
            continue
        if not _clear(cm, p, f):
            continue
        return float(p[0]), float(p[1]), math.atan2(-n[1], -n[0]), float(dist[r, col])
    return None


def seen_sides(objects: dict[str, dict], pose, done: set, cam: CameraMount | None) -> list[tuple[str, int]]:
    """Sides of supports the camera is looking at from within their :func:`view_range` now (not yet in
    ``done``): in front of the side, within 25 degrees of the heading (the map's line of sight is not
    checked); none while the camera is not known."""
    out: list[tuple[str, int]] = []
    if cam is None:
        return out
    x, y, yaw = pose
    for oid, o in objects.items():
        if not isinstance(o, dict) or not is_support(o):
            continue
        try:
            fs = faces(o)
        except ValueError:
            continue
        rng = view_range(o, cam)
        if rng is None:
            continue
        for k, (f, n) in enumerate(fs):
            if (oid, k) in done:
                continue
            rel = np.array([x, y]) - f
            ahead = float(rel @ n)
            side = abs(float(rel @ np.array([-n[1], n[0]])))
            if not (rng[0] - VIEW_SLACK <= ahead <= rng[1] + VIEW_SLACK) or side > 0.6 * ahead:
                continue
            bearing = math.atan2(f[1] - y, f[0] - x)
            if abs(wrap(bearing - yaw)) <= math.radians(25.0):  # the same float operations as the inline form
                out.append((oid, k))
    return out


def support_goals(objects: dict[str, dict], cm: Costmap, dist: np.ndarray, done: set, cam: CameraMount | None,
                  inside=None) -> list[tuple[tuple[str, int], tuple[float, float, float, float]]]:
    """((object id, side), view) for each side of a support not looked at yet (and, with ``inside(x, y)``,
    standing in that area), nearest first; none while the camera is not known."""
    out: list = []
    if cam is None:
        return out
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
                v = face_view(o, k, cm, dist, cam)
            except ValueError:
                break
            if v is not None:
                out.append(((oid, k), v))
    out.sort(key=lambda t: t[1][3])
    return out
