"""2-D ground-truth geometry as oriented rectangles: distances, ray casts, rasterisation.

The robot, the lidar and the ground-truth occupancy grid all use this one model of
the world, so what blocks the base is exactly what the scan sees and the grid marks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _raycast(dx, dy, ox_l, oy_l, c, s, hx, hy, max_range):  # pragma: no cover - jitted
    """Slab test of every ray (unit direction dx, dy) against every rectangle (the origin in its frame
    ox_l, oy_l): (first hit range or inf beyond max_range, its index or -1), in numpy's float order."""
    n, m = dx.shape[0], c.shape[0]
    out_r = np.empty(n)
    out_i = np.empty(n, np.int64)
    eps = 1e-12
    for i in range(n):
        best, bi = np.inf, 0
        for j in range(m):
            dlx = dx[i] * c[j] + dy[i] * s[j]  # ray direction in the rectangle's frame
            dly = -dx[i] * s[j] + dy[i] * c[j]
            if abs(dlx) < eps:
                dlx = eps
            if abs(dly) < eps:
                dly = eps
            t1x, t2x = (-hx[j] - ox_l[j]) / dlx, (hx[j] - ox_l[j]) / dlx
            t1y, t2y = (-hy[j] - oy_l[j]) / dly, (hy[j] - oy_l[j]) / dly
            tmin = max(min(t1x, t2x), min(t1y, t2y))
            tmax = min(max(t1x, t2x), max(t1y, t2y))
            if tmax >= max(tmin, 0.0):
                t = max(tmin, 0.0)
                if t < best:
                    best, bi = t, j
        if best <= max_range:
            out_r[i], out_i[i] = best, bi
        else:
            out_r[i], out_i[i] = np.inf, -1
    return out_r, out_i


@dataclass
class Rect:
    """One oriented rectangle on the floor plan, owned by a wall or object id."""
    owner: str
    cx: float  # m
    cy: float  # m
    hx: float  # m, half length along the rectangle's own x
    hy: float  # m, half width
    yaw: float  # rad

    def corners(self) -> np.ndarray:
        """(4, 2) corners, counter-clockwise."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = np.array([[-self.hx, -self.hy], [self.hx, -self.hy], [self.hx, self.hy], [-self.hx, self.hy]])
        return local @ np.array([[c, s], [-s, c]]) + np.array([self.cx, self.cy])


class Obstacles:
    """A vectorised set of oriented rectangles (the 2-D ground truth)."""

    def __init__(self, rects: list[Rect]):
        self.rects = list(rects)
        self.owners = [r.owner for r in self.rects]
        a = np.array([[r.cx, r.cy, r.hx, r.hy, r.yaw] for r in self.rects], dtype=np.float64).reshape(-1, 5)
        self.cx, self.cy, self.hx, self.hy = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
        self.c, self.s = np.cos(a[:, 4]), np.sin(a[:, 4])
        self.reach = np.hypot(self.hx, self.hy)  # circumscribed radius per rect

    def __len__(self) -> int:
        return len(self.rects)

    def subset(self, idx: np.ndarray) -> "Obstacles":
        """The rectangles where ``idx`` (bool mask) holds; slices the arrays, no re-build (50 calls/s)."""
        ii = np.flatnonzero(idx)
        sub = Obstacles.__new__(Obstacles)
        sub.rects = [self.rects[i] for i in ii]
        sub.owners = [self.owners[i] for i in ii]
        for name in ("cx", "cy", "hx", "hy", "c", "s", "reach"):
            setattr(sub, name, getattr(self, name)[ii])
        return sub

    def near(self, x: float, y: float, radius: float) -> "Obstacles":
        """Rectangles that may come within ``radius`` of (x, y) (a cheap prefilter)."""
        d = np.hypot(self.cx - x, self.cy - y) - self.reach
        return self.subset(d <= radius)

    def _local(self, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        dx = px[..., None] - self.cx
        dy = py[..., None] - self.cy
        return dx * self.c + dy * self.s, -dx * self.s + dy * self.c

    def distances(self, px, py) -> np.ndarray:
        """Distance from each point to each rectangle (0 inside): shape (..., M)."""
        px, py = np.asarray(px, np.float64), np.asarray(py, np.float64)
        lx, ly = self._local(px, py)
        ex = np.maximum(np.abs(lx) - self.hx, 0.0)
        ey = np.maximum(np.abs(ly) - self.hy, 0.0)
        return np.hypot(ex, ey)

    def clearance(self, x: float, y: float) -> tuple[float, str | None]:
        """Distance to the nearest rectangle and its owner (inf, None when empty)."""
        if not self.rects:
            return math.inf, None
        d = self.distances(np.array(x), np.array(y))
        i = int(np.argmin(d))
        return float(d[i]), self.owners[i]

    def raycast(self, ox: float, oy: float, angles: np.ndarray, max_range: float) -> tuple[np.ndarray, np.ndarray]:
        """Range along each world-frame angle to the first rectangle (inf if none within max_range).

        Returns (ranges float64 (N,), hit index into ``rects`` or -1).
        """
        angles = np.asarray(angles, np.float64)
        n = angles.shape[0]
        if not self.rects:
            return np.full(n, np.inf), np.full(n, -1)
        ox_l, oy_l = self._local(np.array(ox), np.array(oy))  # (M,)
        return _raycast(np.cos(angles), np.sin(angles), ox_l, oy_l, self.c, self.s, self.hx, self.hy,
                        float(max_range))

    def rasterize(self, origin: tuple[float, float], shape: tuple[int, int], res: float,
                  inflate: float = 0.0) -> np.ndarray:
        """Bool grid (rows = y) marking cells whose centre lies within ``inflate`` of a rectangle."""
        h, w = shape
        grid = np.zeros((h, w), dtype=bool)
        ox, oy = origin
        for r in self.rects:
            reach = math.hypot(r.hx, r.hy) + inflate
            c0 = max(int(math.floor((r.cx - reach - ox) / res)), 0)
            c1 = min(int(math.ceil((r.cx + reach - ox) / res)), w)
            r0 = max(int(math.floor((r.cy - reach - oy) / res)), 0)
            r1 = min(int(math.ceil((r.cy + reach - oy) / res)), h)
            if c0 >= c1 or r0 >= r1:
                continue
            xs = ox + (np.arange(c0, c1) + 0.5) * res
            ys = oy + (np.arange(r0, r1) + 0.5) * res
            X, Y = np.meshgrid(xs, ys)
            c, s = math.cos(r.yaw), math.sin(r.yaw)
            lx = (X - r.cx) * c + (Y - r.cy) * s
            ly = -(X - r.cx) * s + (Y - r.cy) * c
            ex = np.maximum(np.abs(lx) - r.hx, 0.0)
            ey = np.maximum(np.abs(ly) - r.hy, 0.0)
            grid[r0:r1, c0:c1] |= np.hypot(ex, ey) <= inflate + 1e-9
        return grid


def rects_overlap(a: Rect, b: Rect, margin: float = 0.0) -> bool:
    """Separating-axis test for two oriented rectangles grown by ``margin``."""
    ca, cb = a.corners(), b.corners()
    for rect in (a, b):
        for ang in (rect.yaw, rect.yaw + math.pi / 2):
            ax = np.array([math.cos(ang), math.sin(ang)])
            pa, pb = ca @ ax, cb @ ax
            if pa.max() + margin <= pb.min() or pb.max() + margin <= pa.min():
                return False
    return True
