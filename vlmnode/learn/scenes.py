"""Training scenes' seed range and variation tables (the scenes are built by `agent.training.perception_scenes`).

Every seed below TRAIN_SEED_MIN, the named scenes and the bench scenes are evaluation-only: `training_spec`
refuses them. Variation (drawn from a generator seeded by the scene seed, so the data set is reproducible):
objects are recoloured with palette colours, jittered render colours or material-only attributes, some are
replaced by an extra category (lamp, stool, fridge, tv, ...) or by an unnamed "other" shape of random size.
"""
from __future__ import annotations

import numpy as np

TRAIN_SEED_MIN = 1_000_000  # generated scenes with seeds from here up are for training; all below are held out

# extra categories substituted into training scenes: (dx, dy, dz ranges in m, stands on a support?, colours)
# common-sense sizes, not taken from any evaluation scene
EXTRA: dict[str, tuple[tuple[float, float], tuple[float, float], tuple[float, float], bool]] = {
    "lamp": ((0.25, 0.45), (0.25, 0.45), (1.2, 1.7), False),
    "stool": ((0.3, 0.45), (0.3, 0.45), (0.45, 0.75), False),
    "bench": ((1.0, 2.0), (0.5, 0.9), (0.8, 0.95), False),
    "counter": ((1.0, 2.4), (0.55, 0.7), (0.85, 0.95), False),
    "sink": ((0.45, 0.7), (0.4, 0.6), (0.8, 0.9), False),
    "toilet": ((0.6, 0.75), (0.36, 0.45), (0.7, 0.8), False),
    "fridge": ((0.6, 0.8), (0.6, 0.75), (1.5, 1.9), False),
    "tv": ((0.08, 0.15), (0.8, 1.3), (0.45, 0.75), True),
    "monitor": ((0.05, 0.2), (0.45, 0.65), (0.3, 0.45), True),
}
PALETTE = ("red", "green", "blue", "yellow", "orange", "purple", "white", "black", "gray", "brown", "pink")
MATERIAL_WORDS = ("wooden", "metal", "glass", "fabric", "plastic", "leather", "cardboard")
OTHER_NAMES = ("thing", "crate", "heater", "statue", "drum", "pillar")  # unnamed to the model: class "other"


def check_training_seed(seed: int) -> int:
    """The seed itself when it is in the training range, else ValueError (held-out scenes are never rendered)."""
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or int(seed) < TRAIN_SEED_MIN:
        raise ValueError(f"training scenes must be gen:SEED with SEED >= {TRAIN_SEED_MIN:,} (every seed below it, "
                         f"the named scenes and the bench scenes are evaluation-only), got {seed!r}")
    return int(seed)
