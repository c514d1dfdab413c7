"""The RGB-D camera's frame: reading SAPIEN's buffers into arrays, and which objects it can see at all."""
from __future__ import annotations

import math

import numpy as np


def read_frame(cam, shader: str, seg_lut: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb uint8 HxWx3, depth float32 HxW m (0 = nothing), seg int32 HxW scene seg ids) of the last picture."""
    color = cam.get_picture("Color")
    if shader == "minimal":  # int32 camera-space position in mm, actor id in the 4th channel
        ps = cam.get_picture("PositionSegmentation")
        depth = ps[..., 2].astype(np.float32) * np.float32(-1e-3)
        seg_raw = ps[..., 3]
    else:
        depth = (-cam.get_picture("Position")[..., 2]).astype(np.float32)
        seg_raw = cam.get_picture("Segmentation")[..., 1]
    rgb = (np.clip(color[..., :3], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    depth[~(depth > 0)] = 0.0
    ids = seg_raw.astype(np.int64)
    seg = np.zeros(ids.shape, np.int32)
    ok = ids < len(seg_lut)
    seg[ok] = seg_lut[ids[ok]]
    return rgb, depth, seg


def in_view_wedge(xyr: np.ndarray, pose: tuple[float, float, float], cull_range: float,
                  hfov_deg: float) -> np.ndarray:
    """Which objects (rows x, y, bounding radius) may be in view from ``pose``: within ``cull_range`` and
    inside the horizontal field of view widened by their radius (all of them when cull_range <= 0)."""
    if cull_range <= 0:
        return np.ones(len(xyr), dtype=bool)
    x, y, yaw = pose
    dx, dy = xyr[:, 0] - x, xyr[:, 1] - y
    dist = np.hypot(dx, dy)
    near = dist - xyr[:, 2]
    off = np.abs((np.arctan2(dy, dx) - yaw + np.pi) % (2 * np.pi) - np.pi)
    slack = np.arcsin(np.clip(xyr[:, 2] / np.maximum(dist, 1e-6), 0.0, 1.0))
    return (near < cull_range) & ((near < 0.6) | (off <= math.radians(hfov_deg) / 2 + slack + 0.15))
