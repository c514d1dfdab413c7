"""Back-projection of masks through depth, K and TF (thesis eq. 3.5) and box-centre recovery."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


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


def transform_points(t: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply a 4x4 transform to N×3 points."""
    return pts @ t[:3, :3].T + t[:3, 3]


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


def truncated_edge(mask: np.ndarray, depth: np.ndarray, occl_tol: float = 0.05) -> np.ndarray:
    """Mask pixels whose outline is cut by the image border or by something nearer (occlusion)."""
    h, w = mask.shape
    out = np.zeros_like(mask)
    out[0, :] |= mask[0, :]
    out[-1, :] |= mask[-1, :]
    out[:, 0] |= mask[:, 0]
    out[:, -1] |= mask[:, -1]
    d = np.where(np.isfinite(depth) & (depth > 0), depth, np.inf)
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        nb_mask = np.zeros_like(mask)
        nb_d = np.full(d.shape, np.inf)
        ys = slice(max(dy, 0), h + min(dy, 0))
        yd = slice(max(-dy, 0), h + min(-dy, 0))
        xs = slice(max(dx, 0), w + min(dx, 0))
        xd = slice(max(-dx, 0), w + min(-dx, 0))
        nb_mask[yd, xd] = mask[ys, xs]
        nb_d[yd, xd] = d[ys, xs]
        out |= mask & ~nb_mask & (nb_d < d - occl_tol)
    # grow by one pixel inside the mask so the extreme points near the cut are caught
    grown = out.copy()
    grown[1:, :] |= out[:-1, :]
    grown[:-1, :] |= out[1:, :]
    grown[:, 1:] |= out[:, :-1]
    grown[:, :-1] |= out[:, 1:]
    return grown & mask


def mask_cloud(mask: np.ndarray, depth: np.ndarray, k: np.ndarray, t_map_cam: np.ndarray,
               max_depth: float, stride: int = 1, pixel_offset: float = 0.0) -> MaskCloud:
    """Back-project a boolean mask through depth and K, then through T_camera→map."""
    ok = mask & valid_depth(depth, max_depth)
    trunc = truncated_edge(mask, depth)
    vs, us = np.nonzero(ok)
    n = len(vs)
    if stride > 1 and n:
        keep = ((vs % stride) == 0) & ((us % stride) == 0) | trunc[vs, us]
        vs, us = vs[keep], us[keep]
    d = depth[vs, us].astype(float)
    pts = backproject(us + pixel_offset, vs + pixel_offset, d, k)
    return MaskCloud(transform_points(t_map_cam, pts), trunc[vs, us], n)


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


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def box_centre_known_size(cloud: MaskCloud, size, yaw: float, cam_pos: np.ndarray,
                          tol: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Centre of a box of known size and yaw from its visible surface points.

    Along each box axis the face toward the camera is seen at its true coordinate, so the
    centre is that extreme plus/minus half the size; extremes cut by the border or an
    occluder are not trusted. Returns (centre, per-axis quality of the box axes in [0, 1]).
    """
    size = np.asarray(size, float)
    r = _rot_z(yaw)
    p = cloud.points @ r  # into the box frame (rotation only)
    c = cam_pos @ r
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre = np.zeros(3)
    good = np.zeros(3)
    for a in range(3):
        near_lo = p[:, a] <= lo[a] + tol
        near_hi = p[:, a] >= hi[a] - tol
        lo_ok = not cloud.truncated[near_lo].mean() > 0.5
        hi_ok = not cloud.truncated[near_hi].mean() > 0.5
        c_lo, c_hi = lo[a] + size[a] / 2, hi[a] - size[a] / 2
        if c[a] < lo[a]:
            choice = [c_lo] if lo_ok else ([c_hi] if hi_ok else [])
        elif c[a] > hi[a]:
            choice = [c_hi] if hi_ok else ([c_lo] if lo_ok else [])
        else:
            choice = [v for v, ok in ((c_lo, lo_ok), (c_hi, hi_ok)) if ok]
        if choice:
            centre[a] = float(np.mean(choice))
            good[a] = 1.0 if len(choice) == 1 or abs(choice[0] - choice[1]) < 2 * tol else 0.3
        else:  # both ends cut: the visible middle is the best guess
            centre[a] = 0.5 * (lo[a] + hi[a])
    return r @ centre, good


def aabb(pts: np.ndarray, lo_pct: float = 1.0, hi_pct: float = 99.0) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned box (centre, size) of a point cloud with trimmed extremes."""
    lo = np.percentile(pts, lo_pct, axis=0)
    hi = np.percentile(pts, hi_pct, axis=0)
    return (lo + hi) / 2.0, hi - lo


def mask_bbox(mask: np.ndarray) -> list[int]:
    """[u0, v0, u1, v1] pixel bounds (inclusive) of a non-empty mask."""
    vs, us = np.nonzero(mask)
    return [int(us.min()), int(vs.min()), int(us.max()), int(vs.max())]
