"""Training scenes: gen:SEED buildings (SEED >= 1,000,000 only) with randomised categories, colours, materials.

Every seed below TRAIN_SEED_MIN, the named scenes and the bench scenes are evaluation-only: `training_spec`
refuses them. Variation (drawn from a generator seeded by the scene seed, so the data set is reproducible):
objects are recoloured with palette colours, jittered render colours or material-only attributes, some are
replaced by an extra category (lamp, stool, fridge, tv, ...) or by an unnamed "other" shape of random size.
"""
from __future__ import annotations

import copy
import re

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
_OTHER_NAMES = ("thing", "crate", "heater", "statue", "drum", "pillar")  # unnamed to the model: class "other"


def check_training_seed(seed: int) -> int:
    """The seed itself when it is in the training range, else ValueError (held-out scenes are never rendered)."""
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or int(seed) < TRAIN_SEED_MIN:
        raise ValueError(f"training scenes must be gen:SEED with SEED >= {TRAIN_SEED_MIN:,} (every seed below it, "
                         f"the named scenes and the bench scenes are evaluation-only), got {seed!r}")
    return int(seed)


def _attributes(rng: np.random.Generator, category: str) -> list[str]:
    r = rng.random()
    if category == "plant" and r < 0.7:
        return ["green"]
    if r < 0.6:
        return [str(rng.choice(PALETTE))]
    if r < 0.8:
        return [str(rng.choice(MATERIAL_WORDS)), str(rng.choice(PALETTE))]
    return [str(rng.choice(MATERIAL_WORDS))]


def _substitute(rng: np.random.Generator, e: dict, p_extra: float, p_other: float) -> None:
    small = "on_top_of" in e
    r = rng.random()
    if r < p_extra:
        cands = [c for c, v in EXTRA.items() if v[3] == small]
        cat = str(rng.choice(cands))
        (a0, a1), (b0, b1), (c0, c1), _ = EXTRA[cat]
        e["category"] = cat
        e["size"] = [round(float(rng.uniform(a0, a1)), 3), round(float(rng.uniform(b0, b1)), 3),
                     round(float(rng.uniform(c0, c1)), 3)]
        if cat in ("fridge", "sink", "toilet") and rng.random() < 0.6:
            e["attributes"] = [str(rng.choice(("white", "gray", "black")))]
    elif r < p_extra + p_other:
        e["category"] = str(rng.choice(_OTHER_NAMES))
        lo, hi = ((0.08, 0.4) if small else (0.25, 1.1))
        e["size"] = [round(float(rng.uniform(lo, hi)), 3) for _ in range(2)] + [
            round(float(rng.uniform(lo, hi * (1.0 if small else 1.6))), 3)]


def training_spec(seed: int, p_extra: float = 0.25, p_other: float = 0.06) -> dict:
    """The randomised scene spec of training seed `seed` (ValueError for a held-out seed)."""
    from sim.gen import generate_spec
    from sim.scene_parse import parse_scene
    from sim.scene import SceneError
    seed = check_training_seed(seed)
    base = generate_spec(seed)
    rng = np.random.default_rng([seed, 7])
    spec = copy.deepcopy(base)
    spec["name"] = f"train:{seed}"
    for e in spec["objects"]:
        e["attributes"] = _attributes(rng, e["category"])
        _substitute(rng, e, p_extra, p_other)
    originals = {e["id"]: e for e in base["objects"]}
    for _ in range(60):  # a substituted size that overlaps a wall or a neighbour is put back
        try:
            parse_scene(spec, source=spec["name"])
            return spec
        except SceneError as err:
            ids = [i for i in re.findall(r"'([a-z0-9_]+)'", str(err)) if i in originals]
            bad = ids[0] if ids else None
            if bad is None:
                raise
            for i, e in enumerate(spec["objects"]):
                if e["id"] == bad:
                    keep = dict(originals[bad], attributes=e["attributes"])
                    spec["objects"][i] = keep
    return base


def training_scene(seed: int, colour_jitter: float = 0.06):
    """The parsed training Scene with per-object render colours jittered (labels keep their words)."""
    from sim.scene_parse import parse_scene
    spec = training_spec(seed)
    scene = parse_scene(spec, source=spec["name"])
    rng = np.random.default_rng([check_training_seed(seed), 11])
    for o in scene.objects:
        j = rng.normal(0.0, colour_jitter, 3)
        o.color = tuple(float(np.clip(c * (1 + 0.5 * j[0]) + j[i], 0.0, 1.0)) for i, c in enumerate(o.color))
    return scene
