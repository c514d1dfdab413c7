"""The colour camera's mount and field of view as the TEN learns them at run time (TF + camera_info).

Search decisions that depend on what the camera can see -- how far from a table to stand so its top is in
the picture -- take the camera's height, pitch and view angles from here, never from a constant: the
mount is whatever ``base_link -> camera_link`` says (the sim's ``SimConfig.cam_z`` / ``cam_pitch_deg``,
a real robot's URDF) and the angles follow from the intrinsics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraMount:
    """Camera height above the floor (m), pitch (rad, + = down) and the view's half angles (rad)."""
    z: float          # m, optical centre above base_link (base_link is on the floor)
    pitch: float      # rad, optical axis below the horizon
    half_up: float    # rad, from the optical axis to the top image edge
    half_down: float  # rad, from the optical axis to the bottom image edge
    half_h: float     # rad, from the optical axis to the left / right image edge
    f: float          # px, vertical focal length (pixel size of things)

    @classmethod
    def from_model(cls, T_base_cam: np.ndarray, K: np.ndarray, width: int, height: int) -> "CameraMount | None":
        """From ``base_link -> camera_link`` (4x4, optical frame: z forward, y down) and the 3x3 intrinsics;
        None when they do not describe a camera (non-finite, no focal length, no image)."""
        T, K = np.asarray(T_base_cam, float), np.asarray(K, float)
        if T.shape != (4, 4) or K.shape != (3, 3) or not (np.all(np.isfinite(T)) and np.all(np.isfinite(K))):
            return None
        fx, fy, cx, cy = float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2])
        if fx <= 0 or fy <= 0 or width <= 0 or height <= 0:
            return None
        fwd = T[:3, 2] / max(float(np.linalg.norm(T[:3, 2])), 1e-9)
        pitch = math.asin(max(-1.0, min(1.0, -float(fwd[2]))))
        half_up = math.atan2(cy + 0.5, fy)
        half_down = math.atan2(height - cy - 0.5, fy)
        half_h = math.atan2(max(cx + 0.5, width - cx - 0.5), fx)
        return cls(float(T[2, 3]), pitch, half_up, half_down, half_h, fy)

    @property
    def top_elevation(self) -> float:
        """rad above the horizon the top image edge reaches (negative: the whole picture looks down)."""
        return self.half_up - self.pitch

    @property
    def bottom_depression(self) -> float:
        """rad below the horizon the bottom image edge reaches."""
        return self.half_down + self.pitch

    def floor_from(self) -> float:
        """m ahead of the camera where the floor enters the bottom of the picture (inf when it never does)."""
        a = self.bottom_depression
        return self.z / math.tan(a) if a > 1e-6 else math.inf
