"""Category size priors of nacbot-vision from the training scenes' generator (gen:SEED, SEED >= 1,000,000 only,
with the training variation of `agent.training.perception_scenes`): never from an evaluation scene.

`nacbot train perception` does not need them re-made; `size_priors()` reproduces the committed
vlmnode/learn/weights/size_priors.json (a test compares them on a few seeds).
"""
from __future__ import annotations

import json
from collections import defaultdict

import numpy as np

from vlmnode.learn.classes import CATEGORIES
from vlmnode.learn.scenes import TRAIN_SEED_MIN

PRIOR_SEEDS = (TRAIN_SEED_MIN, 60)  # (first seed, scenes) the committed table was made from


def size_priors(first: int = PRIOR_SEEDS[0], n: int = PRIOR_SEEDS[1]) -> dict:
    """{category: {"lo": [dx, dy, dz], "hi": [...], "mid": [...], "n": count}} over the training scenes' objects
    (object frame: dx along the object's yaw; only categories nacbot-vision names)."""
    from sim.scene_parse import parse_scene
    from agent.training.perception_scenes import training_spec
    sizes: dict[str, list] = defaultdict(list)
    for s in range(first, first + n):
        spec = training_spec(s)
        for o in parse_scene(spec, source=spec["name"]).objects:
            if o.category in CATEGORIES:
                sizes[o.category].append([float(v) for v in o.size])
    out = {}
    for c in sorted(sizes):
        a = np.asarray(sizes[c])
        lo, hi = a.min(0), a.max(0)
        out[c] = {"lo": np.round(lo, 3).tolist(), "hi": np.round(hi, 3).tolist(),
                  "mid": np.round((lo + hi) / 2, 3).tolist(), "n": int(len(a))}
    return {"seeds": [first, first + n - 1], "priors": out}


if __name__ == "__main__":  # python -m agent.training.size_priors > vlmnode/learn/weights/size_priors.json
    print(json.dumps(size_priors(), indent=1))
