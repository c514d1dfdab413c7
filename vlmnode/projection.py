"""Back-projection of masks through depth, K and TF (thesis eq. 3.5) and box-centre recovery."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from agent.core.geometry import transform_points


def valid_depth(depth: np.ndarray, max_depth: float) -> np.ndarray:
    """Mask of pixels with a usable return (finite, > 0, <= max_depth)."""
    return np.isfinite(depth) & (depth > 0) & (depth <= max_depth)


def backproject(u: np.ndarray, v: np.ndarray, d: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Optical-frame points p = d · K⁻¹ [u v 1]ᵀ for pixel centres (u, v) with depth d (N×3)."""
    k = np.asarray(k, float).reshape(3, 3)
    fx, fy, cx, cy, s = k[0, 0], k[1, 1], k[0, 2], k[1, 2], k[0, 1]
    y = (v - cy) / fy
    x = (u - cx - s * y) / fx
    return np.stack([x * d, y * d, d], axis=-1)


def project(k: np.ndarray, pts_cam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel coordinates (N×2, pixel-centre convention of `backproject`) and depth of optical-frame points."""
    k = np.asarray(k, float).reshape(3, 3)
    z = pts_cam[:, 2]
    zs = np.where(np.abs(z) < 1e-9, 1e-9, z)
    uvw = pts_cam @ k.T
    return uvw[:, :2] / zs[:, None], z


@dataclass
class MaskCloud:
    """The 3-D points of one mask, in the map frame, with which of them lie on a truncated edge."""
    points: np.ndarray  # N×3 map-frame points
    truncated: np.ndarray  # N bool: pixel on the image border or next to a nearer occluder
    n_pixels: int  # mask pixels with valid depth
    border_cut: bool = False  # the mask touches the image border
    occluded: bool = False  # some of its outline lies next to something nearer (not its support)


SPACE_OUT, SPACE_HIDDEN, SPACE_EMPTY, SPACE_OBJECT, SPACE_BEHIND = -1, 0, 1, 2, 3


def free_space_probe(mask: np.ndarray, depth: np.ndarray, k: np.ndarray, t_map_cam: np.ndarray,
                     max_depth: float, tol: float = 0.03, pixel_offset: float = 0.0):
    """What one view says about map points: a callable points (N×3) → status per point.

    SPACE_OUT: behind the camera or outside the image (the view says nothing); SPACE_HIDDEN: its pixel
    returns something nearer (it may be occupied); SPACE_EMPTY: its pixel sees past it to something
    else, or something else right at it; SPACE_OBJECT: the object's own mask returns right at it;
    SPACE_BEHIND: the point is empty, but its pixel sees the object itself farther away.
    """
    h, w = depth.shape
    t_cam_map = np.linalg.inv(np.asarray(t_map_cam, float))

    def probe(pts: np.ndarray) -> np.ndarray:
        pc = transform_points(t_cam_map, np.asarray(pts, float).reshape(-1, 3))
        uv, z = project(k, pc)
        u = np.round(uv[:, 0] - pixel_offset).astype(int)
        v = np.round(uv[:, 1] - pixel_offset).astype(int)
        inside = (z > 0.05) & (u >= 0) & (u < w) & (v >= 0) & (v < h)
        out = np.full(len(pc), SPACE_OUT, int)
        ui, vi, zi = u[inside], v[inside], z[inside]
        d = depth[vi, ui].astype(float)
        d = np.where(valid_depth(d, max_depth), d, np.inf)  # no return: nothing up to the sensing range
        own = mask[vi, ui]
        st = np.where(d < zi - tol, SPACE_HIDDEN,
                      np.where(own, np.where(d <= zi + tol, SPACE_OBJECT, SPACE_BEHIND), SPACE_EMPTY))
        out[inside] = st
        return out
    return probe


def pixel_heights(depth: np.ndarray, k: np.ndarray, t_map_cam: np.ndarray, pixel_offset: float = 0.0) -> np.ndarray:
    """Map-frame z of every pixel's depth return (NaN where there is none): tells a support from an occluder.

    The z row of `backproject` then T, factored per row and column (no H×W×3 cloud: 6x faster)."""
    h, w = depth.shape
    k = np.asarray(k, float).reshape(3, 3)
    fx, fy, cx, cy, s = k[0, 0], k[1, 1], k[0, 2], k[1, 2], k[0, 1]
    a, b, c = (float(v) for v in t_map_cam[2, :3])
    y = (np.arange(h, dtype=float) + pixel_offset - cy) / fy  # per row
    x = (np.arange(w, dtype=float) + pixel_offset - cx) / fx  # per column, before the skew term
    ray = (a * x)[None, :] + ((b - a * s / fx) * y + c)[:, None]  # z per unit depth
    d = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan).astype(float)
    return d * ray + float(t_map_cam[2, 3])


@njit(cache=True, nogil=True)
def _cut_pixels(mask, depth, heights, use_h, occl_tol, contact_tol,  # pragma: no cover - jitted
                e_right, e_left, e_bottom, e_top):
    """Per mask pixel, bits 0-3 (right, left, down, up): the outline is cut by the image border; bits 4-7:
    by something nearer. `depth` as sensed (non-finite or <= 0: no return, taken as infinitely far).
    Returns (bits H×W uint8, any border cut, any occlusion cut)."""
    H, W = mask.shape
    zmin = np.inf
    if use_h:
        for y in range(H):
            for x in range(W):
                if mask[y, x] and np.isfinite(heights[y, x]) and heights[y, x] < zmin:
                    zmin = heights[y, x]
        use_h = np.isfinite(zmin)
    bits = np.zeros((H, W), np.uint8)
    any_b = any_o = False
    dys = (0, 0, 1, -1)
    dxs = (1, -1, 0, 0)
    for y in range(H):
        for x in range(W):
            if not mask[y, x]:
                continue
            b = 0
            if x == W - 1 and e_right:
                b |= 1
            if x == 0 and e_left:
                b |= 2
            if y == H - 1 and e_bottom:
                b |= 4
            if y == 0 and e_top:
                b |= 8
            dd = np.float64(depth[y, x])
            if not (np.isfinite(dd) and dd > 0):
                dd = np.inf
            for i in range(4):
                dy, dx = dys[i], dxs[i]
                ny, nx = y + dy, x + dx
                inside = 0 <= ny < H and 0 <= nx < W
                if inside and mask[ny, nx]:
                    continue  # the neighbour is the object itself
                nb_d = np.inf
                if inside:
                    nb_d = np.float64(depth[ny, nx])
                    if not (np.isfinite(nb_d) and nb_d > 0):
                        nb_d = np.inf
                py, px = y - dy, x - dx  # the pixel inside, behind this one
                inner = dd
                if 0 <= py < H and 0 <= px < W and mask[py, px]:
                    inner = np.float64(depth[py, px])
                    if not (np.isfinite(inner) and inner > 0):
                        inner = np.inf
                cont = 2 * dd - inner if np.isfinite(inner) else dd
                if not nb_d < min(dd, cont) - occl_tol:
                    continue
                if dy == 1 and use_h and inside:  # the neighbour below: a support surface is not an occluder
                    h = heights[y, x]
                    if abs(heights[ny, nx] - h) <= contact_tol and h <= zmin + contact_tol:
                        continue
                b |= 16 << i
            bits[y, x] = b
            any_b |= (b & 15) != 0
            any_o |= b >= 16
    return bits, any_b, any_o


@njit(cache=True, nogil=True)
def _grown_bits(bits, mask):  # pragma: no cover - jitted
    """Each bit grown by one pixel (4-neighbourhood), kept inside ``mask``."""
    H, W = mask.shape
    out = np.zeros_like(bits)
    for y in range(H):
        for x in range(W):
            if mask[y, x]:
                v = bits[y, x]
                if y > 0:
                    v |= bits[y - 1, x]
                if y < H - 1:
                    v |= bits[y + 1, x]
                if x > 0:
                    v |= bits[y, x - 1]
                if x < W - 1:
                    v |= bits[y, x + 1]
                out[y, x] = v
    return out


def cut_edges(mask: np.ndarray, depth: np.ndarray, occl_tol: float = 0.05, heights: np.ndarray | None = None,
              contact_tol: float = 0.03, edges: tuple[bool, bool, bool, bool] = (True, True, True, True)
              ) -> tuple[np.ndarray, bool, bool]:
    """Where the mask's outline is cut, i.e. in which image directions the object may go on unseen:
    (H×W uint8 bits per pixel: 0-3 cut by the image border, 4-7 by an occluder, each for right, left,
    down, up; grown by one pixel so the extreme points next to a cut are caught too, kept inside the mask;
    any border cut; any occlusion cut).

    An outline pixel is occluded when the pixel beside it, outside the mask, is nearer by more than
    `occl_tol` than both it and the mask's surface continued by one pixel, unless (with `heights`) that
    neighbour lies below it in the image at the height of the object's lowest visible points: the floor
    or table it stands on, not something hiding it. `edges` (right, left, bottom, top): which sides of
    the array are the image border (False for the inner sides of a crop).
    """
    mask = np.ascontiguousarray(mask, dtype=np.bool_)
    use_h = heights is not None
    h = np.ascontiguousarray(heights, dtype=np.float64) if use_h else np.zeros((1, 1))
    bits, any_b, any_o = _cut_pixels(mask, np.ascontiguousarray(depth), h, use_h, float(occl_tol),
                                     float(contact_tol), *(bool(e) for e in edges))
    return _grown_bits(bits, mask), bool(any_b), bool(any_o)


def mask_cloud(mask: np.ndarray, depth: np.ndarray, k: np.ndarray, t_map_cam: np.ndarray,
               max_depth: float, stride: int = 1, pixel_offset: float = 0.0,
               heights: np.ndarray | None = None, occl_tol: float = 0.05) -> MaskCloud:
    """Back-project a boolean mask through depth and K, then through T_camera→map."""
    h, w = mask.shape
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if not len(rows):
        return MaskCloud(np.zeros((0, 3)), np.zeros(0, bool), 0)
    # work on the mask's bounding box plus a margin (whole-image passes per detection are slow)
    v0, v1, u0, u1 = max(rows[0] - 2, 0), min(rows[-1] + 3, h), max(cols[0] - 2, 0), min(cols[-1] + 3, w)
    crop = (slice(v0, v1), slice(u0, u1))
    m, dep = mask[crop], depth[crop]
    bits, border_cut, occluded = cut_edges(m, dep, occl_tol, None if heights is None else heights[crop],
                                           edges=(u1 == w, u0 == 0, v1 == h, v0 == 0))
    trunc = bits != 0
    ok = m & valid_depth(dep, max_depth)
    vs, us = np.nonzero(ok)
    n = len(vs)
    if stride > 1 and n:
        keep = (((vs + v0) % stride) == 0) & (((us + u0) % stride) == 0) | trunc[vs, us]
        vs, us = vs[keep], us[keep]
    d = dep[vs, us].astype(float)
    pts = backproject(us + u0 + pixel_offset, vs + v0 + pixel_offset, d, k)
    return MaskCloud(transform_points(t_map_cam, pts), trunc[vs, us], n, border_cut, occluded)


def robust_centroid(pts: np.ndarray) -> np.ndarray:
    """Component-wise median: the centre of the visible surface, robust to stray pixels."""
    return np.median(pts, axis=0)


def depth_inliers(pts: np.ndarray, cam_pos: np.ndarray, spread: float = 0.6) -> np.ndarray:
    """Keep points whose range is within `spread` m (or 3 MAD) of the median range (drops mask leaks)."""
    if len(pts) < 5:
        return np.ones(len(pts), bool)
    r = np.linalg.norm(pts - cam_pos, axis=1)
    med = np.median(r)
    mad = np.median(np.abs(r - med))
    return np.abs(r - med) <= max(spread, 3.0 * 1.4826 * mad)


def box_centre_known_size(cloud: MaskCloud, size, yaw: float, cam_pos: np.ndarray,
                          tol: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Centre of a box of known size and yaw from its visible surface points (one view).

    Returns (map-frame centre, per box axis quality in [0, 1]: the evidence tier / 3, 1 = both faces seen).
    See `vlmnode.boxfit` for the rules; extremes cut by the border or an occluder are not trusted.
    """
    from vlmnode.boxfit import FitParams, box_evidence
    ev = box_evidence(cloud.points, cloud.truncated, cloud.n_pixels, size, yaw, cam_pos, FitParams(face_tol=tol))
    return ev.centre_map(), ev.tier / 3.0


def aabb(pts: np.ndarray, lo_pct: float = 1.0, hi_pct: float = 99.0) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned box (centre, size) of a point cloud with trimmed extremes."""
    lo = np.percentile(pts, lo_pct, axis=0)
    hi = np.percentile(pts, hi_pct, axis=0)
    return (lo + hi) / 2.0, hi - lo


def mask_bbox(mask: np.ndarray) -> list[int]:
    """[u0, v0, u1, v1] pixel bounds (inclusive) of a non-empty mask."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))  # 10x np.nonzero's speed
    return [int(cols[0]), int(rows[0]), int(cols[-1]), int(rows[-1])]
