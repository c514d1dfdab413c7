"""From the network's per-pixel outputs to instances: centre peaks, offset voting, class and attribute votes."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F


@dataclass
class GroupParams:
    """Post-processing thresholds (reduced-image pixels)."""
    centre_threshold: float = 0.15  # heatmap value a peak needs to be an instance centre
    nms_kernel: int = 7  # px, peaks are maxima over this window
    max_instances: int = 48  # most centres kept per frame
    min_pixels: int = 8  # px of the reduced image an instance needs


@dataclass
class Instance:
    """One grouped instance in the reduced image."""
    mask: np.ndarray  # h×w bool
    category: int  # class index (vote of its pixels)
    confidence: float  # mean probability of that class over its pixels
    class_probs: np.ndarray  # mean class probabilities over its pixels
    colour_probs: np.ndarray  # mean colour probabilities over its pixels
    material_probs: np.ndarray  # mean material probabilities over its pixels


def group(out: dict[str, torch.Tensor], p: GroupParams) -> list[Instance]:
    """Instances of one frame from the network outputs of a batch of one."""
    cat = F.softmax(out["cat"][0].float(), dim=0)  # C×h×w
    heat = out["centre"][0].float()
    off = out["offset"][0].float()
    h, w = heat.shape
    thing = cat.argmax(0) != 0
    if not bool(thing.any()):
        return []
    pooled = F.max_pool2d(heat[None, None], p.nms_kernel, 1, p.nms_kernel // 2)[0, 0]
    peaks = torch.nonzero((heat == pooled) & (heat > p.centre_threshold))
    if len(peaks) > p.max_instances:
        top = torch.argsort(heat[peaks[:, 0], peaks[:, 1]], descending=True)[:p.max_instances]
        peaks = peaks[top]
    ys, xs = torch.nonzero(thing, as_tuple=True)
    if len(peaks) == 0:
        peaks = torch.stack([ys.float().mean().round().long(), xs.float().mean().round().long()])[None]
    vy = ys.float() + off[0, ys, xs]
    vx = xs.float() + off[1, ys, xs]
    d = (vy[:, None] - peaks[None, :, 0].float()) ** 2 + (vx[:, None] - peaks[None, :, 1].float()) ** 2
    owner = d.argmin(1)
    k = len(peaks)
    counts = torch.bincount(owner, minlength=k)
    sums = {}
    for key, logits in (("cat", None), ("colour", out["colour"][0]), ("material", out["material"][0])):
        probs = cat if logits is None else F.softmax(logits.float(), dim=0)
        sums[key] = torch.zeros(k, probs.shape[0]).index_add_(0, owner, probs[:, ys, xs].T)
    lab = np.full((h, w), -1, np.int64)
    lab[ys.numpy(), xs.numpy()] = owner.numpy()
    result = []
    for j in range(k):
        n = int(counts[j])
        if n < p.min_pixels:
            continue
        cp = sums["cat"][j] / n
        cp[0] = 0.0  # a thing pixel's class is never background
        c = int(cp.argmax())
        result.append(Instance(lab == j, c, float(cp[c] / max(float(cp.sum()), 1e-9)), cp.numpy(),
                               (sums["colour"][j] / n).numpy(), (sums["material"][j] / n).numpy()))
    return result


def centre_targets(inst: np.ndarray, sigma: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """(heatmap h×w, offsets 2×h×w) training targets of an instance-id map (0 = background)."""
    h, w = inst.shape
    heat = np.zeros((h, w), np.float32)
    off = np.zeros((2, h, w), np.float32)
    yy, xx = np.mgrid[0:h, 0:w]
    for i in np.unique(inst):
        if i == 0:
            continue
        m = inst == i
        cy, cx = float(yy[m].mean()), float(xx[m].mean())
        r = int(3 * sigma) + 1
        y0, y1, x0, x1 = max(0, int(cy) - r), min(h, int(cy) + r + 2), max(0, int(cx) - r), min(w, int(cx) + r + 2)
        g = np.exp(-((yy[y0:y1, x0:x1] - cy) ** 2 + (xx[y0:y1, x0:x1] - cx) ** 2) / (2 * sigma ** 2))
        heat[y0:y1, x0:x1] = np.maximum(heat[y0:y1, x0:x1], g)
        off[0][m] = cy - yy[m]
        off[1][m] = cx - xx[m]
    return heat, off
