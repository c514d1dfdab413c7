"""Interest Score Occupancy Map (Hi-Nav §3.3, Eq. 1) and its hotspot points of interest.

Each camera frame's relevance to the target is projected onto the observed free
cells of the live map: a free cell's centre goes through the camera pose and K to a
pixel column u; cells outside the image or the range, or hidden behind an
occupied cell (ray test on the map), are not updated; given the image height, nor are
cells so near that a low thing on them is under the picture's bottom edge (a 1.0 m
camera pitched 15 deg sees a 10 cm thing on the floor only from about 1.05 m). A visible cell takes the
relevance of the mask whose column span covers u (nearer than the object + a
margin), else the frame-level score, and is fused as
``S_new = (S_old + λ s w(u)) / 2`` with ``w(u) = (1 - |u - cx| / (W/2))^α``.
Hotspots: Gaussian smoothing, the top-p fraction of non-zero cells, and per
connected candidate region the centroid weighted by score^γ.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import ndimage

from ten.occluders import SLAB, Occluders

LOW_THING = 0.10  # m, the top of the lowest target worth seeing on the floor (a cup): where it must be in view


@dataclass
class MaskEvidence:
    """One detection in image columns: its relevance and (optionally) distance from the camera."""
    u0: float
    u1: float
    score: float           # relevance in [0, 1]
    depth: float | None = None  # m, planar distance camera -> object; None = unknown


@dataclass
class Hotspot:
    """A point of interest: weighted centroid of a high-score region."""
    x: float
    y: float
    weight: float   # sum of score^γ over the region
    peak: float     # max smoothed score in the region (0..255)


_NO_TOPS = np.zeros((1, 1), np.float32)  # "no furniture known": the 3-D test reads only the map
_NO_SOLID = np.zeros((1, 1), np.bool_)


def _visible(occ, r0, c0, rows, cols):
    """For each target cell, True when the straight line from (r0, c0) meets no occupied cell before it."""
    return _visible_3d(occ, _NO_TOPS, _NO_SOLID, r0, c0, rows, cols, 0.0, 0.0, 0.0, False)


@njit(cache=True, nogil=True)
def _visible_3d(occ, tops, solid, r0, c0, rows, cols, z0, z1, slab, furniture=True):  # pragma: no cover - jitted
    """As ``_visible``, and (``furniture``) the sight line from the camera (height ``z0``) down to ``z1`` over
    each target cell must pass no remembered furniture: under a solid box's top, or through a legged top's slab."""
    n = rows.shape[0]
    out = np.ones(n, np.bool_)
    for i in range(n):
        r1 = rows[i]
        c1 = cols[i]
        steps = max(abs(r1 - r0), abs(c1 - c0))
        hp = z0
        for k in range(1, steps):
            t = k / steps
            r = int(round(r0 + (r1 - r0) * t))
            c = int(round(c0 + (c1 - c0) * t))
            if occ[r, c]:
                out[i] = False
                break
            if not furniture:
                continue
            h = z0 + (z1 - z0) * t
            top = tops[r, c]
            if top > 0.0:
                if solid[r, c]:
                    if h < top:
                        out[i] = False
                        break
                elif h <= top and hp >= top - slab:  # this stretch of the line meets the slab
                    out[i] = False
                    break
            hp = h
    return out


class InterestMap:
    """ISOM S ∈ [0, 255] on the occupancy grid's geometry."""

    def __init__(self, shape: tuple[int, int], resolution: float, origin: tuple[float, float],
                 lam: float = 255.0, alpha: float = 1.0, max_range: float = 5.0, min_range: float = 0.2):
        self.S = np.zeros(shape, np.float32)
        self.seen = np.zeros(shape, bool)
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        self.lam, self.alpha, self.max_range, self.min_range = float(lam), float(alpha), float(max_range), float(min_range)
        self.frames = 0
        self.near_range = 0.0  # m, the last frame's blind distance: a low thing nearer than this is under the picture

    def cell(self, x: float, y: float) -> tuple[int, int]:
        return (int(np.floor((y - self.origin[1]) / self.resolution)), int(np.floor((x - self.origin[0]) / self.resolution)))

    def update(self, free: np.ndarray, occupied: np.ndarray, t_map_cam: np.ndarray, k: np.ndarray, width: int,
               masks: list[MaskEvidence], frame_score: float = 0.0, height: int = 0,
               occluders: "Occluders | None" = None) -> int:
        """Fuse one frame (Eq. 1); returns how many cells were updated. With the image ``height`` (px), a cell
        counts only where a low thing standing on it (``LOW_THING`` m) is inside the picture's rows too: a
        camera high up and pitched down does not see the floor right in front of the robot. With
        ``occluders`` (:class:`ten.occluders.Occluders`), remembered furniture hides what is behind it too."""
        if free.shape != self.S.shape:
            raise ValueError(f"map shape {free.shape} differs from the ISOM's {self.S.shape}")
        T = np.asarray(t_map_cam, float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValueError("camera pose must be a finite 4x4 transform")
        K = np.asarray(k, float).reshape(3, 3)
        cx, cy = T[0, 3], T[1, 3]
        r0, c0 = self.cell(cx, cy)
        H, W = self.S.shape
        n = int(np.ceil(self.max_range / self.resolution))
        ra, rb, ca, cb = max(r0 - n, 0), min(r0 + n + 1, H), max(c0 - n, 0), min(c0 + n + 1, W)
        if ra >= rb or ca >= cb:
            return 0
        rr, cc = np.nonzero(free[ra:rb, ca:cb])
        rr, cc = rr + ra, cc + ca
        xs = self.origin[0] + (cc + 0.5) * self.resolution
        ys = self.origin[1] + (rr + 0.5) * self.resolution
        d = np.hypot(xs - cx, ys - cy)
        keep = (d <= self.max_range) & (d >= self.min_range)
        rr, cc, xs, ys, d = rr[keep], cc[keep], xs[keep], ys[keep], d[keep]
        if rr.size == 0:
            return 0
        pts = np.stack([xs, ys, np.full_like(xs, T[2, 3]), np.ones_like(xs)])  # at camera height
        pc = np.linalg.inv(T) @ pts
        z = pc[2]
        front = z > 0.05
        u = np.full(z.shape, -1.0)
        u[front] = K[0, 0] * pc[0, front] / z[front] + K[0, 2]
        inimg = front & (u >= 0) & (u <= width - 1)
        if height > 0:  # rows: a low thing's top on the cell projects inside the image
            ray = T[:3, :3] @ np.linalg.solve(K, np.array([K[0, 2], height - 1.0, 1.0]))  # bottom row, centre
            self.near_range = float((T[2, 3] - LOW_THING) / -ray[2] * np.hypot(ray[0], ray[1])) if ray[2] < 0 else 0.0
            low = np.linalg.inv(T) @ np.stack([xs, ys, np.full_like(xs, LOW_THING), np.ones_like(xs)])
            ok = low[2] > 0.05
            v = np.full(low.shape[1], -1.0)
            v[ok] = K[1, 1] * low[1, ok] / low[2, ok] + K[1, 2]
            inimg &= ok & (v >= 0) & (v <= height - 1)
        rr, cc, u, d = rr[inimg], cc[inimg], u[inimg], d[inimg]
        if rr.size == 0:
            return 0
        if 0 <= r0 < H and 0 <= c0 < W:
            occ = np.ascontiguousarray(occupied)
            if occluders is not None and occluders.tops is not None and occluders.tops.shape == occ.shape:
                vis = _visible_3d(occ, occluders.tops, occluders.solid, r0, c0, rr.astype(np.int64),
                                  cc.astype(np.int64), float(T[2, 3]), LOW_THING, SLAB)
            else:
                vis = _visible(occ, r0, c0, rr.astype(np.int64), cc.astype(np.int64))
            rr, cc, u, d = rr[vis], cc[vis], u[vis], d[vis]
        s = np.full(rr.shape, float(max(0.0, min(1.0, frame_score))))
        for m in masks:
            inside = (u >= m.u0) & (u <= m.u1)
            if m.depth is not None:
                inside &= d <= m.depth + 0.5
            s[inside] = np.maximum(s[inside], max(0.0, min(1.0, m.score)))
        w = np.clip(1.0 - np.abs(u - K[0, 2]) / (width / 2.0), 0.0, 1.0) ** self.alpha
        self.S[rr, cc] = (self.S[rr, cc] + self.lam * s * w) / 2.0
        self.seen[rr, cc] = True
        self.frames += 1
        return int(rr.size)

    def unseen_around(self, free: np.ndarray, occupied: np.ndarray, x: float, y: float, radius: float,
                      min_radius: float = 0.0) -> float:
        """m² of free cells within ``radius`` of (x, y) (and ``min_radius`` or farther: nearer, the camera
        does not see the floor), in line of sight on the map, never in a camera frame: what a look-around
        from there would add."""
        r0, c0 = self.cell(x, y)
        H, W = self.S.shape
        k = max(1, int(radius / self.resolution))
        ra, rb, ca, cb = max(r0 - k, 0), min(r0 + k + 1, H), max(c0 - k, 0), min(c0 + k + 1, W)
        if ra >= rb or ca >= cb or not (0 <= r0 < H and 0 <= c0 < W):
            return 0.0
        rr, cc = np.nonzero(free[ra:rb, ca:cb] & ~self.seen[ra:rb, ca:cb])
        rr, cc = rr + ra, cc + ca
        d2 = (rr - r0) ** 2 + (cc - c0) ** 2
        near = (d2 <= k * k) & (d2 >= (min_radius / self.resolution) ** 2)
        rr, cc = rr[near], cc[near]
        if rr.size == 0:
            return 0.0
        vis = _visible(np.ascontiguousarray(occupied), r0, c0, rr.astype(np.int64), cc.astype(np.int64))
        return float(vis.sum()) * self.resolution ** 2

    def mean_around(self, x: float, y: float, radius: float) -> float:
        """Mean score (0..1) of seen cells within ``radius`` m of (x, y)."""
        r, c = self.cell(x, y)
        k = max(1, int(radius / self.resolution))
        sl = (slice(max(r - k, 0), r + k + 1), slice(max(c - k, 0), c + k + 1))
        seen = self.seen[sl]
        return float(self.S[sl][seen].mean() / 255.0) if seen.any() else 0.0

    def hotspots(self, sigma: float = 2.0, top_p: float = 0.1, gamma: float = 2.0,
                 min_score: float = 40.0) -> list[Hotspot]:
        """Points of interest, strongest first (empty when nothing scores above ``min_score``)."""
        rows, cols = np.flatnonzero(self.S.any(axis=1)), np.flatnonzero(self.S.any(axis=0))
        if rows.size == 0:
            return []
        # smooth only the scored part: beyond the filter's reach (4 sigma) of it everything stays 0
        pad = int(np.ceil(4.0 * sigma)) + 2 if sigma > 0 else 0
        H, W = self.S.shape
        r0, c0 = max(int(rows[0]) - pad, 0), max(int(cols[0]) - pad, 0)
        win = (slice(r0, min(int(rows[-1]) + pad + 1, H)), slice(c0, min(int(cols[-1]) + pad + 1, W)))
        sm = ndimage.gaussian_filter(self.S[win], sigma) if sigma > 0 else self.S[win]
        nz = sm[sm > 1.0]
        if nz.size == 0:
            return []
        thr = max(float(np.quantile(nz, 1.0 - top_p)), min_score)
        cand = sm >= thr
        labels, n = ndimage.label(cand, structure=np.ones((3, 3), bool))
        out = []
        for i, sl in enumerate(ndimage.find_objects(labels), start=1):
            if sl is None:
                continue
            m = labels[sl] == i
            rr, cc = np.nonzero(m)
            v = sm[sl][m].astype(np.float64)
            wgt = (v / 255.0) ** gamma
            tot = float(wgt.sum())
            if tot <= 0:
                continue
            r = (rr + sl[0].start + r0) @ wgt / tot
            c = (cc + sl[1].start + c0) @ wgt / tot
            out.append(Hotspot(self.origin[0] + (c + 0.5) * self.resolution, self.origin[1] + (r + 0.5) * self.resolution,
                               tot, float(v.max())))
        out.sort(key=lambda h: -h.weight)
        return out
