"""Log-odds occupancy grid built from lidar scans (starts unknown, 5 cm cells).

Each beam lowers the log-odds of the cells it crosses and raises the cell it ends
in (unless the beam hit nothing within range). Ray casting is compiled with numba.
Cell (row, col) <-> map (x, y) via ``origin + (col + 0.5, row + 0.5) * res``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ten.config import TenConfig


@njit(cache=True, nogil=True)
def _integrate(L, ox, oy, res, px, py, angles, ranges, rmin, rmax, l_occ, l_free, l_min, l_max):  # pragma: no cover
    """Update log-odds L in place for one scan from sensor position (px, py) in the map frame."""
    H, W = L.shape
    c0 = (px - ox) / res
    r0 = (py - oy) / res
    for i in range(ranges.shape[0]):
        d = ranges[i]
        if not np.isfinite(d) and not (np.isinf(d) and d > 0):
            continue  # NaN: no information
        if d < rmin:
            continue
        hit = d < rmax
        if not hit:
            d = rmax
        a = angles[i]
        c1 = c0 + d * math.cos(a) / res
        r1 = r0 + d * math.sin(a) / res
        n = int(max(abs(c1 - c0), abs(r1 - r0)) * 1.0) + 1
        lastr = -1
        lastc = -1
        er = int(math.floor(r1))
        ec = int(math.floor(c1))
        for k in range(n):
            t = k / n
            rr = int(math.floor(r0 + (r1 - r0) * t))
            cc = int(math.floor(c0 + (c1 - c0) * t))
            if rr == lastr and cc == lastc:
                continue
            lastr = rr
            lastc = cc
            if hit and rr == er and cc == ec:
                break
            if 0 <= rr < H and 0 <= cc < W:
                v = L[rr, cc] + l_free
                L[rr, cc] = l_min if v < l_min else v
        if hit and 0 <= er < H and 0 <= ec < W:
            v = L[er, ec] + l_occ
            L[er, ec] = l_max if v > l_max else v


class OccupancyMap:
    """Log-odds grid with helpers to export occupancy and ROS OccupancyGrid data."""

    def __init__(self, cfg: TenConfig, center: tuple[float, float] = (0.0, 0.0),
                 size: float | None = None, resolution: float | None = None):
        self.cfg = cfg
        self.resolution = float(resolution or cfg.resolution)
        n = int(round((size or cfg.map_size) / self.resolution))
        self.logodds = np.zeros((n, n), np.float32)
        half = n * self.resolution / 2.0
        self.origin = (float(center[0]) - half, float(center[1]) - half)
        self.version = 0  # bumps on every update (costmap rebuilds only when it changed)

    @property
    def shape(self) -> tuple[int, int]:
        return self.logodds.shape

    def integrate_scan(self, sensor_pose: tuple[float, float, float], angle_min: float, angle_increment: float,
                       ranges: np.ndarray, range_min: float, range_max: float) -> None:
        """Fold one scan, taken at ``sensor_pose`` (x, y, yaw in the map frame), into the grid."""
        ranges = np.asarray(ranges, np.float64)
        if ranges.ndim != 1 or ranges.size == 0:
            raise ValueError(f"scan ranges must be a non-empty 1-D array, got shape {ranges.shape}")
        x, y, yaw = (float(v) for v in sensor_pose)
        if not all(math.isfinite(v) for v in (x, y, yaw, angle_min, angle_increment)):
            raise ValueError("scan pose and angles must be finite")
        rmax = min(float(range_max), self.cfg.lidar_max_range) if range_max > 0 else self.cfg.lidar_max_range
        angles = yaw + angle_min + angle_increment * np.arange(ranges.size)
        _integrate(self.logodds, self.origin[0], self.origin[1], self.resolution, x, y, angles, ranges,
                   float(range_min), rmax, self.cfg.l_occ, self.cfg.l_free, self.cfg.l_min, self.cfg.l_max)
        self.version += 1

    def occupied(self) -> np.ndarray:
        return self.logodds > self.cfg.occ_threshold

    def unknown(self) -> np.ndarray:
        return (self.logodds <= self.cfg.occ_threshold) & (self.logodds >= self.cfg.free_threshold)

    def to_ros_data(self) -> np.ndarray:
        """int8 row-major data: -1 unknown, else 0..100 occupancy probability."""
        L = self.logodds
        data = np.full(L.shape, -1, np.int8)  # never observed (log-odds exactly 0): unknown
        seen = L != 0  # most of the 40 m grid is never seen: the exp runs on the rest only
        p = 1.0 - 1.0 / (1.0 + np.exp(L[seen]))
        data[seen] = np.rint(p * 100).astype(np.int8)
        return data.reshape(-1)

    def load_ros_data(self, data: np.ndarray, width: int, height: int, resolution: float,
                      origin: tuple[float, float]) -> None:
        """Replace the grid with a saved map (occupancy 0..100, -1 unknown)."""
        d = np.asarray(data).reshape(height, width).astype(np.float32)
        L = np.zeros((height, width), np.float32)
        known = d >= 0
        p = np.clip(d[known] / 100.0, 0.01, 0.99)
        L[known] = np.clip(np.log(p / (1 - p)), self.cfg.l_min, self.cfg.l_max)
        self.logodds = L
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        self.version += 1
