"""Compare nacbot-vision weight folders on the same training-range validation frames (a tool above the node
packages: it takes the simulator's camera model for caches without per-frame mounts).

The frames are the validation scenes of the network's training cache (its last `val_scenes` scenes, rendered at
the run-time default mount: `RenderConfig.fixed_last`), never an evaluation scene. For each folder: the network's
own figures (per-pixel votes, `vlmnode.learn.train.evaluate`) and the whole-instance classifier's figures with
the folder's own temperature and thresholds (`vlmnode.learn.train_instances.report`), proposals included.

    python -m agent.training.perception_compare OLD_DIR NEW_DIR  (run it under the heavy lock)
"""
from __future__ import annotations

import json
import os
import sys
import time
from typing import Callable

import numpy as np


def validate_weights(folder: str, data: dict, idx: np.ndarray, log: Callable[[str], None] = print) -> dict:
    """Network and classifier validation figures of the weights in `folder` on cache frames `idx`."""
    import torch
    from safetensors.torch import load_file
    from agent.training.perception_render import camera_model
    from vlmnode.learn.instance import N_CAT, load_classifier
    from vlmnode.learn.model import VisionNet, fuse_for_inference
    from vlmnode.learn.propose import ProposeParams
    from vlmnode.learn.train import evaluate
    from vlmnode.learn.train_instances import extract, report
    torch.set_num_threads(1)
    t0 = time.monotonic()
    with open(os.path.join(folder, "meta.json"), encoding="utf-8") as fh:
        width = int(json.load(fh)["width"])
    net = VisionNet(width)
    net.load_state_dict(load_file(os.path.join(folder, "model.safetensors")))
    out: dict = {"folder": folder, "frames": int(len(idx)), "network": evaluate(net, data, idx)}
    loaded = load_classifier(folder)
    if loaded is not None:
        clf, meta = loaded
        k, t_base_cam, shape = camera_model()
        feats = extract(fuse_for_inference(net), data, idx, k, t_base_cam, shape, log=log, proposals=ProposeParams())
        p = clf.probs(feats["x"])
        votes = feats["x"][:, 1:N_CAT].argmax(1) + 1
        out["instances"] = report(p, feats, float(meta["threshold"]), float(meta["drop_threshold"]), votes)
        out["instances"]["recall_kept"] = kept_recall(p, feats, data, idx, float(meta["drop_threshold"]))
    out["seconds"] = round(time.monotonic() - t0, 1)
    return out


def kept_recall(p: np.ndarray, feats: dict, data: dict, idx: np.ndarray, drop: float) -> float | None:
    """Share of ground-truth objects (>= 20 reduced px, as `evaluate` counts them) with a kept (not dropped)
    instance at IoU >= 0.5 (instances and proposals are disjoint, so at most one matches an object)."""
    kept = int(((p[:, 0] < drop) & (feats["iou"] >= 0.5) & (feats["y"] > 0)).sum())
    n_gt = 0
    for i in idx:
        ids, cnt = np.unique(data["inst"][i], return_counts=True)
        n_gt += int(((ids != 0) & (cnt >= 20)).sum())
    return round(kept / n_gt, 4) if n_gt else None


def main(argv: list[str]) -> int:
    """Compare the folders given on the default training cache's validation frames; prints JSON."""
    from vlmnode.learn.train import TrainConfig, load_cache
    cfg = TrainConfig()
    log = lambda m: print(m, file=sys.stderr, flush=True)  # noqa: E731
    data, info = load_cache(cfg, log)
    n_val = cfg.val_scenes * cfg.render.frames_per_scene
    idx = np.arange(len(data["x"]) - n_val, len(data["x"]))
    if "mount" in data:
        log(f"validation mounts (height m, pitch deg): {np.unique(data['mount'][idx], axis=0).tolist()}")
    res = {"cache": cfg.cache, "val_seeds": [cfg.render.first_seed + cfg.render.scenes - cfg.val_scenes,
                                             cfg.render.first_seed + cfg.render.scenes - 1],
           "results": [validate_weights(f, data, idx, log) for f in argv]}
    print(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
