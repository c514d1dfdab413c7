"""Category size priors for localising learned detections from partial views.

The table (weights/size_priors.json) is made by `agent.training.size_priors` from the training scenes' generator
(seeds >= 1,000,000), never from an evaluation scene. A verified detection of a category whose sizes vary little
(every axis within `tight` m of the middle: doors, windows, chairs, laptops, cups, books) gets that size and a yaw
from its visible points, so memory's known-size box fit (vlmnode.boxfit) can place the box's hidden faces and
flag it localised only where the view's faces fix each axis. Categories of loose sizes (a table is 0.9–1.8 m
long) keep the size-less point-cloud box, never flagged localised.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

PRIORS = Path(__file__).parent / "weights" / "size_priors.json"
TIGHT = 0.05  # m, largest half-range per axis of a category whose prior size is used as its size
SNAP = math.radians(20.0)  # a principal axis this close to the map axes is taken as aligned (walls are)


class SizePriors:
    """Per-category (lo, hi, mid) sizes in the object frame (dx along yaw, dy across, dz up)."""

    def __init__(self, path: str | Path = PRIORS, tight: float = TIGHT):
        with open(path, encoding="utf-8") as fh:
            table = json.load(fh)["priors"]
        self.tight = float(tight)
        self.table = {c: (np.asarray(v["lo"], float), np.asarray(v["hi"], float), np.asarray(v["mid"], float))
                      for c, v in table.items()}

    def size(self, category: str) -> np.ndarray | None:
        """The prior size of a tight category, else None."""
        v = self.table.get(category)
        if v is None or float(np.max((v[1] - v[0]) / 2)) > self.tight:
            return None
        return v[2].copy()


def fit_yaw(xy: np.ndarray, size: np.ndarray, snap: float = SNAP) -> float:
    """Yaw (rad) of a box of `size` from its visible horizontal points: the points' principal axis (snapped to the
    map axes when close: walls and the furniture along them are axis-aligned) is the box's longer side."""
    c = xy - xy.mean(0)
    ev, vec = np.linalg.eigh(c.T @ c / max(len(c), 1) + 1e-12 * np.eye(2))
    major = vec[:, 1]
    theta = math.atan2(float(major[1]), float(major[0]))
    q = round(theta / (math.pi / 2)) * (math.pi / 2)
    if abs(theta - q) <= snap or ev[1] < 1.5 * ev[0]:  # aligned, or no clear principal axis (square footprint)
        theta = q
    if size[0] < size[1]:
        theta += math.pi / 2
    return math.remainder(theta, math.pi)
