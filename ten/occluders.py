"""Furniture the camera cannot see through, as grids the ISOM's line-of-sight test reads.

The lidar map knows only what stands at the scan's height: a table is four legs, so the floor behind it
looked visible to a 2-D ray test although the table top hides it from a 1.0 m camera, and a search
counted the kitchen as covered with a chair right behind the table never in a frame
(nav-apartment-hard-09). Remembered objects' 3-D boxes fix that: a solid box (a sofa, a cabinet, a
fridge) blocks every sight line that passes its footprint below its top; a legged top (a table, a desk)
only the lines that cross its slab, so the floor under a table is still seen from where the camera looks
between the legs and the top.
"""
from __future__ import annotations

import math

import numpy as np

from ten.relevance import canonical

LEGGED_TOPS = frozenset({"table", "desk", "bench", "workbench", "coffee table", "dining table", "side table",
                         "stool", "nightstand"})
SEE_THROUGH = frozenset({"chair", "armchair", "plant", "lamp", "door", "window", "person", "tv", "monitor",
                         "whiteboard", "picture", "mirror"})  # porous, thin or on a wall: not occluders
SLAB = 0.06        # m, a legged top's thickness as an occluder
MIN_HEIGHT = 0.25  # m, lower things hide nothing a search looks for behind them
MIN_SIDE = 0.3     # m, narrower things hide little and are not worth a grid pass
KEY_STEP = 0.05    # m, box changes smaller than this (a cell) keep the grids


def top_of(obj: dict) -> float | None:
    """m, the top of an object's box (its position is the box centre, or its base when below half its size)."""
    try:
        z, sz = float(obj["position"][2]), float(obj["size"][2])
    except (KeyError, TypeError, ValueError, IndexError):
        return None
    if not (math.isfinite(z) and math.isfinite(sz)) or sz <= 0:
        return None
    return max(z + sz / 2.0, sz)


def footprint_cells(obj: dict, shape, resolution: float, origin) -> tuple[slice, slice, np.ndarray] | None:
    """(rows, cols, mask) of the cells under an object's yawed footprint, or None when it has no usable one."""
    try:
        cx, cy = float(obj["position"][0]), float(obj["position"][1])
        hx, hy = float(obj["size"][0]) / 2.0, float(obj["size"][1]) / 2.0
        yaw = float(obj.get("yaw") or 0.0)
    except (KeyError, TypeError, ValueError, IndexError):
        return None
    if not all(math.isfinite(v) for v in (cx, cy, hx, hy, yaw)) or hx <= 0 or hy <= 0:
        return None
    H, W = shape
    rad = math.hypot(hx, hy)
    c0, c1 = max(0, int((cx - rad - origin[0]) / resolution)), min(W, int((cx + rad - origin[0]) / resolution) + 1)
    r0, r1 = max(0, int((cy - rad - origin[1]) / resolution)), min(H, int((cy + rad - origin[1]) / resolution) + 1)
    if c0 >= c1 or r0 >= r1:
        return None
    X, Y = np.meshgrid(origin[0] + (np.arange(c0, c1) + 0.5) * resolution - cx,
                       origin[1] + (np.arange(r0, r1) + 0.5) * resolution - cy)
    ca, sa = math.cos(yaw), math.sin(yaw)
    inside = (np.abs(ca * X + sa * Y) <= hx) & (np.abs(-sa * X + ca * Y) <= hy)
    return slice(r0, r1), slice(c0, c1), inside


def is_legged(obj: dict) -> bool:
    return canonical(obj.get("label") or obj.get("category")) in LEGGED_TOPS


class Occluders:
    """Top heights (m, 0 = nothing) and solidity of remembered furniture per map cell, rebuilt only when
    the furniture the robot remembers changes."""

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.tops: np.ndarray | None = None
        self.solid: np.ndarray | None = None

    def update(self, objects: dict[str, dict], shape, resolution: float, origin) -> "Occluders":
        """Rebuild the grids for ``objects`` (memory dicts with position, size, yaw, label) if they changed."""
        items = []
        for o in objects.values():
            if not isinstance(o, dict) or canonical(o.get("label") or o.get("category")) in SEE_THROUGH:
                continue
            top = top_of(o)
            try:
                side = min(float(o["size"][0]), float(o["size"][1]))
            except (KeyError, TypeError, ValueError, IndexError):
                continue
            if top is None or top < MIN_HEIGHT or not math.isfinite(side) or side < MIN_SIDE:
                continue
            try:
                box = [float(v) for v in o["position"][:2]] + [float(o.get("yaw") or 0.0)]
            except (KeyError, TypeError, ValueError):
                continue
            if len(box) < 3 or not all(math.isfinite(v) for v in box):
                continue
            q = KEY_STEP  # an estimate refined by less than a cell does not rebuild the grids (22 ms each,
            items.append((str(o.get("id")),  # 40 objects on a 20 m x 25 m map: at 3 Hz that was 7 % of a core)
                          tuple(round(float(v) / q) for v in o["position"][:2]),
                          tuple(round(float(v) / q) for v in o["size"][:3]), round(float(o.get("yaw") or 0.0) / 0.05),
                          round(top / q), is_legged(o), o["position"][:2], o["size"][:3], o.get("yaw") or 0.0, top))
        key = (tuple(shape), float(resolution), float(origin[0]), float(origin[1]), tuple(sorted(it[:6] for it in items)))
        if key == self.key:
            return self
        self.key = key
        self.tops = np.zeros(shape, np.float32)
        self.solid = np.zeros(shape, bool)
        for *_, legged, pos, size, yaw, top in items:
            cells = footprint_cells({"position": pos, "size": size, "yaw": yaw}, shape, resolution, origin)
            if cells is None:
                continue
            rs, cs, inside = cells
            sub = self.tops[rs, cs]
            higher = inside & (top > sub)
            sub[higher] = top
            if not legged:
                self.solid[rs, cs] |= inside
        return self
