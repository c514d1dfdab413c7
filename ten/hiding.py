"""Where in a room the target could still be hiding: floor the camera has not covered that is wide
enough to hold it.

A thing the camera has never seen must lie wholly in cells no frame has covered, so its centre lies in
that hidden floor eroded by the thing's half-width: a 10 cm gap behind a sofa cannot hide a chair, and
chasing the frontier that leads into it costs the search ~10 s a pocket (nav-apartment-medium-04 spent
46 s covering the last 18 % of a living room's floor for a chair). Obstacle cells the lidar found next
to floor the camera covered count as seen (their face was in the picture); the footprints of solid
furniture the robot has recognised are not floor. Legged supports (tables, desks, benches) keep their
footprint: things stand under them. Half-widths are typical real-object sizes (catalogue dimensions of
home and office furniture), never the bench scenes' sizes; an unknown category gets ``DEFAULT_HALF``,
so a search for it behaves as before.
"""
from __future__ import annotations

import numpy as np
from scipy import ndimage

from ten.occluders import footprint_cells
from ten.relevance import canonical

DEFAULT_HALF = 0.05  # m, an unknown thing may be as small as a cup
# m, about half the smallest horizontal side of the category's typical real object, rounded down
# (a dining chair's seat is ~0.42-0.50 m wide: 0.18; a 2-seat sofa ~0.8 m deep: 0.3)
HALF_WIDTH = {
    "chair": 0.18, "armchair": 0.3, "sofa": 0.3, "bed": 0.4, "table": 0.2, "desk": 0.2, "bench": 0.12,
    "cabinet": 0.15, "dresser": 0.18, "wardrobe": 0.2, "shelf": 0.1, "bookshelf": 0.1, "fridge": 0.25,
    "stove": 0.22, "oven": 0.22, "dishwasher": 0.22, "washing machine": 0.22, "toilet": 0.16, "sink": 0.15,
    "bathtub": 0.3, "nightstand": 0.15, "stool": 0.12, "ottoman": 0.18, "piano": 0.25, "printer": 0.15,
    "plant": 0.1, "trash can": 0.1, "bin": 0.1, "lamp": 0.1, "suitcase": 0.08, "box": 0.08, "tv": 0.04,
    "monitor": 0.04, "laptop": 0.1, "whiteboard": 0.03, "counter": 0.2, "sideboard": 0.18,
}
LEGGED = frozenset({"table", "desk", "bench", "counter", "workbench", "coffee table", "stool", "chair"})
SEEN_FACE = 2  # cells: an obstacle this near floor the camera covered had its face in the picture


def half_width(category: str | None) -> float:
    """m, the half-width a hidden ``category`` thing needs (``DEFAULT_HALF`` when unknown)."""
    return HALF_WIDTH.get(canonical(category), DEFAULT_HALF)


def _footprints(objects: dict[str, dict], shape, resolution: float, origin) -> np.ndarray:
    """Cells under the footprints of remembered solid (not legged) furniture."""
    out = np.zeros(shape, bool)
    for o in objects.values():
        if not isinstance(o, dict) or canonical(o.get("label") or o.get("category")) in LEGGED:
            continue
        cells = footprint_cells(o, shape, resolution, origin)
        if cells is not None:
            rs, cs, inside = cells
            out[rs, cs] |= inside
    return out


def hiding_places(room: np.ndarray, unknown: np.ndarray, free: np.ndarray, seen: np.ndarray | None,
                  objects: dict[str, dict], category: str | None, resolution: float, origin) -> np.ndarray:
    """Cells of ``room`` (the outline's mask, wall band included: a chair stands against the wall) where
    the centre of an unseen ``category`` thing could be."""
    out = np.zeros(room.shape, bool)
    rows, cols = np.nonzero(room.any(axis=1))[0], np.nonzero(room.any(axis=0))[0]
    if not len(rows):
        return out
    m = SEEN_FACE + 1  # the room's bounding box and a margin: ~25x fewer cells than the map (39 -> ~2 ms)
    win = (slice(max(0, rows[0] - m), rows[-1] + m + 1), slice(max(0, cols[0] - m), cols[-1] + m + 1))
    o = (origin[0] + win[1].start * resolution, origin[1] + win[0].start * resolution)
    free_w = free[win]
    covered = free_w & seen[win] if seen is not None and seen.shape == free.shape else np.zeros_like(free_w)
    occupied = ~(unknown[win] | free_w)
    faces = occupied & ndimage.binary_dilation(covered, iterations=SEEN_FACE)
    hidden = room[win] & ~covered & ~faces & ~_footprints(objects, covered.shape, resolution, o)
    k = int(half_width(category) / resolution)  # cells of the half-width; one less is eroded (a thing
    if k > 1:                                   # partly in view may go undetected)
        hidden = ndimage.binary_erosion(hidden, structure=np.ones((3, 3), bool), iterations=k - 1)
    out[win] = hidden
    return out
