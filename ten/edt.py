"""Exact Euclidean distance transforms of a boolean grid, both ways at once (numba).

Felzenszwalb & Huttenlocher's separable algorithm: per column, then per row, the lower envelope of
parabolas gives each cell's squared distance (in cells) to the nearest source cell. The values are
integers held exactly in float64, so they equal scipy's ``distance_transform_edt`` squared; it is
about 2x faster than scipy here, which also builds a feature transform the costmap never uses.
"""
from __future__ import annotations

import numpy as np
from numba import njit

_NONE = 1e30  # no source in this line yet


@njit(cache=True, nogil=True)
def _envelope(f: np.ndarray, n: int, d: np.ndarray, v: np.ndarray, z: np.ndarray) -> None:
    """d[q] = min_p (q - p)^2 + f[p] over the n entries of f (entries >= 1e20 are no source)."""
    first = -1
    for q in range(n):
        if f[q] < 1e20:
            first = q
            break
    if first < 0:
        for q in range(n):
            d[q] = _NONE
        return
    k = 0
    v[0] = first
    z[0] = -_NONE
    z[1] = _NONE
    for q in range(first + 1, n):
        if f[q] >= 1e20:
            continue
        s = 0.0
        while k >= 0:
            p = v[k]
            s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * q - 2.0 * p)
            if s > z[k]:
                break
            k -= 1
        k += 1
        v[k] = q
        z[k] = s if k > 0 else -_NONE
        z[k + 1] = _NONE
    k = 0
    for q in range(n):
        while z[k + 1] < q:
            k += 1
        p = v[k]
        d[q] = (q - p) * (q - p) + f[p]


@njit(cache=True, nogil=True)
def _sq_edt(src: np.ndarray, want: bool) -> np.ndarray:
    """Squared distance (cells) of every cell to the nearest cell where src == want."""
    h, w = src.shape
    n = max(h, w)
    f, d = np.empty(n), np.empty(n)
    v, z = np.empty(n, np.int64), np.empty(n + 1)
    g = np.empty((h, w))
    for c in range(w):
        for r in range(h):
            f[r] = 0.0 if src[r, c] == want else _NONE
        _envelope(f, h, d, v, z)
        for r in range(h):
            g[r, c] = d[r]
    for r in range(h):
        for c in range(w):
            f[c] = g[r, c]
        _envelope(f, w, d, v, z)
        for c in range(w):
            g[r, c] = d[c]
    return g


def edt_pair(occupied: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(distance of each cell to the nearest occupied cell, distance to the nearest free cell), in cells.

    Equal to scipy's ``distance_transform_edt(~occupied)`` and ``distance_transform_edt(occupied)``
    when both kinds of cell exist (callers handle an all-free or all-occupied grid).
    """
    occ = np.ascontiguousarray(occupied, dtype=np.bool_)
    return np.sqrt(_sq_edt(occ, True)), np.sqrt(_sq_edt(occ, False))
