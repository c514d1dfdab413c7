"""Episode metrics of DESIGN §6 (contract definitions) and summary statistics."""
from __future__ import annotations

import math
from statistics import median
from typing import Iterable, Sequence

import numpy as np

from agent.bench.geodesic import GeodesicMap

SUCCESS_NE = 1.0  # m


def path_length(traj: Sequence[Sequence[float]]) -> float:
    """TL: executed path length in metres over (t, x, y, yaw) samples."""
    p = np.asarray([[s[1], s[2]] for s in traj], float)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


def smoothness(traj: Sequence[Sequence[float]], seg: float = 0.05) -> float | None:
    """Mean cos(Δheading) between consecutive 5 cm path segments (1 = straight)."""
    p = np.asarray([[s[1], s[2]] for s in traj], float)
    if len(p) < 2:
        return None
    d = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
    if d[-1] < 3 * seg:
        return None
    q = np.arange(0.0, d[-1], seg)
    xs, ys = np.interp(q, d, p[:, 0]), np.interp(q, d, p[:, 1])
    h = np.arctan2(np.diff(ys), np.diff(xs))
    if len(h) < 2:
        return None
    return float(np.mean(np.cos(np.diff(h))))


def wilson(k: int, n: int, z: float = 1.96) -> list[float]:
    """95 % Wilson score interval for a rate k/n."""
    if n == 0:
        return [0.0, 0.0]
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return [round(max(0.0, centre - half), 4), round(min(1.0, centre + half), 4)]


def angle_diff(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def _nearest(cells: list[tuple[int, int]], ref: tuple[int, int]) -> tuple[int, int]:
    return min(cells, key=lambda rc: (rc[0] - ref[0]) ** 2 + (rc[1] - ref[1]) ** 2)


class NavScorer:
    """Scores a trajectory against one or more object goals on the ground-truth grid."""

    def __init__(self, gmap: GeodesicMap):
        self.g = gmap

    def goal_cells(self, objects: list[dict], start_xy: tuple[float, float]) -> list[list[tuple[int, int]] | None]:
        start = self.g.nearest_free(*start_xy)
        return [self.g.goal_point(self.g.footprint_mask(o["position"], o["size"], o.get("yaw", 0.0)), start)
                for o in objects]

    def score(self, traj: list[Sequence[float]], stops: list[Sequence[float]], objects: list[dict],
              stopped_on_own: bool, collisions: int, timed_out: bool) -> dict:
        """Per-episode SR inputs, NE, SPL, OS, TL for goals visited in order.

        ``stops`` are the poses where the robot ended each navigation step (one per goal).
        """
        start_xy = (traj[0][1], traj[0][2])
        cells = self.goal_cells(objects, start_xy)
        if any(c is None for c in cells):
            return {"error": "goal unreachable in ground truth", "success": False}
        fields = [self.g.distance_field(c) for c in cells]
        # shortest path: start -> g1 -> g2 ... (each leg ends at the nearest cell of the goal set)
        ell, prev = 0.0, self.g.nearest_free(*start_xy)
        for f, c in zip(fields, cells):
            ell += float(f[prev])
            prev = _nearest(c, prev)  # where this leg ends (Euclidean nearest of the set)
        final = traj[-1]
        fc = self.g.nearest_free(final[1], final[2])
        ne = float(fields[-1][fc])
        per_goal_ne = []
        for i, f in enumerate(fields):
            sp = stops[i] if i < len(stops) else None
            per_goal_ne.append(float(f[self.g.nearest_free(sp[1], sp[2])]) if sp is not None else math.inf)
        all_reached = all(e <= SUCCESS_NE for e in per_goal_ne) and ne <= SUCCESS_NE
        # oracle success: the trajectory came within 1 m of every goal, in order
        k, os_ok = 0, len(fields) > 0
        for s in traj[:: max(1, len(traj) // 2000)] + [traj[-1]]:
            if k < len(fields) and fields[k][self.g.nearest_free(s[1], s[2])] <= SUCCESS_NE:
                k += 1
        os_ok = k == len(fields)
        tl = path_length(traj)
        success = bool(stopped_on_own and all_reached and collisions == 0 and not timed_out)
        spl = (ell / max(tl, ell)) if success and max(tl, ell) > 0 else (1.0 if success else 0.0)
        return {"success": success, "ne": round(ne, 4), "per_goal_ne": [round(e, 4) for e in per_goal_ne],
                "spl": round(spl, 4), "os": bool(os_ok), "tl": round(tl, 4), "shortest": round(ell, 4),
                "smoothness": smoothness(traj), "collisions": collisions}


def summarize(values: Iterable[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return round(sum(v) / len(v), 4) if v else None


def med(values: Iterable[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None]
    return round(median(v), 1) if v else None
