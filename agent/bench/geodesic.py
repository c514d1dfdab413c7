"""Geodesic distances on the ground-truth free-space grid (robot footprint inflated)."""
from __future__ import annotations

import math

import numba
import numpy as np
from scipy import ndimage

SQRT2 = math.sqrt(2.0)


@numba.njit(cache=True)
def _push(hd: np.ndarray, hi: np.ndarray, n: int, d: float, idx: int):  # pragma: no cover - jitted
    """Push (d, idx) on a binary min-heap held in parallel arrays; grows them when full."""
    if n >= hd.shape[0]:
        hd2 = np.empty(2 * hd.shape[0]); hi2 = np.empty(2 * hd.shape[0], np.int64)
        hd2[:n] = hd[:n]; hi2[:n] = hi[:n]; hd = hd2; hi = hi2
    i = n
    while i > 0:
        p = (i - 1) >> 1
        if hd[p] <= d:
            break
        hd[i] = hd[p]; hi[i] = hi[p]; i = p
    hd[i] = d; hi[i] = idx
    return hd, hi, n + 1


@numba.njit(cache=True)
def _dijkstra(free: np.ndarray, sources: np.ndarray) -> np.ndarray:  # pragma: no cover - jitted
    h, w = free.shape
    dist = np.full((h, w), np.inf)
    # binary heap of (d, idx) in two parallel arrays
    hd = np.empty(1 << 16)
    hi = np.empty(1 << 16, np.int64)
    n = 0
    for k in range(sources.shape[0]):
        r, c = sources[k, 0], sources[k, 1]
        if free[r, c]:
            dist[r, c] = 0.0
            hd, hi, n = _push(hd, hi, n, 0.0, r * w + c)
    dr = np.array([-1, 1, 0, 0, -1, -1, 1, 1])
    dc = np.array([0, 0, -1, 1, -1, 1, -1, 1])
    cost = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
    while n > 0:
        d = hd[0]; idx = hi[0]
        n -= 1
        ld = hd[n]; li = hi[n]
        i = 0
        while True:
            l = 2 * i + 1
            if l >= n:
                break
            rr = l + 1
            m = l if (rr >= n or hd[l] <= hd[rr]) else rr
            if hd[m] >= ld:
                break
            hd[i] = hd[m]; hi[i] = hi[m]; i = m
        if n > 0:
            hd[i] = ld; hi[i] = li
        r = idx // w; c = idx % w
        if d > dist[r, c]:
            continue
        for k in range(8):
            nr = r + dr[k]; nc = c + dc[k]
            if nr < 0 or nc < 0 or nr >= h or nc >= w or not free[nr, nc]:
                continue
            if k >= 4 and (not free[r, nc] or not free[nr, c]):
                continue  # no corner cutting
            nd = d + cost[k]
            if nd < dist[nr, nc]:
                dist[nr, nc] = nd
                hd, hi, n = _push(hd, hi, n, nd, nr * w + nc)
    return dist


class GeodesicMap:
    """Free space of a scene for scoring: inflated occupancy, reachability, distance fields."""

    def __init__(self, occupied: np.ndarray, origin: tuple[float, float], res: float, robot_radius: float = 0.105,
                 walls: np.ndarray | None = None):
        """``walls``: the cells of walls and door jambs alone (no furniture); given, a goal's nearest cells are
        measured from the object around walls, never through one (see :meth:`goal_point`)."""
        self.res = res
        self.walls = walls
        self.origin = (float(origin[0]), float(origin[1]))
        r_cells = robot_radius / res
        dist_to_obst = ndimage.distance_transform_edt(~occupied)
        self.free = dist_to_obst > r_cells
        self.occupied = occupied

    def cell(self, x: float, y: float) -> tuple[int, int]:
        return (int(math.floor((y - self.origin[1]) / self.res)), int(math.floor((x - self.origin[0]) / self.res)))

    def point(self, rc: tuple[int, int]) -> tuple[float, float]:
        return (self.origin[0] + (rc[1] + 0.5) * self.res, self.origin[1] + (rc[0] + 0.5) * self.res)

    def nearest_free(self, x: float, y: float) -> tuple[int, int]:
        """The free cell nearest to (x, y) (the robot may stand a bit inside the inflation)."""
        r, c = self.cell(x, y)
        h, w = self.free.shape
        r, c = min(max(r, 0), h - 1), min(max(c, 0), w - 1)
        if self.free[r, c]:
            return (r, c)
        _, (ir, ic) = ndimage.distance_transform_edt(~self.free, return_indices=True)
        return (int(ir[r, c]), int(ic[r, c]))

    def distance_field(self, sources: list[tuple[int, int]]) -> np.ndarray:
        """Geodesic distance in metres from the source cells to every cell (inf unreachable)."""
        src = np.array(sources, dtype=np.int64).reshape(-1, 2)
        return _dijkstra(self.free, src) * self.res

    def goal_point(self, footprint: np.ndarray, reachable_from: tuple[int, int]) -> list[tuple[int, int]] | None:
        """The reachable cells nearest (Euclidean) to an object's footprint mask (H, W bool).

        Every side of a free-standing object is equally near, so this is a set: the
        cells within one cell of the minimum distance. NE is measured to the set. With
        ``walls``, the distance from the footprint goes around walls (furniture does not
        block it: a box on a cabinet is reached beside the cabinet): a box on a cabinet
        against a thin wall is not "nearest" from the room behind that wall.
        """
        reach = np.isfinite(self.distance_field([reachable_from]))
        if not reach.any():
            return None
        if self.walls is not None and self.walls.shape == footprint.shape:
            src = np.argwhere(footprint & ~self.walls).astype(np.int64)
            d_fp = _dijkstra(~self.walls, src) if len(src) else ndimage.distance_transform_edt(~footprint)
        else:
            d_fp = ndimage.distance_transform_edt(~footprint)
        d_fp = np.where(reach, d_fp, np.inf)
        dmin = float(d_fp.min())
        cells = np.argwhere(d_fp <= dmin + 1.0)
        return [(int(r), int(c)) for r, c in cells]

    def footprint_mask(self, position: list[float], size: list[float], yaw: float = 0.0) -> np.ndarray:
        """Cells covered by an object's yawed rectangular footprint."""
        h, w = self.free.shape
        ys = self.origin[1] + (np.arange(h) + 0.5) * self.res
        xs = self.origin[0] + (np.arange(w) + 0.5) * self.res
        X, Y = np.meshgrid(xs, ys)
        c, s = math.cos(-yaw), math.sin(-yaw)
        dx, dy = X - position[0], Y - position[1]
        lx, ly = c * dx - s * dy, s * dx + c * dy
        m = (np.abs(lx) <= size[0] / 2 + 1e-9) & (np.abs(ly) <= size[1] / 2 + 1e-9)
        if not m.any():  # tiny object: mark its centre cell
            r, cc = self.cell(position[0], position[1])
            m[min(max(r, 0), h - 1), min(max(cc, 0), w - 1)] = True
        return m
