"""Costmap: lethal cells within the robot radius of an obstacle, then a decaying cost band.

The A* weight of a cell is 1 in open space, ``1 + cost_scale * exp(-decay (d - r))``
inside the inflation band (d = distance to the nearest obstacle, r = inscribed
radius), ``inf`` when d <= r, and ``+ unknown_cost`` when the cell was never seen
(optimistic planning through unknown space), ``+ plan_wall_cost`` more where a never-seen
cell lies on a wall of the floor plan (:mod:`ten.plan_walls`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ten.config import TenConfig
from ten.edt import edt_pair


@dataclass
class Costmap:
    """Weights for A*, metric obstacle distance for TEB/goals, and the grid geometry."""
    weights: np.ndarray      # float32 (H, W), >= 1, inf = lethal
    dist: np.ndarray         # float32 (H, W), signed m to the nearest occupied cell (< 0 inside)
    resolution: float        # m/cell
    origin: tuple[float, float]  # m, map (x, y) of the corner of cell (0, 0)
    unknown: np.ndarray | None = None  # bool (H, W), cells never seen (None = not tracked)
    _labels: np.ndarray | None = None  # connectivity labels of ``weights``, made on first use

    def labels(self) -> np.ndarray:
        """Connected regions of the passable cells (`ten.planning.connectivity_labels`), kept with this costmap:
        a goal in another region than the robot is unreachable without a search."""
        if self._labels is None:
            from ten.planning import connectivity_labels
            self._labels = connectivity_labels(self.weights)
        return self._labels

    def is_unknown(self, x: float, y: float) -> bool:
        """True when (x, y) was never observed (False when unknown space is not tracked)."""
        if self.unknown is None:
            return False
        r, c = self.world_to_cell(x, y)
        return self.inside(r, c) and bool(self.unknown[r, c])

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


DIST_CAP = 1.0  # m, |signed distance| is capped here: no consumer (A* band, TEB, goals, safety) looks further


def signed_distance(occupied: np.ndarray, resolution: float, cap: float = DIST_CAP) -> np.ndarray:
    """Signed metric distance to the nearest occupied cell (< 0 inside obstacles), clipped to ±cap."""
    occupied = np.asarray(occupied, bool)
    big = np.float32(cap)
    if not occupied.any():
        return np.full(occupied.shape, big, np.float32)
    if occupied.all():
        return np.full(occupied.shape, -big, np.float32)
    to_occ, to_free = edt_pair(occupied)  # = scipy's distance_transform_edt(~occupied), (occupied): exact, 2x faster
    d = (to_occ - to_free) * resolution
    return np.clip(d, -cap, cap).astype(np.float32)


def weights_from(dist: np.ndarray, cfg: TenConfig, unknown: np.ndarray | None = None,
                 plan_walls: np.ndarray | None = None) -> np.ndarray:
    """A* weights from a signed distance field (and the unknown mask, and the floor plan's walls)."""
    r_in = cfg.robot_radius + cfg.lethal_margin
    w = np.ones(dist.shape, np.float32)
    band = dist < cfg.inflation_radius
    w[band] += (cfg.cost_scale * np.exp(-cfg.cost_decay * np.maximum(dist[band] - r_in, 0.0))).astype(np.float32)
    if unknown is not None:
        w[np.asarray(unknown, bool)] += np.float32(cfg.unknown_cost)
        if plan_walls is not None:
            w[np.asarray(unknown, bool) & plan_walls] += np.float32(cfg.plan_wall_cost)
    w[dist <= r_in] = np.inf
    return w


def inflate(occupied: np.ndarray, resolution: float, cfg: TenConfig,
            unknown: np.ndarray | None = None, plan_walls: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Weights and (capped, signed) distance field from a boolean occupancy mask."""
    dist = signed_distance(occupied, resolution)
    return weights_from(dist, cfg, unknown, plan_walls), dist


def _bbox(mask: np.ndarray, pad: int) -> tuple[slice, slice] | None:
    """Row/col slices of the True cells of ``mask`` grown by ``pad`` cells (clipped), None when none."""
    rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
    if rows.size == 0:
        return None
    H, W = mask.shape
    return (slice(max(rows[0] - pad, 0), min(rows[-1] + pad + 1, H)),
            slice(max(cols[0] - pad, 0), min(cols[-1] + pad + 1, W)))


def _grow(win: tuple[slice, slice], pad: int, shape: tuple[int, int]) -> tuple[slice, slice]:
    return (slice(max(win[0].start - pad, 0), min(win[0].stop + pad, shape[0])),
            slice(max(win[1].start - pad, 0), min(win[1].stop + pad, shape[1])))


def _union(a: tuple[slice, slice] | None, b: tuple[slice, slice] | None) -> tuple[slice, slice] | None:
    if a is None or b is None:
        return a or b
    return (slice(min(a[0].start, b[0].start), max(a[0].stop, b[0].stop)),
            slice(min(a[1].start, b[1].start), max(a[1].stop, b[1].stop)))


class CostmapBuilder:
    """Rebuilds only the part of the costmap a map change can reach; exact (same arrays as a full build).

    A lidar scan changes cells within sensor range only, so recomputing the distance transform
    of the whole 40 m map (two EDTs over 640k cells) on every rebuild is wasted work: a cell's
    capped distance depends only on obstacles within ``DIST_CAP``, so a window around the
    changed cells, computed from a window one cap wider, gives identical values.
    """

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self._key: tuple | None = None
        self._occ: np.ndarray | None = None
        self._unk: np.ndarray | None = None
        self._dist: np.ndarray | None = None
        self._w: np.ndarray | None = None
        self.stats = {"full": 0, "incremental": 0, "unchanged": 0}

    def build(self, occupied: np.ndarray, resolution: float, origin: tuple[float, float],
              unknown: np.ndarray | None = None, plan_walls: np.ndarray | None = None, plan_key: int = 0) -> Costmap:
        """``plan_walls``: the floor plan's wall cells; ``plan_key`` names them (another key rebuilds everything)."""
        occ = np.asarray(occupied, bool)
        unk = None if unknown is None else np.asarray(unknown, bool)
        pw = plan_walls if plan_walls is not None and plan_walls.shape == occ.shape else None
        key = (occ.shape, float(resolution), float(origin[0]), float(origin[1]), unk is None, pw is None, plan_key)
        if key != self._key:
            self._key = key
            self._occ, self._unk = occ.copy(), None if unk is None else unk.copy()
            self._w, self._dist = inflate(occ, resolution, self.cfg, unk, pw)
            self.stats["full"] += 1
            return Costmap(self._w, self._dist, float(resolution), (float(origin[0]), float(origin[1])), self._unk)
        pad = int(np.ceil(DIST_CAP / resolution)) + 1
        occ_win = _bbox(occ != self._occ, pad)
        unk_win = None if unk is None else _bbox(unk != self._unk, 0)
        if occ_win is None and unk_win is None:
            self.stats["unchanged"] += 1
            return Costmap(self._w, self._dist, float(resolution), (float(origin[0]), float(origin[1])), self._unk)
        dist, w = self._dist.copy(), self._w.copy()  # earlier Costmaps stay valid for whoever holds them
        if occ_win is not None:
            src = _grow(occ_win, pad, occ.shape)
            sub = signed_distance(occ[src], resolution)
            dist[occ_win] = sub[occ_win[0].start - src[0].start: occ_win[0].stop - src[0].start,
                                occ_win[1].start - src[1].start: occ_win[1].stop - src[1].start]
        win = _union(occ_win, unk_win)
        w[win] = weights_from(dist[win], self.cfg, None if unk is None else unk[win], None if pw is None else pw[win])
        self._occ, self._unk, self._dist, self._w = occ.copy(), None if unk is None else unk.copy(), dist, w
        self.stats["incremental"] += 1
        return Costmap(w, dist, float(resolution), (float(origin[0]), float(origin[1])), self._unk)


def build_costmap(occupied: np.ndarray, resolution: float, origin: tuple[float, float],
                  cfg: TenConfig, unknown: np.ndarray | None = None, plan_walls: np.ndarray | None = None) -> Costmap:
    """A Costmap from an occupancy mask (True = obstacle) and optional unknown and plan-wall masks."""
    w, dist = inflate(occupied, resolution, cfg, unknown, plan_walls)
    unk = None if unknown is None else np.asarray(unknown, bool)
    return Costmap(w, dist, float(resolution), (float(origin[0]), float(origin[1])), unk)
