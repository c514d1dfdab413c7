"""Training scenes built with the simulator: gen:SEED buildings (SEED >= 1,000,000 only, checked by
`vlmnode.learn.scenes.check_training_seed`) with randomised categories, colours, materials and (with
`size_jitter`) furniture proportions; evaluation scenes and `sim.shapes` are untouched.

A tool above the node packages (it uses `sim` to build scenes for nacbot-vision's training data), so the
VLMNode package itself never imports the simulator.
"""
from __future__ import annotations

import copy
import re

import numpy as np

from vlmnode.learn.scenes import EXTRA, MATERIAL_WORDS, PALETTE, OTHER_NAMES, check_training_seed

# categories whose size the run time takes as known (vlmnode.learn.priors): their proportions are not varied
FIXED_SIZE = frozenset(("door", "window", "chair", "laptop", "cup", "book"))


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
        e["category"] = str(rng.choice(OTHER_NAMES))
        lo, hi = ((0.08, 0.4) if small else (0.25, 1.1))
        e["size"] = [round(float(rng.uniform(lo, hi)), 3) for _ in range(2)] + [
            round(float(rng.uniform(lo, hi * (1.0 if small else 1.6))), 3)]


def _jitter(rng: np.random.Generator, e: dict, j: float) -> None:
    """Vary a generated object's proportions: each axis times a factor in [1/(1+j), 1+j] (log-uniform)."""
    if j > 0 and e["category"] not in FIXED_SIZE and "size" in e:
        f = np.exp(rng.uniform(-np.log1p(j), np.log1p(j), 3))
        e["size"] = [round(float(v * k), 3) for v, k in zip(e["size"], f)]


def training_spec(seed: int, p_extra: float = 0.25, p_other: float = 0.06, size_jitter: float = 0.0) -> dict:
    """The randomised scene spec of training seed `seed` (ValueError for a held-out seed); `size_jitter` varies
    the generated furniture's proportions (its own generator: 0 gives the spec the size priors were made from)."""
    from sim.gen import generate_spec
    from sim.scene_parse import parse_scene
    from sim.scene import SceneError
    seed = check_training_seed(seed)
    base = generate_spec(seed)
    rng, rng_j = np.random.default_rng([seed, 7]), np.random.default_rng([seed, 13])
    spec = copy.deepcopy(base)
    spec["name"] = f"train:{seed}"
    for e in spec["objects"]:
        e["attributes"] = _attributes(rng, e["category"])
        cat = e["category"]
        _substitute(rng, e, p_extra, p_other)
        if e["category"] == cat:
            _jitter(rng_j, e, size_jitter)
    originals = {e["id"]: e for e in base["objects"]}
    for _ in range(60):  # a substituted or varied size that overlaps a wall or a neighbour is put back
        try:
            parse_scene(spec, source=spec["name"])
            return spec
        except SceneError as err:
            # every object the error names that differs from the generated one (an object left off its shrunk
            # support names both: putting back only the first named, as before, left a third of scenes plain)
            named = {i for i in re.findall(r"'([a-z0-9_]+)'", str(err)) if i in originals}
            bad = [i for i, e in enumerate(spec["objects"]) if e["id"] in named and
                   {**e, "attributes": None} != {**originals[e["id"]], "attributes": None}]
            if not bad:
                raise
            for i in bad:
                e = spec["objects"][i]
                spec["objects"][i] = dict(originals[e["id"]], attributes=e["attributes"])
    return base


def training_scene(seed: int, colour_jitter: float = 0.06, size_jitter: float = 0.0):
    """The parsed training Scene with per-object render colours jittered (labels keep their words)."""
    from sim.scene_parse import parse_scene
    spec = training_spec(seed, size_jitter=size_jitter)
    scene = parse_scene(spec, source=spec["name"])
    rng = np.random.default_rng([check_training_seed(seed), 11])
    for o in scene.objects:
        j = rng.normal(0.0, colour_jitter, 3)
        o.color = tuple(float(np.clip(c * (1 + 0.5 * j[0]) + j[i], 0.0, 1.0)) for i, c in enumerate(o.color))
    return scene
