"""Walls the floor plan implies: room outlines less their doors, as a grid mask for the costmap.

The planner crosses never-seen cells optimistically (``unknown_cost``), so before the lidar has seen a
wall, a plan to the room behind it runs straight through it; the robot then finds the wall, replans,
and may spend its recoveries there (office-hard-16 lost 211 s that way). Where the plan says a room's
outline is (and no door opens it), an unknown cell costs ``plan_wall_cost`` more. Only unknown cells:
what the lidar has seen -- free in a doorway the plan forgot, occupied where the wall is -- decides.
"""
from __future__ import annotations

import numpy as np

WALL_HALF = 0.12   # m either side of an outline edge that counts as its wall (walls ~0.1 m, plan rounding)
DOOR_CLEAR = 0.20  # m around a door's segment that stays open (plan rounding at its ends)


def _near_segments(segs: list[tuple[tuple[float, float], tuple[float, float]]], radius: float,
                   shape: tuple[int, int], resolution: float, origin: tuple[float, float]) -> np.ndarray:
    """Cells whose centres lie within ``radius`` m of one of the segments (each done in its bounding box)."""
    H, W = shape
    out = np.zeros(shape, bool)
    for (ax, ay), (bx, by) in segs:
        c0 = max(int(np.floor((min(ax, bx) - radius - origin[0]) / resolution)), 0)
        c1 = min(int(np.ceil((max(ax, bx) + radius - origin[0]) / resolution)) + 1, W)
        r0 = max(int(np.floor((min(ay, by) - radius - origin[1]) / resolution)), 0)
        r1 = min(int(np.ceil((max(ay, by) + radius - origin[1]) / resolution)) + 1, H)
        if r0 >= r1 or c0 >= c1:
            continue
        xs = origin[0] + (np.arange(c0, c1) + 0.5) * resolution
        ys = origin[1] + (np.arange(r0, r1) + 0.5) * resolution
        X, Y = np.meshgrid(xs, ys)
        dx, dy = bx - ax, by - ay
        L2 = dx * dx + dy * dy
        t = np.clip(((X - ax) * dx + (Y - ay) * dy) / L2, 0.0, 1.0) if L2 > 0 else np.zeros_like(X)
        d = np.hypot(X - (ax + t * dx), Y - (ay + t * dy))
        out[r0:r1, c0:c1] |= d <= radius
    return out


def plan_wall_mask(rooms: list, shape: tuple[int, int], resolution: float, origin: tuple[float, float]) -> np.ndarray:
    """Cells of the plan's room outlines (``ten.rooms.RoomArea``: polygon, doors) away from every door."""
    edges, doors = [], []
    for r in rooms:
        p = np.asarray(r.polygon, float)
        edges += [((float(p[i, 0]), float(p[i, 1])), (float(p[(i + 1) % len(p), 0]), float(p[(i + 1) % len(p), 1])))
                  for i in range(len(p))]
        doors += list(r.doors)
    walls = _near_segments(edges, WALL_HALF, shape, resolution, origin)
    if doors:
        walls &= ~_near_segments(doors, DOOR_CLEAR, shape, resolution, origin)
    return walls
