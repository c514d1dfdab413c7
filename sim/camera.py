"""The RGB-D camera's frame: reading SAPIEN's buffers into arrays, and which objects it can see at all."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from agent.core.geometry import wrap


@njit(cache=True, nogil=True)
def _depth_seg(ps, lut):  # pragma: no cover - jitted
    """The minimal shader's position/segmentation buffer: depth m (0 = nothing) and seg ids via ``lut``."""
    H, W = ps.shape[0], ps.shape[1]
    depth = np.empty((H, W), np.float32)
    seg = np.zeros((H, W), np.int32)
    n = lut.shape[0]
    for r in range(H):
        for c in range(W):
            d = np.float32(ps[r, c, 2]) * np.float32(-1e-3)
            depth[r, c] = d if d > 0 else np.float32(0.0)
            i = ps[r, c, 3]
            if 0 <= i < n:
                seg[r, c] = lut[i]
    return depth, seg


@njit(cache=True, nogil=True)
def _rgb_of_rgba(color):  # pragma: no cover - jitted
    """The RGB channels of an 8-bit RGBA picture, contiguous (numpy's strided 4->3 copy is 10x slower)."""
    H, W = color.shape[0], color.shape[1]
    rgb = np.empty((H, W, 3), np.uint8)
    for r in range(H):
        for c in range(W):
            rgb[r, c, 0] = color[r, c, 0]
            rgb[r, c, 1] = color[r, c, 1]
            rgb[r, c, 2] = color[r, c, 2]
    return rgb


def _rgb8(color: np.ndarray) -> np.ndarray:
    """Float colour (0..1, NaN = 0) to uint8 in float32 maths (only when the Color picture is not 8-bit)."""
    v = np.clip(np.nan_to_num(np.asarray(color[..., :3], np.float32), nan=0.0), 0.0, 1.0)
    return (v * np.float32(255.0) + np.float32(0.5)).astype(np.uint8)


def read_frame(cam, shader: str, seg_lut: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb uint8 HxWx3, depth float32 HxW m (0 = nothing), seg int32 HxW scene seg ids) of the last picture."""
    color = cam.get_picture("Color")  # uint8 RGBA when the world asked for COLOR_FORMAT, else float32
    rgb = _rgb_of_rgba(color) if color.dtype == np.uint8 else _rgb8(color)
    if shader in ("lean", "minimal"):  # int32 camera-space position in mm, actor id in the 4th channel
        depth, seg = _depth_seg(cam.get_picture("PositionSegmentation"), seg_lut)
        return rgb, depth, seg
    depth = (-cam.get_picture("Position")[..., 2]).astype(np.float32)
    seg_raw = cam.get_picture("Segmentation")[..., 1]
    depth[~(depth > 0)] = 0.0
    ids = seg_raw.astype(np.int64)
    seg = np.zeros(ids.shape, np.int32)
    ok = ids < len(seg_lut)
    seg[ok] = seg_lut[ids[ok]]
    return rgb, depth, seg


def view_change(last: tuple[float, float, float], pose: tuple[float, float, float], move_m: float,
                turn_deg: float) -> float:
    """How much new view the camera's motion from ``last`` to ``pose`` (x m, y m, yaw rad) makes: travel in
    units of ``move_m`` plus turn in units of ``turn_deg`` (>= 1: worth a new frame; SimConfig.camera_*)."""
    turn = abs(wrap(pose[2] - last[2]))
    return math.hypot(pose[0] - last[0], pose[1] - last[1]) / move_m + math.degrees(turn) / turn_deg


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
