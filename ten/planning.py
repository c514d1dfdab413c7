"""Global planner: A* on a weight grid (numba), same call contract as ``pyastar2d``.

``astar(weights, start, goal)`` takes float32 weights (H, W) >= 1 with ``np.inf``
for blocked cells and returns an int32 (N, 2) array of (row, col) from start to
goal inclusive, or ``None`` when the goal is unreachable.

Cost models (``metric``):
- ``"octile"`` (default, what the robot uses): a move costs its length (1 or
  sqrt 2 cells) times the weight of the cell it enters; octile heuristic; a
  diagonal move may not cut the corner of a blocked cell.
- ``"pyastar2d"``: pyastar2d's definition with ``allow_diagonal=True``: every
  move (straight or diagonal) costs the weight of the cell it enters, corner
  cutting allowed, Chebyshev heuristic. Used to compare path costs exactly.

Speed: a closed set (no re-expansion), an indexed 4-ary heap with decrease-key keyed (f, h) so ties go
deepest first, early exit when the goal is popped, work buffers kept between
calls and reset only where touched. Compiled with ``cache=True`` and warmed at
import.
"""
from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np
from numba import njit

METRICS = {"octile": 0, "pyastar2d": 1}

_FOUND, _UNREACHABLE, _CAPPED, _BAD_WEIGHT = 0, 1, 2, 3
_DR = np.array([-1, -1, -1, 0, 0, 1, 1, 1], dtype=np.int64)
_DC = np.array([-1, 0, 1, -1, 1, -1, 0, 1], dtype=np.int64)
_SQRT2 = math.sqrt(2.0)


class PlannerCapExceeded(RuntimeError):
    """A* stopped at its expansion cap before finding or ruling out a path."""


@dataclass
class AstarResult:
    """Outcome of one search, with a reason a person can read."""
    path: np.ndarray | None  # int32 (N, 2) rows/cols, start..goal
    cost: float              # path cost under the metric (inf if none)
    expanded: int            # nodes expanded
    status: str              # found | unreachable | capped | start_is_goal
    reason: str


@njit(cache=True, nogil=True, error_model="numpy")
def _search(w, H, W, s, t, mode, max_exp, g, parent, touched, pos, hk, hn):  # pragma: no cover - jitted
    """A* core on a grid padded with one ring of inf cells (H, W include the ring).

    Indexed 4-ary heap with decrease-key; g = -inf marks closed cells; each key packs (f, h) float32 bits into
    one uint64 so ties go to the node nearest the goal. Returns
    (status, expanded, path, cost, bad_index).
    """
    inf = np.float32(np.inf)
    ninf = np.float32(-np.inf)
    gt = np.float32(np.inf)
    scratch = np.empty(2, np.float32)
    bits = scratch.view(np.uint32)
    off = np.empty(8, np.int64)
    for k in range(8):
        off[k] = _DR[k] * W + _DC[k]
    nt = 0
    tr = t // W
    tc = t - tr * W
    sqrt2 = np.float32(1.4142135623730951)
    oct_k = np.float32(1.4142135623730951 - 2.0)
    g[s] = 0.0
    parent[s] = -1
    touched[nt] = s
    nt += 1
    sr = s // W
    dr0 = abs(sr - tr)
    dc0 = abs(s - sr * W - tc)
    if mode == 0:
        h0 = np.float32(dr0 + dc0) + oct_k * np.float32(min(dr0, dc0))
    else:
        h0 = np.float32(max(dr0, dc0))
    scratch[0] = h0
    scratch[1] = h0
    hk[0] = (np.uint64(bits[0]) << np.uint64(32)) | np.uint64(bits[1])
    hn[0] = s
    pos[s] = 0
    size = 1
    expanded = 0
    status = _UNREACHABLE
    bad = -1
    while size > 0:
        u = hn[0]
        gu = g[u]
        g[u] = ninf  # closed: no later relaxation can beat -inf
        size -= 1
        if size > 0:  # move last to root and sift down
            lk = hk[size]
            ln = hn[size]
            i = 0
            while True:
                c = 4 * i + 1
                if c >= size:
                    break
                kc = hk[c]
                e = min(c + 4, size)
                for j in range(c + 1, e):
                    if hk[j] < kc:
                        c = j
                        kc = hk[j]
                if kc < lk:
                    hk[i] = kc
                    hn[i] = hn[c]
                    pos[hn[i]] = i
                    i = c
                else:
                    break
            hk[i] = lk
            hn[i] = ln
            pos[ln] = i
        if u == t:
            status = _FOUND
            gt = gu
            break
        expanded += 1
        if max_exp > 0 and expanded > max_exp:
            status = _CAPPED
            break
        r = u // W
        c = u - r * W
        for k in range(8):
            v = u + off[k]
            gv = g[v]
            if gv == ninf:
                continue
            wv = w[v]
            if not (wv >= 1.0):
                bad = v
                break
            if wv == inf:
                continue
            if k != 1 and k != 3 and k != 4 and k != 6 and mode == 0:  # diagonal: no corner cutting
                if w[u + _DC[k]] == inf or w[u + _DR[k] * W] == inf:
                    continue
                ng = gu + wv * sqrt2
            else:
                ng = gu + wv
            if ng < gv:
                g[v] = ng
                parent[v] = u
                adr = abs(r + _DR[k] - tr)
                adc = abs(c + _DC[k] - tc)
                if mode == 0:
                    hv = np.float32(adr + adc) + oct_k * np.float32(min(adr, adc))
                else:
                    hv = np.float32(max(adr, adc))
                scratch[0] = ng + hv
                scratch[1] = hv
                key = (np.uint64(bits[0]) << np.uint64(32)) | np.uint64(bits[1])
                if gv == inf:  # new node: append
                    touched[nt] = v
                    nt += 1
                    i = size
                    size += 1
                else:  # decrease-key in place
                    i = pos[v]
                while i > 0:  # sift up
                    p = (i - 1) >> 2
                    kp = hk[p]
                    if key < kp:
                        hk[i] = kp
                        hn[i] = hn[p]
                        pos[hn[i]] = i
                        i = p
                    else:
                        break
                hk[i] = key
                hn[i] = v
                pos[v] = i
        if bad >= 0:
            status = _BAD_WEIGHT
            break
    cost = np.inf
    if status == _FOUND:
        cost = float(gt)
        n = 1
        x = t
        while x != s:
            x = parent[x]
            n += 1
        path = np.empty((n, 2), np.int32)
        x = t
        for i in range(n - 1, -1, -1):  # back to unpadded (row, col)
            rr = x // W
            path[i, 0] = rr - 1
            path[i, 1] = x - rr * W - 1
            if i > 0:
                x = parent[x]
    else:
        path = np.empty((0, 2), np.int32)
    for i in range(nt):  # reset only what this search touched
        x = touched[i]
        g[x] = inf
    return status, expanded, path, cost, bad


class _Buffers(threading.local):
    """Per-thread work arrays, reused between calls of the same grid size."""
    shape: tuple = ()
    padded: np.ndarray | None = None
    bufs: tuple = ()

    def get(self, H: int, W: int) -> tuple:
        if (H, W) != self.shape:
            n = (H + 2) * (W + 2)
            self.padded = np.full((H + 2, W + 2), np.inf, np.float32)
            self.bufs = (np.full(n, np.inf, np.float32), np.empty(n, np.int32), np.empty(n, np.int32),
                         np.empty(n, np.int32), np.empty(n, np.uint64), np.empty(n, np.int32))
            self.shape = (H, W)
        return self.padded, self.bufs


_BUF = _Buffers()


def _check_cell(name: str, p, shape) -> tuple[int, int]:
    try:
        r, c = int(p[0]), int(p[1])
    except (TypeError, ValueError, IndexError) as e:
        raise ValueError(f"{name} must be (row, col), got {p!r}") from e
    if not (0 <= r < shape[0] and 0 <= c < shape[1]):
        raise ValueError(f"{name} {(r, c)} lies outside the grid of shape {tuple(shape)}")
    return r, c


_CONNECT = {"octile": np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool),  # no corner cutting: 4-connected
            "pyastar2d": np.ones((3, 3), bool)}                            # corner cutting: 8-connected


def connectivity_labels(weights: np.ndarray, metric: str = "octile") -> np.ndarray:
    """int32 component labels of the finite cells (0 = blocked): two cells are connected under ``metric``'s
    moves exactly when their labels are equal and non-zero, so "unreachable" needs no search."""
    from scipy import ndimage
    if metric not in _CONNECT:
        raise ValueError(f"unknown A* metric {metric!r}; known: {', '.join(METRICS)}")
    labels, _ = ndimage.label(np.isfinite(weights), structure=_CONNECT[metric])
    return labels.astype(np.int32, copy=False)


def astar_result(weights: np.ndarray, start, goal, *, metric: str = "octile",
                 max_expansions: int = 0, labels: np.ndarray | None = None) -> AstarResult:
    """Search and report path, cost, expansions and why it stopped. With ``labels`` (`connectivity_labels`
    of these weights and metric) a goal in another component than the start is answered at once."""
    if metric not in METRICS:
        raise ValueError(f"unknown A* metric {metric!r}; known: {', '.join(METRICS)}")
    weights = np.asarray(weights)
    if weights.ndim != 2:
        raise ValueError(f"weights must be 2-D (H, W), got shape {weights.shape}")
    if weights.dtype != np.float32:
        raise ValueError(f"weights must be float32, got {weights.dtype}")
    H, W = weights.shape
    sr, sc = _check_cell("start", start, weights.shape)
    gr, gc = _check_cell("goal", goal, weights.shape)
    s, t = (sr + 1) * (W + 2) + sc + 1, (gr + 1) * (W + 2) + gc + 1
    if s == t:
        return AstarResult(np.array([[sr, sc]], np.int32), 0.0, 0, "start_is_goal", "start equals goal")
    if not np.isfinite(weights[gr, gc]):
        if np.isnan(weights[gr, gc]):
            raise ValueError(f"weights must be >= 1 or inf; found nan at goal {(gr, gc)}")
        return AstarResult(None, math.inf, 0, "unreachable", f"goal cell {(gr, gc)} is blocked")
    if labels is not None:
        if labels.shape != weights.shape:
            raise ValueError(f"labels must have the weights' shape {weights.shape}, got {labels.shape}")
        ls, lg = int(labels[sr, sc]), int(labels[gr, gc])
        if ls and ls != lg:  # (a blocked start cell may still step out: then search as usual)
            return AstarResult(None, math.inf, 0, "unreachable",
                               f"goal {(gr, gc)} is not reachable from {(sr, sc)} (another connected region)")
    padded, bufs = _BUF.get(H, W)
    padded[1:-1, 1:-1] = weights  # one ring of inf: no bounds checks in the kernel
    flat = padded.reshape(-1)
    status, expanded, path, cost, bad = _search(flat, H + 2, W + 2, s, t, METRICS[metric],
                                                int(max_expansions), *bufs)
    if status == _BAD_WEIGHT:
        br, bc = divmod(int(bad), W + 2)
        raise ValueError(f"weights must be >= 1 or inf; found {flat[bad]} at {(br - 1, bc - 1)}")
    if status == _FOUND:
        return AstarResult(path, float(cost), int(expanded), "found", f"path of {len(path)} cells")
    if status == _CAPPED:
        return AstarResult(None, math.inf, int(expanded), "capped",
                           f"A* stopped after {expanded} expansions (cap {max_expansions}) without reaching the goal")
    return AstarResult(None, math.inf, int(expanded), "unreachable",
                       f"goal {(gr, gc)} is not reachable from {(sr, sc)} ({expanded} cells explored)")


def astar(weights: np.ndarray, start, goal, *, metric: str = "octile",
          max_expansions: int = 0, labels: np.ndarray | None = None) -> np.ndarray | None:
    """pyastar2d-style call: path (N, 2) int32 or None; raises PlannerCapExceeded at the cap."""
    res = astar_result(weights, start, goal, metric=metric, max_expansions=max_expansions, labels=labels)
    if res.status == "capped":
        raise PlannerCapExceeded(res.reason)
    return res.path


def path_cost(weights: np.ndarray, path: np.ndarray, metric: str = "octile") -> float:
    """Cost of a cell path under a metric (to compare planners on equal terms)."""
    if path is None or len(path) < 2:
        return 0.0 if path is not None else math.inf
    p = np.asarray(path, np.int64)
    d = np.abs(np.diff(p, axis=0))
    if (d.max(axis=1) != 1).any():
        raise ValueError("path has a step that is not to an 8-neighbour")
    wv = weights[p[1:, 0], p[1:, 1]].astype(np.float64)
    if metric == "pyastar2d":
        return float(wv.sum())
    if metric == "octile":
        step = np.where(d.sum(axis=1) == 2, _SQRT2, 1.0)
        return float((wv * step).sum())
    raise ValueError(f"unknown A* metric {metric!r}; known: {', '.join(METRICS)}")


def warmup() -> None:
    """Compile (or load from cache) the kernel so the first real plan is fast."""
    w = np.ones((4, 4), np.float32)
    for m in METRICS:
        astar_result(w, (0, 0), (3, 3), metric=m)


warmup()
