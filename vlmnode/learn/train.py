"""`nacbot train perception`: render the training cache (once), train nacbot-vision, validate, save.

Only training scenes (gen:SEED, SEED >= 1,000,000) are ever rendered; validation uses the last training
scenes, held out of the optimisation (same range, never an evaluation scene). Deterministic for a seed
(data, init, batch order, crops; CPU kernels with fixed threads); `max_minutes` is a safety stop only.
"""
from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import torch
import torch.nn.functional as F

from vlmnode.learn.classes import CATEGORIES, COLOURS, IGNORE, MATERIALS
from vlmnode.learn.group import GroupParams, centre_targets, group
from vlmnode.learn.model import VisionNet, to_input
from vlmnode.learn.data import CACHE_FORMAT, RenderConfig

WEIGHTS = Path(__file__).parent / "weights"


@dataclass
class TrainConfig:
    """One training run; defaults are the committed weights' run."""
    seed: int = 0  # init, batch order, crops, render poses and lighting
    out: str = str(WEIGHTS)  # folder for model.safetensors and meta.json
    cache: str = ""  # npz data cache ("" = under $XDG_CACHE_HOME/nacbot/perception/, named by seed and scenes)
    render: RenderConfig = field(default_factory=RenderConfig)
    val_scenes: int = 6  # the last training scenes, held out of the optimisation
    steps: int = 2200  # optimiser steps of the first phase (linear warm-up, then cosine decay to 0)
    warmup: int = 100  # steps of linear warm-up
    # warm restarts after the first phase, each (steps, peak lr, warm-up steps): a fresh AdamW, warm-up, cosine
    # to 0, batches from a generator seeded by (seed, phase) so a resumed run gives the same weights as a full one.
    # None by default: one restart of (1200, 1.5e-3, 50) from the committed weights (2026-12-22) left label
    # accuracy where it was (validation 0.556 -> 0.551) and verified fewer labels, so it was not kept
    restarts: tuple[tuple[int, float, int], ...] = ()
    resume: str = ""  # weights (safetensors) of this config's first phase: start at the first restart
    batch: int = 8  # frames per step
    crop: tuple[int, int] = (96, 128)  # px (h, w) random crops of the reduced frames during training
    lr: float = 3e-3  # peak learning rate (AdamW)
    bg_weight: float = 0.2  # class weight of background in the category loss (every object class 1.0)
    width: int = 16  # network base width (channels)
    threads: int = 1  # torch CPU threads (1: on the shared 2-core CPU two threads ran 6x slower per step)
    max_minutes: float = 45.0  # safety stop only (recorded): a run cut by it is not reproducible

    def __post_init__(self) -> None:
        for k in ("steps", "batch", "width", "threads", "val_scenes"):
            v = getattr(self, k)
            if not (isinstance(v, int) and v >= 1):
                raise ValueError(f"TrainConfig.{k} must be an int >= 1, got {v!r}")
        if self.val_scenes >= self.render.scenes:
            raise ValueError(f"TrainConfig.val_scenes ({self.val_scenes}) must be fewer than the rendered scenes "
                             f"({self.render.scenes})")
        if not (self.lr > 0 and self.max_minutes > 0 and 0 < self.bg_weight <= 1):
            raise ValueError("TrainConfig: lr and max_minutes must be > 0, bg_weight in (0, 1]")
        if not (isinstance(self.warmup, int) and 0 <= self.warmup < self.steps):
            raise ValueError(f"TrainConfig.warmup must be an int in [0, steps), got {self.warmup!r}")
        self.restarts = tuple((int(n), float(lr), int(wu)) for n, lr, wu in self.restarts)
        if any(n < 1 or lr <= 0 or not 0 <= wu < n for n, lr, wu in self.restarts):
            raise ValueError(f"TrainConfig.restarts: each (steps >= 1, lr > 0, 0 <= warmup < steps), got {self.restarts}")
        if self.resume and not self.restarts:
            raise ValueError("TrainConfig.resume needs at least one restart to run")
        if not self.cache:
            base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
            import hashlib
            r = self.render
            tag = hashlib.sha256(r.key().encode()).hexdigest()[:8]  # mounts, size variation, ...
            name = f"train_v{CACHE_FORMAT}_s{self.seed}_{r.first_seed}_{r.scenes}x{r.frames_per_scene}_{tag}.npz"
            self.cache = os.path.join(base, "nacbot", "perception", name)


Render = Callable[[RenderConfig, str, int, Callable[[str], None]], dict]  # (cfg, path, data seed, log) -> summary


def load_cache(cfg: TrainConfig, log: Callable[[str], None], render: Render | None = None) -> tuple[dict, dict]:
    """The data cache of this run (rendered now with `render` when missing or made with other settings; the
    renderer drives the simulator, so the caller above the node packages passes it in) and its summary."""
    r = cfg.render
    want = np.array([r.first_seed, r.scenes, r.frames_per_scene, cfg.seed, CACHE_FORMAT])
    info: dict = {}
    if os.path.exists(cfg.cache):
        with np.load(cfg.cache) as z:
            if z["meta"].shape == want.shape and np.array_equal(z["meta"], want) and \
                    "settings" in z.files and str(z["settings"]) == r.key():
                info = {"frames": int(len(z["x"])), "rendered": False}
    if not info:
        if render is None:
            raise FileNotFoundError(f"no training cache for these settings at {cfg.cache} and no renderer given "
                                    "(`nacbot train perception` renders it)")
        os.makedirs(os.path.dirname(cfg.cache) or ".", exist_ok=True)
        log(f"rendering {r.scenes} training scenes × {r.frames_per_scene} frames to {cfg.cache}")
        info = {**render(r, cfg.cache, cfg.seed, log), "rendered": True}
    with np.load(cfg.cache) as z:
        data = {k: z[k] for k in ("x", "cls", "inst", "col", "mat", "t_base_cam", "mount") if k in z.files}
    info["bytes"] = os.path.getsize(cfg.cache)
    return data, info


def _targets(inst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    heat = np.zeros(inst.shape, np.float16)
    off = np.zeros((len(inst), 2) + inst.shape[1:], np.float16)
    for i in range(len(inst)):
        heat[i], off[i] = centre_targets(inst[i])
    return heat, off


def _loss(out: dict, cls, heat, off, col, mat, cw) -> torch.Tensor:
    l_cat = F.cross_entropy(out["cat"], cls, weight=cw)
    l_heat = F.mse_loss(out["centre"], heat) * 100.0
    thing = (cls > 0).unsqueeze(1).float()
    l_off = (F.l1_loss(out["offset"], off, reduction="none") * thing).sum() / thing.sum().clamp(min=1) * 0.05
    l_col = F.cross_entropy(out["colour"], col, ignore_index=IGNORE) if bool((col != IGNORE).any()) else 0.0
    l_mat = F.cross_entropy(out["material"], mat, ignore_index=IGNORE) if bool((mat != IGNORE).any()) else 0.0
    return l_cat + l_heat + l_off + 0.5 * l_col + 0.3 * l_mat


def _batch(data: dict, heat, off, idx: np.ndarray, crop, rng: np.random.Generator):
    h, w = data["cls"].shape[1:]
    ch, cw = crop
    xs, cs, hs, os_, cols, mats = [], [], [], [], [], []
    for i in idx:
        y0, x0 = int(rng.integers(0, h - ch + 1)), int(rng.integers(0, w - cw + 1))
        sl = (slice(y0, y0 + ch), slice(x0, x0 + cw))
        x = data["x"][i][sl].astype(np.float32)
        x[..., :3] = np.clip(x[..., :3] * rng.uniform(0.85, 1.15), 0.0, 1.0)  # exposure
        o = off[i][(slice(None),) + sl].astype(np.float32)
        parts = [x, data["cls"][i][sl], heat[i][sl].astype(np.float32), o, data["col"][i][sl], data["mat"][i][sl]]
        if rng.random() < 0.5:  # mirror: the offsets' x component changes sign
            parts = [p[:, ::-1] if k != 3 else p[:, :, ::-1] for k, p in enumerate(parts)]
            parts[3] = parts[3] * np.array([1.0, -1.0], np.float32)[:, None, None]
        for lst, p in zip((xs, cs, hs, os_, cols, mats), parts):
            lst.append(np.ascontiguousarray(p))
    t = torch.from_numpy
    return (to_input(np.stack(xs)), t(np.stack(cs)).long(), t(np.stack(hs)), t(np.stack(os_)),
            t(np.stack(cols)).long(), t(np.stack(mats)).long())


def evaluate(model: VisionNet, data: dict, idx: np.ndarray, params: GroupParams | None = None) -> dict:
    """Instance metrics on frames `idx`: ground-truth instances (≥ 20 px) matched at IoU ≥ 0.5."""
    params = params or GroupParams()
    model.eval()
    ious, labels_ok, cols_ok, n_gt, found = [], [], [], 0, 0
    with torch.no_grad():
        for i in idx:
            out = model(to_input(data["x"][i:i + 1].astype(np.float32)))
            insts = group(out, params, data["x"][i][..., 3].astype(np.float32))
            inst, cls, col = data["inst"][i], data["cls"][i], data["col"][i]
            for g in np.unique(inst):
                if g == 0:
                    continue
                gm = inst == g
                if gm.sum() < 20:
                    continue
                n_gt += 1
                best, bi = 0.0, None
                for p in insts:
                    iou = float((gm & p.mask).sum()) / float((gm | p.mask).sum())
                    if iou > best:
                        best, bi = iou, p
                if best >= 0.5:
                    found += 1
                    ious.append(best)
                    labels_ok.append(bi.category == int(np.bincount(cls[gm]).argmax()))
                    gc = int(np.bincount(col[gm], minlength=256).argmax())
                    if gc != IGNORE:
                        cols_ok.append(int(np.argmax(bi.colour_probs)) == gc)
    m = lambda v: round(float(np.mean(v)), 4) if v else None  # noqa: E731
    return {"frames": int(len(idx)), "instances": n_gt, "recall_iou50": round(found / max(n_gt, 1), 4),
            "mask_iou": m(ious), "label_accuracy": m(labels_ok), "colour_accuracy": m(cols_ok)}


def train(cfg: TrainConfig, log: Callable[[str], None] = print, render: Render | None = None) -> dict:
    """Train, validate and save; returns the meta written to <out>/meta.json (`render` makes a missing cache)."""
    from safetensors.torch import save_file
    t_start = time.monotonic()
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng([cfg.seed, 5])
    data, info = load_cache(cfg, log, render)
    t_data = time.monotonic() - t_start
    heat, off = _targets(data["inst"])
    n_val = cfg.val_scenes * cfg.render.frames_per_scene
    n = len(data["x"])
    tr, va = np.arange(n - n_val), np.arange(n - n_val, n)
    cw = torch.ones(len(CATEGORIES))
    cw[0] = cfg.bg_weight
    model = VisionNet(cfg.width)
    phases = [(cfg.steps, cfg.lr, cfg.warmup)] + list(cfg.restarts)
    first, resumed = 0, None
    if cfg.resume:
        from safetensors.torch import load_file
        import hashlib
        model.load_state_dict(load_file(cfg.resume))
        with open(cfg.resume, "rb") as f:
            resumed = {"file": os.path.basename(cfg.resume), "sha256": hashlib.sha256(f.read()).hexdigest(),
                       "validation": evaluate(model, data, va)}
        prev = os.path.join(os.path.dirname(cfg.resume), "meta.json")
        if os.path.exists(prev):  # the first phase's own record (its minutes count towards the whole run)
            with open(prev, encoding="utf-8") as f:
                pm = json.load(f)
            resumed.update(total_minutes=pm.get("total_minutes"), train_minutes=pm.get("train_minutes"))
        log(f"resumed after the first phase from {cfg.resume}: {resumed['validation']}")
        first = 1
    cut, step, total, run = False, 0, 0, 0.0
    t_train = time.monotonic()
    for ph in range(first, len(phases)):
        n_steps, lr, warmup = phases[ph]
        if ph > 0:
            rng = np.random.default_rng([cfg.seed, 5, ph])
            torch.manual_seed(cfg.seed * 1000 + ph)
        model.train()
        opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=1e-4)
        sched = torch.optim.lr_scheduler.LambdaLR(
            opt, lambda s, n=n_steps, wu=warmup: (s + 1) / wu if s < wu else
            0.5 * (1 + math.cos(math.pi * (s - wu) / max(n - wu, 1))))
        for step in range(1, n_steps + 1):
            idx = rng.choice(tr, cfg.batch, replace=False)
            x, c, h, o, col, mat = _batch(data, heat, off, idx, cfg.crop, rng)
            loss = _loss(model(x), c, h, o, col, mat, cw)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += 1
            run = 0.95 * run + 0.05 * float(loss.detach()) if total > 1 else float(loss.detach())
            if step % 50 == 0:
                log(f"phase {ph} step {step}/{n_steps}: loss {run:.3f}, {time.monotonic() - t_start:.0f} s")
            if (time.monotonic() - t_start) / 60 > cfg.max_minutes:
                cut = True
                log(f"stopped by max_minutes={cfg.max_minutes} at step {step} (this run is not reproducible)")
                break
        if cut:
            break
    train_min = (time.monotonic() - t_train) / 60
    os.makedirs(cfg.out, exist_ok=True)  # saved before validation: a slow or failed check loses nothing
    save_file({k: v.contiguous() for k, v in model.state_dict().items()}, os.path.join(cfg.out, "model.safetensors"))
    val = evaluate(model, data, va)
    log(f"validation (training-range scenes held out of the optimisation): {val}")
    meta = {"name": "nacbot-vision", "categories": list(CATEGORIES), "colours": list(COLOURS),
            "materials": list(MATERIALS), "width": cfg.width, "inputs": "rgb, depth, validity, height (map z)",
            "validation": val,
            "train_minutes": round(train_min, 2), "data_minutes": round(t_data / 60, 2),
            "total_minutes": round((time.monotonic() - t_start) / 60, 2), "steps": cfg.steps,
            "restart_steps": [phases[p][0] for p in range(1, len(phases))], "steps_run": total,
            "resumed": resumed, "cut_by_max_minutes": cut,
            "data": {**info, "train_frames": int(len(tr)), "val_frames": int(len(va)),
                     "seeds": [cfg.render.first_seed, cfg.render.first_seed + cfg.render.scenes - 1]},
            "config": {k: v for k, v in asdict(cfg).items()
                       if k not in ("out", "cache", "resume") and not (k == "restarts" and not v)}}
    with open(os.path.join(cfg.out, "meta.json"), "w", encoding="utf-8") as f:
        json.dump(meta, f, indent=1)
    return meta
