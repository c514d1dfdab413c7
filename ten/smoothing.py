"""Path post-processing for the local planner: cells to metres, line-of-sight shortcuts, resampling."""
from __future__ import annotations

import numpy as np

from ten.costmap import Costmap


def cells_to_world(cm: Costmap, path: np.ndarray) -> np.ndarray:
    """(N, 2) cell path (row, col) -> (N, 2) map points (x, y) of cell centres."""
    p = np.asarray(path)
    x, y = cm.cell_to_world(p[:, 0], p[:, 1])
    return np.stack([x, y], axis=1).astype(np.float64)


def _line_cells(r0: int, c0: int, r1: int, c1: int) -> tuple[np.ndarray, np.ndarray]:
    """Cells a segment passes (dense sampling at half-cell steps, conservative)."""
    n = int(max(abs(r1 - r0), abs(c1 - c0)) * 2) + 2
    t = np.linspace(0.0, 1.0, n)
    rr = np.rint(r0 + (r1 - r0) * t).astype(np.int64)
    cc = np.rint(c0 + (c1 - c0) * t).astype(np.int64)
    return rr, cc


def line_is_clear(w: np.ndarray, a, b, max_weight: float) -> bool:
    """True when every cell on segment a-b (cells) is finite and at most ``max_weight``."""
    rr, cc = _line_cells(int(a[0]), int(a[1]), int(b[0]), int(b[1]))
    if rr.min() < 0 or cc.min() < 0 or rr.max() >= w.shape[0] or cc.max() >= w.shape[1]:
        return False
    vals = w[rr, cc]
    return bool(np.all(np.isfinite(vals)) and vals.max() <= max_weight)


def shortcut(w: np.ndarray, path: np.ndarray, max_lookahead: int = 200) -> np.ndarray:
    """Greedy line-of-sight shortcut; a shortcut may not enter costlier cells than the cells it skips."""
    p = np.asarray(path)
    if len(p) <= 2:
        return p.copy()
    wp = w[p[:, 0], p[:, 1]]
    out = [p[0]]
    i = 0
    n = len(p)
    while i < n - 1:
        j_best = i + 1
        hi = min(n - 1, i + max_lookahead)
        # binary-ish search from far to near, stepping down
        j = hi
        step = max(1, (hi - i) // 8)
        while j > i + 1:
            limit = max(float(wp[i:j + 1].max()), 1.0) + 1e-6
            if line_is_clear(w, p[i], p[j], limit):
                j_best = j
                break
            j -= step
            if j <= i + 1:
                break
        # refine forward from j_best
        while j_best + 1 <= hi:
            limit = max(float(wp[i:j_best + 2].max()), 1.0) + 1e-6
            if line_is_clear(w, p[i], p[j_best + 1], limit):
                j_best += 1
            else:
                break
        out.append(p[j_best])
        i = j_best
    return np.asarray(out)


def resample(points: np.ndarray, spacing: float) -> np.ndarray:
    """Points every ``spacing`` m along a polyline (endpoints kept)."""
    pts = np.asarray(points, np.float64)
    if len(pts) < 2:
        return pts.copy()
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] < 1e-9:
        return pts[:1].copy()
    n = max(2, int(np.ceil(s[-1] / spacing)) + 1)
    q = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(q, s, pts[:, 0]), np.interp(q, s, pts[:, 1])], axis=1)


def smooth_path(cm: Costmap, cell_path: np.ndarray, spacing: float = 0.05, use_shortcut: bool = True) -> np.ndarray:
    """Global cell path -> metric polyline ready for the controller."""
    p = shortcut(cm.weights, cell_path) if use_shortcut else np.asarray(cell_path)
    return resample(cells_to_world(cm, p), spacing)


def path_length(points: np.ndarray) -> float:
    """Length (m) of a polyline."""
    pts = np.asarray(points, np.float64)
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0
