"""Frontiers of the live occupancy map and geodesic distances from the robot over known free space.

A frontier cell is a known-free cell with an unknown 4-neighbour (Yamauchi 1997);
8-connected frontier cells form clusters; a cluster counts when it is at least
``frontier_min_size`` long and some cell of it (or near it) is reachable from the
robot through traversable known cells (finite costmap weight, not unknown).
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import ndimage


@njit(cache=True, nogil=True)
def _dijkstra(passable, sr, sc, res, max_dist):  # pragma: no cover - jitted
    """8-connected metric distances (m) from (sr, sc) over passable cells; inf elsewhere."""
    H, W = passable.shape
    dist = np.full((H, W), np.inf, np.float32)
    dist[sr, sc] = 0.0
    heap = [(np.float32(0.0), np.int64(sr * W + sc))]
    d8 = np.float32(res * math.sqrt(2.0))
    d4 = np.float32(res)
    while len(heap) > 0:
        d, idx = heapq.heappop(heap)
        r = idx // W
        c = idx - r * W
        if d > dist[r, c] or d > max_dist:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if dr == 0 and dc == 0:
                    continue
                rr = r + dr
                cc = c + dc
                if rr < 0 or rr >= H or cc < 0 or cc >= W or not passable[rr, cc]:
                    continue
                if dr != 0 and dc != 0 and not (passable[r, cc] and passable[rr, c]):
                    continue
                nd = d + (d8 if dr != 0 and dc != 0 else d4)
                if nd < dist[rr, cc]:
                    dist[rr, cc] = nd
                    heapq.heappush(heap, (nd, np.int64(rr * W + cc)))
    return dist


def geodesic(passable: np.ndarray, start: tuple[int, int], resolution: float, max_dist: float = 1e9) -> np.ndarray:
    """Distances (m) from ``start`` (row, col) through ``passable`` cells; the start cell is always passable."""
    p = np.ascontiguousarray(passable, dtype=np.bool_).copy()
    r, c = int(start[0]), int(start[1])
    if not (0 <= r < p.shape[0] and 0 <= c < p.shape[1]):
        raise ValueError(f"start cell {start} is outside the grid {p.shape}")
    p[r, c] = True
    return _dijkstra(p, r, c, float(resolution), float(max_dist))


def reachable(passable: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Cells connected to ``start`` through ``passable`` cells: exactly the finite cells of `geodesic`.

    A diagonal step needs both orthogonal neighbours passable, so 8-connected moves reach
    the same set as 4-connected ones: one component label (~100x cheaper than Dijkstra).
    """
    p = np.asarray(passable, dtype=np.bool_)
    r, c = int(start[0]), int(start[1])
    if not (0 <= r < p.shape[0] and 0 <= c < p.shape[1]):
        raise ValueError(f"start cell {start} is outside the grid {p.shape}")
    p = p.copy()
    p[r, c] = True
    labels, _ = ndimage.label(p)
    return labels == labels[r, c]


def traversable(weights: np.ndarray, unknown: np.ndarray, start: tuple[int, int], free_radius: int = 6) -> np.ndarray:
    """Cells the robot may cross while exploring: finite weight and known, plus a small disc around it."""
    ok = np.isfinite(weights) & ~unknown
    r, c = start
    H, W = ok.shape
    r0, r1, c0, c1 = max(r - free_radius, 0), min(r + free_radius + 1, H), max(c - free_radius, 0), min(c + free_radius + 1, W)
    rr, cc = np.mgrid[r0:r1, c0:c1]
    disc = (rr - r) ** 2 + (cc - c) ** 2 <= free_radius ** 2
    ok[r0:r1, c0:c1] |= disc & (weights[r0:r1, c0:c1] < 1e3)
    return ok


def frontier_mask(free: np.ndarray, unknown: np.ndarray) -> np.ndarray:
    """Known-free cells with at least one unknown 4-neighbour."""
    cross = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool)
    return free & ndimage.binary_dilation(unknown, structure=cross)


@dataclass
class Frontier:
    """One frontier cluster and the cell from which the robot would look past it."""
    cells: np.ndarray        # (N, 2) int rows/cols of the cluster
    centroid: tuple[float, float]  # map x, y (m)
    goal_cell: tuple[int, int]     # reachable cell nearest the centroid
    distance: float          # m, geodesic robot -> goal cell
    size: float              # m, cluster length (cells * resolution)
    interest: float = 0.0    # mean ISOM score (0..1) around the cluster
    gain: float = 0.0        # m², unknown area behind it within ``gain_radius`` (what looking there may reveal)
    room: float = 0.0        # +1 among objects of the room the target names, -1 among another room's, else 0

    def goal_xy(self, resolution: float, origin: tuple[float, float]) -> tuple[float, float]:
        r, c = self.goal_cell
        return origin[0] + (c + 0.5) * resolution, origin[1] + (r + 0.5) * resolution


_CROSS = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool)


def _gain(unknown: np.ndarray, cells: np.ndarray, centre: tuple[int, int], k: int) -> int:
    """Unknown cells in the (2k+1)² window around ``centre`` that connect (4-neighbours, through unknown
    cells only) to the frontier ``cells``: what lies behind the frontier, not behind a wall beside it."""
    H, W = unknown.shape
    ra, rb = max(centre[0] - k, 0), min(centre[0] + k + 1, H)
    ca, cb = max(centre[1] - k, 0), min(centre[1] + k + 1, W)
    sub = unknown[ra:rb, ca:cb]
    labels, n = ndimage.label(sub, structure=_CROSS)
    if n == 0:
        return 0
    inside = (cells[:, 0] >= ra) & (cells[:, 0] < rb) & (cells[:, 1] >= ca) & (cells[:, 1] < cb)
    seeds = np.zeros(sub.shape, bool)
    seeds[cells[inside, 0] - ra, cells[inside, 1] - ca] = True
    touching = np.unique(labels[ndimage.binary_dilation(seeds, structure=_CROSS) & sub])
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    return int(sizes[touching[touching > 0]].sum())


def find_frontiers(free: np.ndarray, unknown: np.ndarray, dist: np.ndarray, resolution: float,
                   origin: tuple[float, float], min_size: float = 0.4, reach_radius: float = 0.6,
                   blocked: list[tuple[float, float]] | None = None, blocked_radius: float = 0.6,
                   gain_radius: float = 1.5) -> list[Frontier]:
    """Frontier clusters with a reachable goal cell, nearest first; ``dist`` is :func:`geodesic` output.
    Each carries its information gain: the unknown area in the (2 gain_radius)² square around its centroid
    that connects to it through unknown cells (a pocket behind furniture is small, a doorway is not)."""
    fm = frontier_mask(free, unknown)
    kg = max(1, int(round(gain_radius / resolution)))
    labels, n = ndimage.label(fm, structure=np.ones((3, 3), bool))
    if n == 0:
        return []
    reach = np.isfinite(dist)
    k = max(1, int(round(reach_radius / resolution)))
    out: list[Frontier] = []
    objs = ndimage.find_objects(labels)
    H, W = free.shape
    for i, sl in enumerate(objs, start=1):
        if sl is None:
            continue
        cells = np.argwhere(labels[sl] == i) + np.array([sl[0].start, sl[1].start])
        size = len(cells) * resolution
        if size < min_size:
            continue
        cr, cc = cells.mean(axis=0)
        r0, r1 = max(sl[0].start - k, 0), min(sl[0].stop + k, H)
        c0, c1 = max(sl[1].start - k, 0), min(sl[1].stop + k, W)
        sub = reach[r0:r1, c0:c1]
        if not sub.any():
            continue
        # reachable cells within reach_radius of some cluster cell
        near = ndimage.binary_dilation(labels[r0:r1, c0:c1] == i, iterations=k) & sub
        if not near.any():
            continue
        cand = np.argwhere(near) + np.array([r0, c0])
        j = int(np.argmin((cand[:, 0] - cr) ** 2 + (cand[:, 1] - cc) ** 2))
        g = (int(cand[j, 0]), int(cand[j, 1]))
        gx, gy = origin[0] + (g[1] + 0.5) * resolution, origin[1] + (g[0] + 0.5) * resolution
        if blocked and any(math.hypot(gx - bx, gy - by) < blocked_radius for bx, by in blocked):
            continue
        gain = _gain(unknown, cells, (int(round(cr)), int(round(cc))), kg) * resolution ** 2
        out.append(Frontier(cells, (origin[0] + (cc + 0.5) * resolution, origin[1] + (cr + 0.5) * resolution),
                            g, float(dist[g]), size, gain=gain))
    out.sort(key=lambda f: f.distance)
    return out
