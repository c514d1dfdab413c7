"""Whole-instance classifier of nacbot-vision: one label per grouped instance from what per-pixel votes cannot see.

Per-pixel votes confuse furniture told apart by its proportions (a table, a bench, a stool and a box are all
flat-topped boxes up close). After grouping, each instance gets a feature vector: its metric 3-D extent from
depth and the camera pose (height above the floor of its bottom, middle and top, footprint along its principal
horizontal axes, extent across and along the view, surface area and fill ratio), where it lies in the image
(size, edges touched), the mean and spread of the network's per-pixel features, its class-probability mean and
argmax histogram, colour and material votes, colour statistics and distance. A small MLP (`InstanceNet`) maps it
to calibrated probabilities over the categories, background ("not an object": a piece of wall or floor) and
"other"; `vlmnode.learn.train_instances` trains it on instances of rendered training-range frames only.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch
from torch import nn

from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS

N_CAT, N_COL, N_MAT = len(CATEGORIES), len(COLOURS), len(MATERIALS)
N_FEAT = 16  # channels of VisionNet's "feat" output (width 16)
GEOM_NAMES = ("log_px", "box_w", "box_h", "box_aspect", "box_fill", "cut_left", "cut_right", "cut_top",
              "cut_bottom", "centre_u", "centre_v", "valid_share", "depth_med", "dist_h", "z_p2", "z_p10", "z_p50",
              "z_p90", "z_p98", "z_extent", "major", "minor", "major_full", "minor_full", "across", "along",
              "footprint", "area", "fill3d", "low_share", "high_share", "z_std", "r", "g", "b", "r_std", "g_std",
              "b_std", "chroma", "bright", "few_points")
N_FEATURES = 2 * N_CAT + N_COL + N_MAT + 2 * N_FEAT + len(GEOM_NAMES)


def frame_context(out: dict, small: np.ndarray, rays: tuple[np.ndarray, np.ndarray],
                  t_map_cam: np.ndarray) -> dict:
    """Per-frame arrays the features of every instance of that frame read (computed once per frame)."""
    depth = small[..., 3].astype(np.float32)
    ys, xs = np.mgrid[0:depth.shape[0], 0:depth.shape[1]]
    pc = np.stack([rays[0][xs] * depth, rays[1][ys] * depth, depth], -1)
    t = np.asarray(t_map_cam, float)
    pm = pc @ t[:3, :3].T + t[:3, 3]
    cell = abs(float(rays[0][1] - rays[0][0])) * abs(float(rays[1][1] - rays[1][0])) if len(rays[0]) > 1 else 0.0
    return {"argmax": out["cat"][0].argmax(0).numpy(), "feat": out["feat"][0].float().numpy(),
            "depth": depth, "height": small[..., 4].astype(np.float32), "rgb": small[..., :3].astype(np.float32),
            "xy": pm[..., :2], "cam": t[:2, 3].copy(), "cell": cell}


def _pct(v: np.ndarray, q) -> np.ndarray:
    return np.percentile(v, q) if len(v) else np.zeros(len(q))


def instance_features(inst, ctx: dict) -> np.ndarray:
    """(N_FEATURES,) float32 feature vector of one grouped instance (vlmnode.learn.group.Instance)."""
    m = inst.mask
    h, w = m.shape
    ys, xs = np.nonzero(m)
    n = len(ys)
    hist = np.bincount(ctx["argmax"][ys, xs], minlength=N_CAT)[:N_CAT] / max(n, 1)
    f = ctx["feat"][:, ys, xs]
    g = np.zeros(len(GEOM_NAMES), np.float32)
    g[0] = np.log1p(n)
    v0, v1, u0, u1 = ys.min(), ys.max(), xs.min(), xs.max()
    bw, bh = (u1 - u0 + 1) / w, (v1 - v0 + 1) / h
    g[1:5] = bw, bh, np.log(bw / bh), n / ((u1 - u0 + 1) * (v1 - v0 + 1))
    g[5:9] = u0 == 0, u1 == w - 1, v0 == 0, v1 == h - 1
    g[9:11] = xs.mean() / w, ys.mean() / h
    d = ctx["depth"][ys, xs]
    ok = d > 0
    g[11] = ok.mean()
    rgb = ctx["rgb"][ys, xs]
    mu = rgb.mean(0)
    g[32:35], g[35:38] = mu, rgb.std(0)
    g[38], g[39] = mu.max() - mu.min(), mu.mean()
    if ok.sum() >= 5:
        d, z, xy = d[ok], ctx["height"][ys[ok], xs[ok]], ctx["xy"][ys[ok], xs[ok]]
        rel = xy - ctx["cam"]
        g[12], g[13] = np.median(d), np.median(np.hypot(rel[:, 0], rel[:, 1]))
        g[14:19] = _pct(z, [2, 10, 50, 90, 98])
        g[19] = g[18] - g[14]
        c = xy - xy.mean(0)
        ev, vec = np.linalg.eigh(c.T @ c / len(c) + 1e-9 * np.eye(2))
        pa = c @ vec[:, ::-1]  # major axis first
        lo, hi = _pct(pa[:, 0], [5, 95]), _pct(pa[:, 1], [5, 95])
        g[20], g[21] = lo[1] - lo[0], hi[1] - hi[0]
        g[22], g[23] = np.ptp(pa[:, 0]), np.ptp(pa[:, 1])
        view = rel.mean(0)
        view = view / max(float(np.linalg.norm(view)), 1e-9)
        along, across = rel @ view, rel @ np.array([-view[1], view[0]])
        a5, c5 = _pct(along, [5, 95]), _pct(across, [5, 95])
        g[24], g[25] = c5[1] - c5[0], a5[1] - a5[0]
        g[26] = g[20] * g[21]
        g[27] = float((d ** 2).sum()) * ctx["cell"]
        g[28] = g[27] / max(g[19] * g[24], 1e-3)
        g[29], g[30], g[31] = (z < 0.15).mean(), (z > 1.0).mean(), z.std()
    else:
        g[40] = 1.0
    return np.concatenate([inst.class_probs, hist, inst.colour_probs, inst.material_probs, f.mean(1), f.std(1),
                           g]).astype(np.float32)


class InstanceNet(nn.Module):
    """Standardised features -> class logits (an MLP); `temperature` calibrates its softmax."""

    def __init__(self, n_in: int = N_FEATURES, hidden: tuple[int, ...] = (256, 128), n_out: int = N_CAT,
                 dropout: float = 0.1):
        super().__init__()
        self.register_buffer("mean", torch.zeros(n_in))
        self.register_buffer("std", torch.ones(n_in))
        self.register_buffer("temperature", torch.ones(()))
        layers: list[nn.Module] = []
        k = n_in
        for hdim in hidden:
            layers += [nn.Linear(k, hdim), nn.ReLU(), nn.Dropout(dropout)]
            k = hdim
        layers.append(nn.Linear(k, n_out))
        self.mlp = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.mlp((x - self.mean) / self.std)

    def probs(self, x: np.ndarray) -> np.ndarray:
        """Calibrated class probabilities of feature rows `x` (N, N_FEATURES)."""
        self.eval()
        with torch.inference_mode():
            return torch.softmax(self(torch.as_tensor(x, dtype=torch.float32)) / self.temperature, -1).numpy()


def load_classifier(folder: str | Path) -> tuple[InstanceNet, dict] | None:
    """(classifier, its meta) from <folder>/instance.safetensors + instance.json, or None when absent."""
    from safetensors.torch import load_file
    folder = Path(folder)
    wf, mf = folder / "instance.safetensors", folder / "instance.json"
    if not (wf.is_file() and mf.is_file()):
        return None
    with open(mf, encoding="utf-8") as fh:
        meta = json.load(fh)
    if tuple(meta["categories"]) != CATEGORIES or int(meta["features"]) != N_FEATURES:
        raise ValueError(f"{mf}: the instance classifier's label set or features differ from this code; retrain "
                         "(`nacbot train perception --stage instances`)")
    net = InstanceNet(N_FEATURES, tuple(meta["hidden"]), N_CAT, 0.0)
    net.load_state_dict(load_file(str(wf)))
    net.eval()
    return net, meta
