"""`nacbot train perception --stage instances`: the whole-instance classifier on frozen nacbot-vision features.

Instances come from the training cache (rendered training-range scenes only, gen:SEED with SEED >= 1,000,000)
grouped exactly as at run time (fused network, `GroupParams` defaults); each is labelled by the simulator's
segmentation of that frame (the category of most of its pixels; background when most are wall or floor).
The last `val_scenes` scenes of the cache (held out of the network's training too) validate it and calibrate
it: a softmax temperature, then the verification threshold (the lowest at which verified labels are right
>= `target_precision` of the time) and the background threshold at which an instance is dropped. With
`proposals`, the geometric proposals of `vlmnode.learn.propose` of the extra caches' frames (where the network
misses objects as it does at run time) and of the validation frames are instances too, labelled the same way,
so that the classifier learns to name what the network missed and to drop the wall and clutter pieces.
Deterministic for a seed (one torch thread, seeded shuffles).
"""
from __future__ import annotations

import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import torch
import torch.nn.functional as F

from vlmnode.learn.classes import CATEGORIES, OTHER
from vlmnode.learn.group import GroupParams, group
from vlmnode.learn.instance import N_CAT, N_FEATURES, InstanceNet, frame_context, instance_features
from vlmnode.learn.model import INPUT_HW, VisionNet, fuse_for_inference, sample_index, to_input
from vlmnode.learn.propose import ProposeParams, propose

WEIGHTS = Path(__file__).parent / "weights"


@dataclass
class InstanceConfig:
    """One classifier run; defaults are the committed classifier's run."""
    seed: int = 0
    out: str = str(WEIGHTS)  # folder with the network's weights; instance.safetensors + instance.json go there
    hidden: tuple[int, ...] = (256, 128)
    epochs: int = 40
    batch: int = 256
    lr: float = 2e-3
    weight_decay: float = 1e-3
    dropout: float = 0.15
    smoothing: float = 0.05  # label smoothing
    val_scenes: int = 6  # last scenes of the cache: validation and calibration
    target_precision: float = 0.985  # verified labels must be right this often on the validation instances
    drop_share: float = 0.02  # most real objects (validation) the background threshold may drop
    threads: int = 1
    features: str = ""  # npz of extracted features, reused when made from the same network and caches ("" = none)
    proposals: bool = True  # geometric proposals of the extra caches and validation frames are instances too
    proposal_every: int = 2  # of the extra caches' frames, every n-th one's proposals (extraction time)

    def __post_init__(self) -> None:
        self.hidden = tuple(int(v) for v in self.hidden)
        if self.epochs < 1 or self.batch < 1 or self.lr <= 0 or not 0.5 < self.target_precision < 1:
            raise ValueError("InstanceConfig: epochs, batch >= 1, lr > 0, target_precision in (0.5, 1)")


def reduced_rays(k: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(x/z per reduced column, y/z per reduced row) of a camera of intrinsics k and image shape (H, W)."""
    k = np.asarray(k, float)
    H, W = shape
    return ((sample_index(INPUT_HW[1], W) - k[0, 2]) / k[0, 0], (sample_index(INPUT_HW[0], H) - k[1, 2]) / k[1, 1])


def extract(net: VisionNet, data: dict, idx, k: np.ndarray, t_base_cam: np.ndarray, shape=(240, 320),
            params: GroupParams | None = None, log: Callable[[str], None] = print,
            proposals: ProposeParams | None = None, proposal_every: int = 1) -> dict:
    """Features, labels and match quality of every instance grouped (and, with `proposals`, proposed in every
    `proposal_every`-th of them) in cache frames `idx`; "proposal" flags the proposed ones.

    The cache holds no robot pose: the features read map-frame points only through yaw-free quantities
    (heights, principal-axis extents, distance), so the robot frame gives the run-time values; the camera mount
    is each frame's own (`data["t_base_cam"]`, format-3 caches), else `t_base_cam`."""
    params = params or GroupParams()
    rays = reduced_rays(k, shape)
    xs, ys, ious, frames, prop = [], [], [], [], []
    t0 = time.monotonic()
    with torch.inference_mode():
        for n, i in enumerate(idx):
            small = data["x"][i].astype(np.float32)
            out = net(to_input(small[None]))
            insts = group(out, params, small[..., 3], rays)
            ctx = frame_context(out, small, rays, data["t_base_cam"][i] if "t_base_cam" in data else t_base_cam)
            extra = [] if proposals is None or n % proposal_every else \
                propose(out, insts, small[..., 3], small[..., 4], ctx["xy"], proposals, params)
            seg, cls = data["inst"][i], data["cls"][i]
            for j, inst in enumerate(insts + extra):
                ids, cnt = np.unique(seg[inst.mask], return_counts=True)
                gid = int(ids[np.argmax(cnt)])
                lab = 0 if gid == 0 else int(np.bincount(cls[inst.mask & (seg == gid)]).argmax())
                g = seg == gid
                iou = 0.0 if gid == 0 else float((g & inst.mask).sum()) / float((g | inst.mask).sum())
                xs.append(instance_features(inst, ctx))
                ys.append(lab)
                ious.append(iou)
                frames.append(int(i))
                prop.append(j >= len(insts))
            if n % 500 == 499:
                log(f"instances: {n + 1}/{len(idx)} frames, {len(ys)} instances, {time.monotonic() - t0:.0f} s")
    return {"x": np.asarray(xs, np.float32).reshape(-1, N_FEATURES), "y": np.asarray(ys, np.int64),
            "iou": np.asarray(ious, np.float32), "frame": np.asarray(frames, np.int64),
            "proposal": np.asarray(prop, bool)}


def _fit(cfg: InstanceConfig, x: np.ndarray, y: np.ndarray) -> InstanceNet:
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng([cfg.seed, 9])
    net = InstanceNet(N_FEATURES, cfg.hidden, N_CAT, cfg.dropout)
    mean, std = x.mean(0), x.std(0)
    net.mean.copy_(torch.from_numpy(mean))
    net.std.copy_(torch.from_numpy(np.where(std > 1e-6, std, 1.0).astype(np.float32)))
    opt = torch.optim.AdamW(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    steps = cfg.epochs * max(1, len(x) // cfg.batch)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, cfg.lr, total_steps=steps, pct_start=0.1)
    xt, yt = torch.from_numpy(x), torch.from_numpy(y)
    net.train()
    for _ in range(cfg.epochs):
        order = rng.permutation(len(x))
        for b in range(len(x) // cfg.batch):
            sel = torch.from_numpy(order[b * cfg.batch:(b + 1) * cfg.batch])
            loss = F.cross_entropy(net(xt[sel]), yt[sel], label_smoothing=cfg.smoothing)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
    net.eval()
    return net


def _temperature(net: InstanceNet, x: np.ndarray, y: np.ndarray) -> float:
    with torch.inference_mode():
        logits = net(torch.from_numpy(x))
    yt = torch.from_numpy(y)
    grid = np.round(np.arange(0.5, 3.01, 0.05), 2)
    nll = [float(F.cross_entropy(logits / t, yt)) for t in grid]
    return float(grid[int(np.argmin(nll))])


def decide(p: np.ndarray, threshold: float, drop: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(label index over the object classes, its probability, dropped) per row of calibrated probabilities."""
    obj = p.copy()
    obj[:, 0] = 0.0
    lab = obj.argmax(1)
    return lab, obj[np.arange(len(p)), lab], p[:, 0] >= drop


def calibrate(p: np.ndarray, y: np.ndarray, cfg: InstanceConfig) -> tuple[float, float]:
    """(verification threshold, drop threshold) on validation instances (see the module docstring)."""
    other = CATEGORIES.index(OTHER)
    real = y > 0
    drop = 1.0
    for t in np.round(np.arange(0.3, 0.991, 0.01), 2):
        if float((p[real, 0] >= t).mean()) <= cfg.drop_share:
            drop = float(t)
            break
    lab, conf, dropped = decide(p, 1.0, drop)
    thr = 0.99
    for t in np.round(np.arange(0.3, 0.991, 0.01), 2):
        ver = (conf >= t) & ~dropped & (lab != other)
        if ver.sum() >= 20 and float((lab[ver] == y[ver]).mean()) >= cfg.target_precision:
            thr = float(t)
            break
    return thr, drop


def report(p: np.ndarray, d: dict, thr: float, drop: float, votes: np.ndarray | None = None) -> dict:
    """Validation figures of the classifier (and of the per-pixel votes on the same instances)."""
    y, matched = d["y"], d["iou"] >= 0.5
    lab, conf, dropped = decide(p, thr, drop)
    ver = (conf >= thr) & ~dropped & (lab != CATEGORIES.index(OTHER))
    r = lambda v: round(float(np.mean(v)), 4) if len(v) else None  # noqa: E731
    out = {"instances": int(len(y)), "matched": int(matched.sum()), "background": int((y == 0).sum()),
           "label_accuracy_matched": r(lab[matched] == y[matched]),
           "label_accuracy_objects": r(lab[y > 0] == y[y > 0]),
           "verified_share_matched": r(ver[matched]), "verified_precision": r(lab[ver] == y[ver]),
           "background_dropped": r(dropped[y == 0]), "objects_dropped": r(dropped[y > 0]),
           "threshold": thr, "drop_threshold": drop}
    if votes is not None:
        out["votes_label_accuracy_matched"] = r(votes[matched] == y[matched])
    out["by_category"] = {CATEGORIES[c]: {"n": int(((y == c) & matched).sum()),
                                          "accuracy": r(lab[(y == c) & matched] == c),
                                          "verified": r(ver[(y == c) & matched])}
                          for c in range(1, N_CAT) if ((y == c) & matched).any()}
    pr = d.get("proposal")
    if pr is not None and pr.any():  # the geometric proposals among them
        out["proposals"] = {"n": int(pr.sum()), "matched": int((pr & matched).sum()),
                            "background": int((pr & (y == 0)).sum()),
                            "background_dropped": r(dropped[pr & (y == 0)]), "matched_kept": r(~dropped[pr & matched]),
                            "label_accuracy_matched": r(lab[pr & matched] == y[pr & matched]),
                            "verified": int((ver & pr).sum()), "verified_precision": r(lab[ver & pr] == y[ver & pr])}
    return out


FIELDS = ("x", "y", "iou", "frame", "proposal")


def feature_key(cfg: InstanceConfig, data: dict, frames_per_scene: int, extra: tuple[dict, ...] = ()) -> str:
    """What the extracted features depend on: the network's weights, the caches, the split and the proposals."""
    import hashlib
    with open(os.path.join(cfg.out, "model.safetensors"), "rb") as fh:
        h = hashlib.sha256(fh.read())
    h.update(repr((N_FEATURES, len(data["x"]), [len(e["x"]) for e in extra], frames_per_scene, cfg.val_scenes,
                   float(np.asarray(data["x"][-1], np.float32).sum()),
                   (repr(ProposeParams()), cfg.proposal_every) if cfg.proposals else None)).encode())
    return h.hexdigest()


def proposals_last(d: dict) -> dict:
    """Rows of one part reordered: the grouped instances first, then the proposals (each in extraction order)."""
    prop = d.get("proposal", np.zeros(len(d["y"]), bool))
    order = np.argsort(prop, kind="stable")
    return {**{f: v[order] for f, v in d.items()}, "proposal": prop[order]}


def save_features(path: str, key: str, feats: dict) -> None:
    """Write extracted features (both parts) to an npz that `train_instances` reuses for the same key."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    np.savez(path, key=key, **{f"{part}_{k_}": feats[part][k_] for part in ("train", "val") for k_ in FIELDS})


def train_instances(cfg: InstanceConfig, data: dict, frames_per_scene: int, k: np.ndarray, t_base_cam: np.ndarray,
                    shape: tuple[int, int] = (240, 320), log: Callable[[str], None] = print,
                    feats: dict | None = None, extra: tuple[dict, ...] = ()) -> dict:
    """Extract (or take `feats`: {"train": ..., "val": ...}), train, calibrate, save; returns instance.json.

    `data` is the network's cache (its last val_scenes scenes validate); every frame of the `extra` caches (other
    training-range scenes, frames the network never trained on) is training data too."""
    from safetensors.torch import load_file, save_file
    torch.set_num_threads(cfg.threads)
    t0 = time.monotonic()
    with open(os.path.join(cfg.out, "meta.json"), encoding="utf-8") as fh:
        width = int(json.load(fh)["width"])
    pp = ProposeParams() if cfg.proposals else None
    key = feature_key(cfg, data, frames_per_scene, extra) if feats is None and cfg.features else ""
    if key and os.path.exists(cfg.features):
        with np.load(cfg.features) as z:
            if str(z["key"]) == key:
                feats = {part: {k_: z[f"{part}_{k_}"] for k_ in FIELDS} for part in ("train", "val")}
                log(f"instance features reused from {cfg.features}")
    if feats is None:
        net = VisionNet(width)
        net.load_state_dict(load_file(os.path.join(cfg.out, "model.safetensors")))
        net = fuse_for_inference(net)
        n = len(data["x"])
        n_val = cfg.val_scenes * frames_per_scene
        feats = {"train": extract(net, data, range(n - n_val), k, t_base_cam, shape, log=log),
                 "val": extract(net, data, range(n - n_val, n), k, t_base_cam, shape, log=log, proposals=pp)}
        for e in extra:
            more = extract(net, e, range(len(e["x"])), k, t_base_cam, shape, log=log, proposals=pp,
                           proposal_every=cfg.proposal_every)
            feats["train"] = {f: np.concatenate([feats["train"][f], more[f]]) for f in more}
        feats = {part: proposals_last(v) for part, v in feats.items()}
        if cfg.features:
            save_features(cfg.features, key, feats)
    t_feat = time.monotonic() - t0
    tr, va = feats["train"], feats["val"]
    log(f"instances: {len(tr['y'])} train, {len(va['y'])} validation ({t_feat:.0f} s)")
    t1 = time.monotonic()
    clf = _fit(cfg, tr["x"], tr["y"])
    clf.temperature.fill_(_temperature(clf, va["x"], va["y"]))
    p = clf.probs(va["x"])
    thr, drop = calibrate(p, va["y"], cfg)
    votes = va["x"][:, 1:N_CAT].argmax(1) + 1
    val = report(p, va, thr, drop, votes)
    t_fit = time.monotonic() - t1
    save_file({k_: v.contiguous() for k_, v in clf.state_dict().items()}, os.path.join(cfg.out, "instance.safetensors"))
    meta = {"name": "nacbot-vision instance classifier", "categories": list(CATEGORIES), "features": N_FEATURES,
            "hidden": list(cfg.hidden), "temperature": float(clf.temperature), "threshold": thr,
            "drop_threshold": drop, "validation": val,
            "train_accuracy": round(float((clf.probs(tr["x"]).argmax(1) == tr["y"]).mean()), 4),
            "instances": {"train": int(len(tr["y"])), "val": int(len(va["y"]))},
            "feature_minutes": round(t_feat / 60, 2), "fit_minutes": round(t_fit / 60, 2),
            "config": {k_: v for k_, v in asdict(cfg).items() if k_ not in ("out", "features")}}
    with open(os.path.join(cfg.out, "instance.json"), "w", encoding="utf-8") as fh:
        json.dump(meta, fh, indent=1)
    return meta
