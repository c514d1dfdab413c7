"""A spot on a stated side of an object ("go hide behind the sofa", "park in front of the tv") as a point goal.

Sides are as the robot sees them now: behind = the far side, in front of = the near side, left/right of = to
its left/right across the line of sight. The spot is ``clearance`` metres beyond the object's footprint along
that side, and must be free of remembered floor objects, inside the anchor's room and off occupied map cells.
"""
from __future__ import annotations

import math

import numpy as np

from agent.llm import spatial
from agent.llm.rooms import FloorPlan

SIDES = ("behind", "in_front_of", "left_of", "right_of")


def side_point(anchor: dict, side: str, pose: tuple[float, float, float], objects: list[dict],
               plan: FloorPlan | None = None, grid=None, clearance: float = 0.45) -> tuple[float, float, float] | None:
    """(x, y, yaw facing the anchor) of a free spot on ``side`` of ``anchor``, or None when there is none."""
    ax, ay = spatial.xy(anchor)
    dx, dy = ax - pose[0], ay - pose[1]
    n = math.hypot(dx, dy)
    if n < 1e-6:
        dx, dy, n = math.cos(pose[2]), math.sin(pose[2]), 1.0
    ux, uy = dx / n, dy / n  # robot -> anchor
    direction = {"behind": (ux, uy), "in_front_of": (-ux, -uy), "left_of": (-uy, ux), "right_of": (uy, -ux)}[side]
    room = plan.of(anchor) if plan else None
    s = anchor.get("size") or [0.4, 0.4, 0.4]
    for extra in (0.0, 0.2, 0.4):
        # how far the footprint reaches along the direction (box along its own axes)
        lx, ly = spatial.local({**anchor, "position": [0, 0, 0]}, *direction)
        reach = abs(lx) * float(s[0]) / 2 + abs(ly) * float(s[1]) / 2
        d = reach + clearance + extra
        px, py = ax + direction[0] * d, ay + direction[1] * d
        if room is not None and not room.contains(px, py):
            continue
        probe = {"position": [px, py, 0.2], "size": [0.4, 0.4, 0.4]}
        if any(spatial.gap(probe, o) < 0.05 for o in objects if o is not anchor and _floor(o)):
            continue
        if grid is not None and _occupied(grid, px, py, 0.25):
            continue
        return px, py, math.atan2(ay - py, ax - px)
    return None


def _floor(o: dict) -> bool:
    p, s = o.get("position") or [0, 0, 0], o.get("size") or [0.4, 0.4, 0.4]
    return len(p) < 3 or float(p[2]) - float(s[2]) / 2 < 0.5


def _occupied(grid, x: float, y: float, r: float) -> bool:
    occ, _free, origin, res = grid
    c0, c1 = int((x - r - origin[0]) / res), int((x + r - origin[0]) / res) + 1
    r0, r1 = int((y - r - origin[1]) / res), int((y + r - origin[1]) / res) + 1
    win = occ[max(r0, 0):max(r1, 0), max(c0, 0):max(c1, 0)]
    return bool(np.any(win))
