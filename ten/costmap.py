"""Costmap: lethal cells within the robot radius of an obstacle, then a decaying cost band.

The A* weight of a cell is 1 in open space, ``1 + cost_scale * exp(-decay (d - r))``
inside the inflation band (d = distance to the nearest obstacle, r = inscribed
radius), ``inf`` when d <= r, and ``+ unknown_cost`` when the cell was never seen
(optimistic planning through unknown space).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ten.config import TenConfig


@dataclass
class Costmap:
    """Weights for A*, metric obstacle distance for TEB/goals, and the grid geometry."""
    weights: np.ndarray      # float32 (H, W), >= 1, inf = lethal
    dist: np.ndarray         # float32 (H, W), signed m to the nearest occupied cell (< 0 inside)
    resolution: float        # m/cell
    origin: tuple[float, float]  # m, map (x, y) of the corner of cell (0, 0)

    @property
    def shape(self) -> tuple[int, int]:
        return self.weights.shape

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell containing map point (x, y) (may be outside)."""
        return (int(np.floor((y - self.origin[1]) / self.resolution)),
                int(np.floor((x - self.origin[0]) / self.resolution)))

    def cell_to_world(self, r, c):
        """Map (x, y) of cell centres; works on scalars and arrays."""
        return (self.origin[0] + (np.asarray(c) + 0.5) * self.resolution,
                self.origin[1] + (np.asarray(r) + 0.5) * self.resolution)

    def inside(self, r: int, c: int) -> bool:
        return 0 <= r < self.weights.shape[0] and 0 <= c < self.weights.shape[1]

    def is_free(self, x: float, y: float) -> bool:
        """True when the robot centre may stand at (x, y)."""
        r, c = self.world_to_cell(x, y)
        return self.inside(r, c) and bool(np.isfinite(self.weights[r, c]))

    def distance_at(self, x: float, y: float) -> float:
        """Obstacle distance (m) at a map point; 0 outside the grid."""
        r, c = self.world_to_cell(x, y)
        return float(self.dist[r, c]) if self.inside(r, c) else 0.0


def inflate(occupied: np.ndarray, resolution: float, cfg: TenConfig,
            unknown: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Weights and distance field from a boolean occupancy mask."""
    occupied = np.asarray(occupied, bool)
    if occupied.all():
        dist = np.full(occupied.shape, np.float32(-1e3), np.float32)
    elif occupied.any():  # signed: positive in free space, negative inside obstacles
        dist = ((ndimage.distance_transform_edt(~occupied) - ndimage.distance_transform_edt(occupied))
                .astype(np.float32) * np.float32(resolution))
    else:
        dist = np.full(occupied.shape, np.float32(1e3), np.float32)
    r_in = cfg.robot_radius + cfg.lethal_margin
    w = np.ones(occupied.shape, np.float32)
    band = dist < cfg.inflation_radius
    w[band] += (cfg.cost_scale * np.exp(-cfg.cost_decay * np.maximum(dist[band] - r_in, 0.0))).astype(np.float32)
    if unknown is not None:
        w[np.asarray(unknown, bool)] += np.float32(cfg.unknown_cost)
    w[dist <= r_in] = np.inf
    return w, dist


def build_costmap(occupied: np.ndarray, resolution: float, origin: tuple[float, float],
                  cfg: TenConfig, unknown: np.ndarray | None = None) -> Costmap:
    """A Costmap from an occupancy mask (True = obstacle) and optional unknown mask."""
    w, dist = inflate(occupied, resolution, cfg, unknown)
    return Costmap(w, dist, float(resolution), (float(origin[0]), float(origin[1])))
