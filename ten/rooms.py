"""Rooms for search: the floor plan (``/map/rooms``) as grid masks, door entry points and coverage.

A search that names a room ("the plant in the storage room") goes into that room first, through one of
its doors, and covers it before anything else; a room whose interior has no reachable frontier left is
*searched* and is not entered again. Without a named room, rooms whose names say the target usually
is there (``relevance.ROOM_PRIOR``) are covered first, nearest first.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from agent.core.geometry import point_in_polygon
from agent.core.payloads import PayloadError, Room, decode_entries

ENTRY_DEPTH = 0.7  # m past a door's midpoint into the room: where the robot stands to look around it
INNER_MARGIN = 0.25  # m, cells this close to the outline are wall, not room, for coverage


@dataclass
class RoomArea:
    """One room of the plan: outline (map frame, m), doors as wall segments, and whether it was searched."""
    id: str
    name: str
    polygon: np.ndarray                   # (N, 2) m
    doors: list[tuple[tuple[float, float], tuple[float, float]]] = field(default_factory=list)
    searched: bool = False                # covered: no frontier left, most of it seen
    skipped: bool = False                 # given up for now: no door reached and little of it seen
    _mask_key: tuple | None = None
    _mask: np.ndarray | None = None
    _inner_key: tuple | None = None
    _inner: np.ndarray | None = None

    def contains(self, x: float, y: float) -> bool:
        return point_in_polygon(x, y, self.polygon)

    def mask(self, shape: tuple[int, int], resolution: float, origin: tuple[float, float]) -> np.ndarray:
        """Bool grid of the cells whose centres are inside the outline (cached per grid geometry)."""
        key = (shape, float(resolution), float(origin[0]), float(origin[1]))
        if self._mask_key != key:
            H, W = shape
            xs = origin[0] + (np.arange(W) + 0.5) * resolution
            ys = origin[1] + (np.arange(H) + 0.5) * resolution
            X, Y = np.meshgrid(xs, ys)
            inside = np.zeros(shape, bool)
            p = self.polygon
            j = len(p) - 1
            for i in range(len(p)):  # even-odd rule, vectorised over the grid
                xi, yi, xj, yj = p[i, 0], p[i, 1], p[j, 0], p[j, 1]
                if yi != yj:
                    cross = ((yi > Y) != (yj > Y)) & (X < (xj - xi) * (Y - yi) / (yj - yi) + xi)
                    inside ^= cross
                j = i
            self._mask_key, self._mask = key, inside
        return self._mask

    def inner(self, shape, resolution, origin) -> np.ndarray:
        """The mask without a band of ``INNER_MARGIN`` along the outline (the walls themselves; cached)."""
        key = (tuple(shape), float(resolution), float(origin[0]), float(origin[1]))
        if self._inner_key != key:
            k = max(1, int(round(INNER_MARGIN / resolution)))
            self._inner_key = key
            self._inner = ndimage.binary_erosion(self.mask(shape, resolution, origin), iterations=k)
        return self._inner

    def centre(self) -> tuple[float, float]:
        return float(self.polygon[:, 0].mean()), float(self.polygon[:, 1].mean())

    def entry_points(self, depth: float = ENTRY_DEPTH) -> list[tuple[float, float, float]]:
        """(x, y, yaw) ``depth`` m inside each door, facing into the room; the centre of the outline when it
        has none."""
        out = [p for p in (self.door_entry(i, depth) for i in range(len(self.doors))) if p is not None]
        if not out:
            cx, cy = self.centre()
            out.append((cx, cy, 0.0))
        return out

    def door_entry(self, i: int, depth: float = ENTRY_DEPTH) -> tuple[float, float, float] | None:
        """(x, y, yaw) ``depth`` m inside door ``i``, facing into the room; None when that point is not in
        the room (a 1.5 m hallway has no point 1.8 m past its door)."""
        (ax, ay), (bx, by) = self.doors[i]
        mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
        L = math.hypot(bx - ax, by - ay)
        if L < 1e-6:
            return None
        nx, ny = -(by - ay) / L, (bx - ax) / L
        for s in (1.0, -1.0):
            px, py = mx + s * depth * nx, my + s * depth * ny
            if self.contains(px, py):
                return px, py, math.atan2(s * ny, s * nx)
        return None

    def unknown_share(self, unknown: np.ndarray, resolution: float, origin) -> float:
        """Share (0..1) of the room's inner cells never seen."""
        inner = self.inner(unknown.shape, resolution, origin)
        n = int(inner.sum())
        return float((unknown & inner).sum()) / n if n else 0.0

    def unseen(self, unknown: np.ndarray, free: np.ndarray, seen: np.ndarray | None, resolution: float,
               origin) -> tuple[float, float]:
        """(m², share) of the room's inner floor no camera frame has covered: unknown to the lidar, or free
        but never in a frame (``seen``: the camera's coverage; None = nothing seen yet). Known obstacles
        are not floor and do not count."""
        inner = self.inner(unknown.shape, resolution, origin)
        floor = inner & (unknown | free)
        n = int(floor.sum())
        if not n:
            return 0.0, 0.0
        hidden = floor & unknown if seen is None or seen.shape != unknown.shape else floor & (unknown | ~seen)
        k = int(hidden.sum())
        return k * resolution ** 2, k / n


def _seg(s) -> tuple[tuple[float, float], tuple[float, float]] | None:
    try:
        (ax, ay), (bx, by) = s
        vals = [float(ax), float(ay), float(bx), float(by)]
    except (TypeError, ValueError):
        return None
    return ((vals[0], vals[1]), (vals[2], vals[3])) if all(math.isfinite(v) for v in vals) else None


def parse_plan(data: str | list) -> list[RoomArea]:
    """Rooms of a ``/map/rooms`` document, checked one entry at a time against ``payloads.Room``;
    malformed entries are skipped (one bad room must not cost the floor plan)."""
    try:
        good, _ = decode_entries(Room, data)
    except PayloadError:
        return []
    return [a for a in map(room_from_doc, good) if a is not None]


def room_from_doc(e: object) -> RoomArea | None:
    """A RoomArea from one plan entry or a directive's ``room`` ({name, id, polygon, doors?}); None if malformed."""
    if not isinstance(e, dict):
        return None
    try:
        poly = np.asarray(e.get("polygon"), dtype=float)
    except (TypeError, ValueError):
        return None
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.isfinite(poly).all():
        return None
    doors = [d for d in (_seg((x or {}).get("segment")) if isinstance(x, dict) else None
                         for x in e.get("doors") or []) if d is not None]
    name = str(e.get("name") or e.get("id") or "")
    return RoomArea(str(e.get("id") or name), name, poly, doors)


def room_words(r: RoomArea) -> str:
    """The words of a room's id and name ("storage_room_2" -> "storage room 2")."""
    return " ".join(sorted(set(f"{r.id} {r.name}".replace("_", " ").lower().split())))


def likely_rooms(plan: list[RoomArea], words: tuple[str, ...], xy: tuple[float, float]) -> list[RoomArea]:
    """Rooms whose names contain one of ``words`` (where the target usually is), nearest centre first."""
    hits = [r for r in plan if any(w in room_words(r) for w in words)]
    return sorted(hits, key=lambda r: math.hypot(r.centre()[0] - xy[0], r.centre()[1] - xy[1]))
