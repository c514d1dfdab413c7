"""Sensor validation for the VLMNode: camera_info, image encodings and sizes, depth units, positions.

A sensor message that fails a check raises SensorError with a stable `reason` key (counted on
/vlm/status) and a human detail; nothing here touches node state, so the checks are testable alone.
Why: one bad camera_info (a 1e-300 focal length, a matrix for another resolution) must never move
an object in memory, and a wrong encoding must not stop perception silently.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from agent.core.msgs import image_to_array

COLOUR_ENCODINGS = ("rgb8", "bgr8")
DEPTH_ENCODINGS = ("32FC1", "16UC1")  # metres / millimetres
SEG_ENCODINGS = ("32SC1",)


class SensorError(ValueError):
    """A rejected sensor message: `reason` is the counter key, the message says why."""

    def __init__(self, reason: str, detail: str):
        super().__init__(detail)
        self.reason = reason


@dataclass(frozen=True)
class CameraModelInfo:
    """A camera_info that passed every check: 3×3 K and the image size it is for."""
    k: np.ndarray  # 3×3 intrinsics, px
    height: int  # px
    width: int  # px

    @property
    def size(self) -> tuple[int, int]:
        return (self.height, self.width)


def check_camera_info(msg: Any, focal_range: tuple[float, float], max_px: int) -> CameraModelInfo:
    """K has 9 finite entries, last row (0, 0, 1), fx, fy inside `focal_range` px, the principal point
    inside a width×height image of at most `max_px` per side. Raises SensorError otherwise."""
    try:
        k = np.asarray(msg.k, float).reshape(-1)
        h, w = int(msg.height), int(msg.width)
    except (TypeError, ValueError, AttributeError) as e:
        raise SensorError("info_malformed", f"camera_info is not usable: {e}") from None
    if k.size != 9:
        raise SensorError("info_k_shape", f"camera_info K has {k.size} entries, want 9 (3×3)")
    if not np.all(np.isfinite(k)):
        raise SensorError("info_k_nonfinite", f"camera_info K has non-finite entries {k.tolist()}")
    if abs(k[6]) > 1e-9 or abs(k[7]) > 1e-9 or abs(k[8] - 1.0) > 1e-9:
        raise SensorError("info_k_shape", f"camera_info K's last row must be (0, 0, 1), got {k[6:].tolist()}")
    lo, hi = focal_range
    fx, fy, cx, cy = float(k[0]), float(k[4]), float(k[2]), float(k[5])
    if not (lo <= fx <= hi and lo <= fy <= hi):
        raise SensorError("info_focal", f"camera_info focal lengths fx={fx:g}, fy={fy:g} px outside [{lo:g}, {hi:g}]")
    if not (0 < w <= max_px and 0 < h <= max_px):
        raise SensorError("info_size", f"camera_info size {w}×{h} px outside 1..{max_px}")
    if not (0.0 <= cx <= w and 0.0 <= cy <= h):
        raise SensorError("info_principal_point",
                          f"camera_info principal point ({cx:g}, {cy:g}) outside the {w}×{h} image")
    return CameraModelInfo(k=k.reshape(3, 3), height=h, width=w)


def _sized(msg: Any, kind: str, max_px: int) -> np.ndarray:
    try:
        h, w = int(msg.height), int(msg.width)
    except (TypeError, ValueError, AttributeError) as e:
        raise SensorError(f"{kind}_malformed", f"{kind} image header unusable: {e}") from None
    if not (0 < w <= max_px and 0 < h <= max_px):
        raise SensorError(f"{kind}_size", f"{kind} image size {w}×{h} px outside 1..{max_px}")
    try:
        return image_to_array(msg)
    except (ValueError, TypeError, AttributeError) as e:
        raise SensorError(f"{kind}_malformed", f"malformed {kind} image: {e}") from None


def colour_array(msg: Any, max_px: int) -> np.ndarray:
    """H×W×3 uint8 RGB from an rgb8 or bgr8 image (bgr8 is reordered)."""
    if getattr(msg, "encoding", None) not in COLOUR_ENCODINGS:
        raise SensorError("rgb_encoding", f"colour image encoding {getattr(msg, 'encoding', None)!r} "
                                          f"not one of {', '.join(COLOUR_ENCODINGS)}")
    arr = _sized(msg, "rgb", max_px)
    return np.ascontiguousarray(arr[..., ::-1]) if msg.encoding == "bgr8" else arr


def depth_array(msg: Any, max_px: int) -> tuple[np.ndarray, int]:
    """H×W float32 metres from 32FC1 (m) or 16UC1 (mm); NaN, -inf and negative values become 0 (no
    return). Returns (depth, number of values repaired). The message's own buffer is never written."""
    if getattr(msg, "encoding", None) not in DEPTH_ENCODINGS:
        raise SensorError("depth_encoding", f"depth image encoding {getattr(msg, 'encoding', None)!r} "
                                            f"not one of {', '.join(DEPTH_ENCODINGS)}")
    arr = _sized(msg, "depth", max_px)
    if msg.encoding == "16UC1":
        return arr.astype(np.float32) * np.float32(0.001), 0
    bad = np.isnan(arr) | (arr < 0)
    n = int(np.count_nonzero(bad))
    if n:
        arr = arr.copy()
        arr[bad] = 0.0
    return arr, n


def seg_array(msg: Any, max_px: int) -> np.ndarray:
    """H×W int32 segmentation ids (oracle perception only)."""
    if getattr(msg, "encoding", None) not in SEG_ENCODINGS:
        raise SensorError("seg_encoding", f"segmentation encoding {getattr(msg, 'encoding', None)!r} is not 32SC1")
    return _sized(msg, "seg", max_px)


def position_problem(pos: Any, bound_xy: float, bound_z: tuple[float, float]) -> str | None:
    """None when `pos` is a finite map-frame point inside the building's bounds, else the reason key
    ("position_nonfinite" / "position_out_of_bounds")."""
    try:
        p = np.asarray(pos, float).reshape(-1)
    except (TypeError, ValueError):
        return "position_nonfinite"
    if p.size < 3 or not np.all(np.isfinite(p[:3])):
        return "position_nonfinite"
    if abs(p[0]) > bound_xy or abs(p[1]) > bound_xy or not (bound_z[0] <= p[2] <= bound_z[1]):
        return "position_out_of_bounds"
    return None


def finite_size(size: Any, limit: float) -> bool:
    """An object extent: None (unknown) or three finite values in [0, limit] m."""
    if size is None:
        return True
    try:
        s = np.asarray(size, float).reshape(-1)
    except (TypeError, ValueError):
        return False
    return s.size == 3 and bool(np.all(np.isfinite(s))) and bool(np.all((s >= 0) & (s <= limit)))


def finite_or_none(v: float | None) -> float | None:
    return None if v is None or not math.isfinite(v) else float(v)
