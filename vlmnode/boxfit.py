"""Per-axis evidence on a known-size box's centre from one (possibly partial) view, and its fusion across views.

A view constrains the centre along a box axis only as far as it really sees that axis:
- every view gives a containment interval (the box must hold all its visible points);
- a face whose extreme is not cut by the image border or an occluder gives a point estimate:
  tier 3 (FULL) both faces seen at the full known extent, the most reliable; tier 2 (FACE) the face
  toward the camera, or a silhouette spanning enough of the size; tier 1 (WEAK) the only uncut
  silhouette of a small visible part (it may be an inner edge of a hollow shape).
A plane toward the camera is a FACE only if it looks solid and the view shows the space just in front
of it empty (given the view's free space): furniture is not solid, and the inner side of two table legs
or a chair's backrest, with the rest of the object behind the image border or an occluder, is WEAK.
Fusion intersects the intervals and, per axis, uses only the best tier present, so a partial
sighting never pulls an estimate that better sightings fixed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit

from agent.core.geometry import rot_z

TIER_NONE, TIER_WEAK, TIER_FACE, TIER_FULL = 0, 1, 2, 3


@dataclass
class FitParams:
    """Tolerances of the face rules (see VlmConfig for the documented defaults)."""
    face_tol: float = 0.02  # m, points this close to an extreme belong to that face
    full_extent_tol: float = 0.04  # m, visible extent within this of the size = both faces seen
    min_face_extent: float = 0.25  # fraction of the size a non-facing silhouette needs to count as a face
    truncated_frac: float = 0.5  # a camera-facing face with more than this share of cut pixels is not a face
    edge_tol: float = 0.01  # m, a silhouette with a cut pixel this close to its extreme is not a face
    min_face_cover: float = 0.5  # share of its outline a camera-facing plane must cover to be a solid face


@dataclass
class AxisEvidence:
    """What one view says about a box centre, per box axis (box frame = map rotated by -yaw)."""
    yaw: float  # rad
    lo: np.ndarray  # (3,) m, centre ≥ lo (containment)
    hi: np.ndarray  # (3,) m, centre ≤ hi
    est: np.ndarray  # (3,) m, point estimate (meaningful where tier > 0)
    tier: np.ndarray  # (3,) int, TIER_NONE | TIER_WEAK | TIER_FACE | TIER_FULL
    weight: np.ndarray  # (3,) reliability weight of the point estimate
    border_cut: bool = False  # the mask touches the image border
    occluded: bool = False  # part of the mask outline lies next to something nearer

    def centre_box(self) -> np.ndarray:
        """Best centre of this view alone, box frame: the estimate where there is one, else mid-interval."""
        bounded = np.isfinite(self.lo) & np.isfinite(self.hi)
        mid = np.where(bounded, (np.where(bounded, self.lo, 0.0) + np.where(bounded, self.hi, 0.0)) / 2, self.est)
        return np.where(self.tier > 0, self.est, mid)

    def centre_map(self) -> np.ndarray:
        return rot_z(self.yaw) @ self.centre_box()


def box_evidence(points: np.ndarray, truncated: np.ndarray, n_pixels: int, size, yaw: float,
                 cam_pos: np.ndarray, prm: FitParams | None = None, border_cut: bool = False,
                 occluded: bool = False, hollow_axes: tuple[int, ...] = (),
                 free_space: Callable[[np.ndarray], np.ndarray] | None = None) -> AxisEvidence:
    """Per-axis constraints on the centre of a box of known size and yaw from its visible surface points.

    `hollow_axes`: box axes along which the shape has openings (a door frame's width), where a visible
    edge may be an inner edge: there one face counts only as WEAK, both outer faces at full extent as FULL.
    A cut point at a silhouette's extreme spoils it whatever the cut's direction: beyond a border or an
    occluder the box may reach any coordinate (perspective slants its edges).
    `free_space` (vlmnode.projection.free_space_probe of the same view): when given, a plane toward the
    camera counts as the box's face (tier FACE) only where it looks solid and the view shows the space
    just in front of it empty (`_check_facing`), else at most WEAK: furniture is not solid, and behind
    the image border or an occluder a chair's seat or a desk's top may reach past the inner side of a
    leg or a backrest that faces the camera.
    """
    prm = prm or FitParams()
    size = np.asarray(size, float)
    r = rot_z(yaw)
    p = np.asarray(points, float) @ r  # map → box frame (rotation only)
    c = np.asarray(cam_pos, float) @ r
    vlo, vhi = _extent(p)
    lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
    truncated = np.asarray(truncated, bool)
    est, tier, weight = (vlo + vhi) / 2, np.zeros(3, int), np.zeros(3)
    w_px = min(1.0, n_pixels / 400.0) + 0.05
    tol = prm.face_tol
    for a in range(3):
        s, ext = size[a], vhi[a] - vlo[a]
        c_lo, c_hi = vlo[a] + s / 2, vhi[a] - s / 2  # centre if the lo / hi extreme is the box face
        if ext <= s + 2 * tol:  # otherwise the points do not fit the known size: no constraint at all
            lo[a], hi[a] = min(c_hi, c_lo) - tol, max(c_hi, c_lo) + tol
        else:
            continue
        # a face toward the camera is a plane: it stands unless mostly cut; a silhouette (side or far
        # extreme) is an outline: any cut pixel at the very extreme means the box may go on beyond it
        lo_ok = _face_ok(p[:, a], vlo[a], -1, c[a] < vlo[a], truncated, prm)
        hi_ok = _face_ok(p[:, a], vhi[a], 1, c[a] > vhi[a], truncated, prm)
        if lo_ok and hi_ok and abs(ext - s) <= prm.full_extent_tol:
            est[a], tier[a], weight[a] = (c_lo + c_hi) / 2, TIER_FULL, w_px
            continue
        lo_weak = hi_weak = False  # a facing plane the view cannot tell from an inner surface
        if free_space is not None:
            if lo_ok and c[a] < vlo[a]:
                lo_ok, lo_weak = _check_facing(p, a, -1, vlo, vhi, s, r, free_space, prm)
            if hi_ok and c[a] > vhi[a]:
                hi_ok, hi_weak = _check_facing(p, a, 1, vlo, vhi, s, r, free_space, prm)
        big = ext >= prm.min_face_extent * s  # a silhouette seen over enough of the size to be the outline
        cands = []
        if lo_ok and (c[a] < vlo[a] or big):
            cands.append((c_lo, c[a] < vlo[a], lo_weak))
        if hi_ok and (c[a] > vhi[a] or big):
            cands.append((c_hi, c[a] > vhi[a], hi_weak))
        if len(cands) == 2 and abs(cands[0][0] - cands[1][0]) > 2 * tol:
            cands = [x for x in cands if x[1]]  # they disagree: keep only a face that faces the camera
        if cands:
            t = TIER_WEAK if a in hollow_axes or all(x[2] for x in cands) else TIER_FACE
            est[a], tier[a], weight[a] = float(np.mean([x[0] for x in cands])), t, w_px
            continue
        deep = ext >= max(3 * tol, 0.1 * s)  # a far extreme needs a visible depth behind the near one
        weak = (([c_lo] if lo_ok and (c[a] <= vhi[a] or deep) else [])
                + ([c_hi] if hi_ok and (c[a] >= vlo[a] or deep) else []))
        if len(weak) == 1:  # the one uncut outline toward the camera or at the side
            est[a], tier[a], weight[a] = weak[0], TIER_WEAK, w_px
    return AxisEvidence(float(yaw), lo, hi, est, tier, weight, border_cut, occluded)


def _past_extreme(p: np.ndarray, a: int, side: int, vlo: np.ndarray, vhi: np.ndarray, s: float, r: np.ndarray,
                  free_space: Callable[[np.ndarray], np.ndarray], prm: FitParams,
                  depth: float = 0.1, n: int = 5) -> str:
    """Does the view show the space just past the `side` extreme of axis a (toward the camera) empty?

    If the box reached past a camera-facing plane (the plane being an inner surface: a leg's inner side,
    a backrest, with the rest of the object behind the image border or an occluder), it would fill a slab
    just in front of it across the visible extent of the other two axes (the box holds every visible
    point). "confirmed": the view sees through most of that slab; "refuted": the object's own surface
    shows there; "unseen": the slab lies mostly outside the image or behind nearer things.
    Seeing empty space only argues for a face a camera looks at: past an outline, a non-convex object
    (a plant's pot under its foliage) may go on where its box is empty, so outlines are never rescued.
    """
    from vlmnode.projection import SPACE_BEHIND, SPACE_EMPTY, SPACE_OBJECT, SPACE_OUT
    gap = max(2 * prm.face_tol, 0.03)
    room = s - (vhi[a] - vlo[a])  # how far the box could still reach past the extreme
    if room <= gap:
        return "confirmed"  # the visible extent is (nearly) the whole size: it cannot reach past it
    steps = (vlo[a] if side < 0 else vhi[a]) + side * np.linspace(gap, min(gap + depth, room), 3)
    others = [b for b in range(3) if b != a]
    grids = [np.linspace(vlo[b] + 0.1 * (vhi[b] - vlo[b]), vhi[b] - 0.1 * (vhi[b] - vlo[b]), n) for b in others]
    g0, g1, ga = np.meshgrid(grids[0], grids[1], steps, indexing="ij")
    q = np.zeros((g0.size, 3))
    q[:, a], q[:, others[0]], q[:, others[1]] = ga.ravel(), g0.ravel(), g1.ravel()
    st = free_space(q @ r.T)  # box → map frame
    seen = int((st != SPACE_OUT).sum())
    if seen < 0.5 * len(st):
        return "unseen"
    if (st == SPACE_OBJECT).sum() > 0.25 * seen:
        return "refuted"
    empty = int(((st == SPACE_EMPTY) | (st == SPACE_BEHIND)).sum())  # in front of a face: its face behind
    return "confirmed" if empty >= 0.5 * seen else "unseen"


def _check_facing(p: np.ndarray, a: int, side: int, vlo: np.ndarray, vhi: np.ndarray, s: float, r: np.ndarray,
                  free_space: Callable[[np.ndarray], np.ndarray], prm: FitParams) -> tuple[bool, bool]:
    """(still a face, only weak) of a camera-facing plane at the `side` extreme of axis a, given the view.

    It stands as a face only where it looks solid (covers most of its own outline: not the inner sides
    of two table legs) and the space in front of it is seen empty; it is weak when not solid or the
    space is unseen, and no face when the object itself shows in front of it. This only ever demotes.
    """
    seen = _past_extreme(p, a, side, vlo, vhi, s, r, free_space, prm)
    solid = _band_coverage(p, a, float(vlo[a] if side < 0 else vhi[a]), float(side), prm.face_tol, 8, 0.03) \
        >= prm.min_face_cover
    return seen != "refuted", seen == "unseen" or not solid


@njit(cache=True, nogil=True)
def _extent(p):  # pragma: no cover - jitted
    """(min, max) per column of N×3 points in one pass (numpy's axis-0 reductions are 4x slower here)."""
    lo, hi = p[0].copy(), p[0].copy()
    for j in range(1, p.shape[0]):
        for a in range(3):
            v = p[j, a]
            if v != v:  # NaN, as numpy: it spreads
                lo[a] = hi[a] = v
            elif v < lo[a]:
                lo[a] = v
            elif v > hi[a]:
                hi[a] = v
    return lo, hi


@njit(cache=True, nogil=True)
def _band_coverage(p, a, extreme, side, tol, n, cell):  # pragma: no cover - jitted
    """Share of an (up to) n×n grid of `cell` m over the bounding box of the other two coordinates of the points
    within `tol` of the `side` extreme of axis a that holds one of them (NaN when none is)."""
    b0, b1 = (1, 2) if a == 0 else ((0, 2) if a == 1 else (0, 1))
    lo0 = lo1 = np.inf
    hi0 = hi1 = -np.inf
    m = 0
    for j in range(p.shape[0]):
        if (p[j, a] - extreme) * side >= -tol:
            m += 1
            lo0, hi0 = min(lo0, p[j, b0]), max(hi0, p[j, b0])
            lo1, hi1 = min(lo1, p[j, b1]), max(hi1, p[j, b1])
    if m == 0:
        return np.nan
    k0 = int(min(max(np.ceil((hi0 - lo0) / cell), 1.0), n))
    k1 = int(min(max(np.ceil((hi1 - lo1) / cell), 1.0), n))
    d0, d1 = max(hi0 - lo0, 1e-9), max(hi1 - lo1, 1e-9)
    hit = np.zeros(k0 * k1, np.bool_)
    for j in range(p.shape[0]):
        if (p[j, a] - extreme) * side >= -tol:
            i0 = min(int((p[j, b0] - lo0) / d0 * k0), k0 - 1)
            i1 = min(int((p[j, b1] - lo1) / d1 * k1), k1 - 1)
            hit[i0 * k1 + i1] = True
    return float(hit.sum()) / float(k0 * k1)


@njit(cache=True, nogil=True)
def _band_cut(x, extreme, side, tol, truncated):  # pragma: no cover - jitted
    """(points within `tol` of the `side` extreme of x, how many of them are cut)."""
    m = c = 0
    for j in range(x.shape[0]):
        if (x[j] - extreme) * side >= -tol:
            m += 1
            if truncated[j]:
                c += 1
    return m, c


def _face_ok(x: np.ndarray, extreme: float, side: int, facing: bool, truncated: np.ndarray,
             prm: FitParams) -> bool:
    """Is this extreme of the visible points a real face of the box (not an outline cut by border/occluder)?"""
    m, c = _band_cut(x, float(extreme), float(side), prm.face_tol if facing else prm.edge_tol, truncated)
    if m == 0:
        return False
    if facing:
        return not c / m > prm.truncated_frac
    return c == 0


# ---------------------------------------------------------------- fusion across views
@dataclass
class AxisFusion:
    """Fused per-axis state of one object: interval intersection and the point estimates kept."""
    yaw: float
    lo: np.ndarray  # (3,) m
    hi: np.ndarray  # (3,) m
    est: np.ndarray  # (n, 3) m, point estimates of the views kept
    tier: np.ndarray  # (n, 3) int
    weight: np.ndarray  # (n, 3)

    @staticmethod
    def start(ev: AxisEvidence) -> "AxisFusion":
        return AxisFusion(ev.yaw, ev.lo.copy(), ev.hi.copy(), ev.est[None].copy(), ev.tier[None].copy(),
                          ev.weight[None].copy())

    def add(self, ev: AxisEvidence, keep: int = 30, move_tol: float = 0.1, yaw_tol: float = 0.05) -> bool:
        """Fold one view in; returns True when the view contradicts memory (object moved) and restarted it."""
        dyaw = abs(math.remainder(ev.yaw - self.yaw, 2 * math.pi))
        new_lo, new_hi = np.maximum(self.lo, ev.lo), np.minimum(self.hi, ev.hi)
        cur, cur_tier = self.estimate()
        full_now = (ev.tier == TIER_FULL) & (cur_tier == TIER_FULL)
        if (dyaw > yaw_tol or np.any(new_lo > new_hi + move_tol)
                or np.any(full_now & (np.abs(ev.est - cur) > move_tol))):
            self.__dict__.update(AxisFusion.start(ev).__dict__)
            return True
        self.lo, self.hi = np.minimum(new_lo, new_hi), np.maximum(new_lo, new_hi)
        if np.any(ev.tier > 0):
            self.est = np.vstack([self.est, ev.est])[-keep:]
            self.tier = np.vstack([self.tier, ev.tier])[-keep:]
            self.weight = np.vstack([self.weight, ev.weight])[-keep:]
        return False

    def estimate(self, tol: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
        """(centre in the box frame, tier used per axis): best tier consistent with the interval, else mid.

        Kept until the state arrays are replaced (``add`` replaces them): one fuse asks for it 3 times."""
        key = (self.lo, self.hi, self.est, self.tier, self.weight)
        memo = self.__dict__.get("_memo")
        if memo is not None and memo[1] == tol and all(a is b for a, b in zip(memo[0], key)):
            return memo[2].copy(), memo[3].copy()
        out, used = self._estimate(tol)
        self.__dict__["_memo"] = (key, tol, out, used)  # holds the arrays: their ids cannot be reused
        return out.copy(), used.copy()

    def _estimate(self, tol: float) -> tuple[np.ndarray, np.ndarray]:
        out, used = np.zeros(3), np.zeros(3, int)
        for a in range(3):
            lo, hi = self.lo[a], self.hi[a]
            e, t, w = self.est[:, a], self.tier[:, a], self.weight[:, a]
            ok = (t > 0) & (e >= lo - tol) & (e <= hi + tol)
            if ok.any():
                best = int(t[ok].max())
                sel = ok & (t == best)
                v = (float(np.average(e[sel], weights=w[sel] + 1e-9)) if best == TIER_FULL
                     else _weighted_median(e[sel], w[sel] + 1e-9))
                out[a], used[a] = min(max(v, lo), hi), best
            elif np.isfinite(lo) and np.isfinite(hi):
                out[a] = (lo + hi) / 2
            else:  # no interval on this axis (points did not fit the size): last view's middle
                out[a] = float(e[-1])
        return out, used

    def centre_map(self) -> np.ndarray:
        return rot_z(self.yaw) @ self.estimate()[0]

    def spread(self) -> np.ndarray:
        """(3,) m, half-width of what is still possible per axis: ~0 where a face fixed it."""
        _, used = self.estimate()
        width = np.where(np.isfinite(self.hi - self.lo), (self.hi - self.lo) / 2, np.inf)
        return np.where(used == TIER_FULL, 0.01, np.where(used >= TIER_FACE, np.minimum(width, 0.03), width))

    def localised(self, max_spread: float = 0.05) -> bool:
        """Every axis fixed by a face or squeezed by the intervals to within max_spread."""
        return bool(np.all(self.spread() <= max_spread))

    def state(self) -> dict:
        f = lambda a: [None if not np.isfinite(v) else round(float(v), 5) for v in np.ravel(a)]  # noqa: E731
        return {"yaw": self.yaw, "lo": f(self.lo), "hi": f(self.hi), "est": np.round(self.est, 5).tolist(),
                "tier": self.tier.tolist(), "weight": np.round(self.weight, 4).tolist()}

    @staticmethod
    def from_state(d: dict) -> "AxisFusion":
        g = lambda a, inf: np.array([inf if v is None else float(v) for v in a])  # noqa: E731
        return AxisFusion(float(d["yaw"]), g(d["lo"], -np.inf), g(d["hi"], np.inf),
                          np.asarray(d["est"], float).reshape(-1, 3), np.asarray(d["tier"], int).reshape(-1, 3),
                          np.asarray(d["weight"], float).reshape(-1, 3))


def _weighted_median(v: np.ndarray, w: np.ndarray) -> float:
    i = np.argsort(v)
    cw = np.cumsum(w[i])
    return float(v[i][np.searchsorted(cw, cw[-1] / 2)])
