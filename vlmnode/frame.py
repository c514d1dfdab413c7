"""The data passed between pipeline stages: one synchronised RGB-D frame and its detections."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Frame:
    """One camera frame: images of the same stamp, K and the camera pose in the map at that stamp."""
    stamp: float  # s, bus time of the images
    rgb: np.ndarray  # H×W×3 uint8
    depth: np.ndarray  # H×W float32 metres (0/inf = no return)
    k: np.ndarray  # 3×3 intrinsics
    t_map_cam: np.ndarray  # 4×4, p_map = T · p_camera_link (optical)
    seg: np.ndarray | None = None  # H×W int32 seg ids (oracle only)

    @property
    def cam_pos(self) -> np.ndarray:
        return self.t_map_cam[:3, 3]


@dataclass
class Detection:
    """One object verified (or not) in one frame, before back-projection."""
    label: str
    confidence: float  # verification score in [0, 1]
    mask: np.ndarray  # H×W bool
    bbox: list[int]  # [u0, v0, u1, v1] pixels
    attributes: list[str] = field(default_factory=list)
    candidates: list[tuple[str, float]] = field(default_factory=list)  # (label, score), best first
    uncertain: bool = False  # confidence below the threshold: the LLMNode asks instead of acting
    object_id: str | None = None  # oracle: the scene's stable id
    size: list[float] | None = None  # m, known extent (oracle)
    yaw: float | None = None  # rad, known yaw (oracle)
    room: str | None = None
    caption: str = ""  # BLIP-2 caption of the region (models)
