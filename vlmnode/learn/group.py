"""From the network's per-pixel outputs to instances, then class and attribute votes over each instance's pixels.

Two groupings: "components" (the default): connected regions of object pixels that no depth step crosses;
"centres": Panoptic-DeepLab centre peaks and offset voting (needs a trained centre head; the committed
weights' centre head never learned to fire, validation recall 0.29 against 0.60 for components).
"""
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
    # px of the reduced image an instance needs (validation: 8 -> 24 px, recall 0.73 -> 0.72, precision 0.43 -> 0.56)
    min_pixels: int = 24
    mode: str = "components"  # "components" (object pixels split at depth steps) | "centres" (centre voting)
    edge_abs: float = 0.05  # m, a depth step between neighbouring pixels above edge_abs + edge_rel·depth
    edge_rel: float = 0.04  # separates two instances ("components" mode)
    # neighbouring components (touching within merge_radius px) are one instance when the median depth step
    # along their contact is below merge_gap + merge_rel·depth and their class votes agree (cosine >= merge_sim):
    # a chair's legs, seat and back, a door's jamb and lintel; 0 turns merging off. Chosen on training-range
    # scenes (never a bench scene)
    merge_gap: float = 0.5  # m
    merge_rel: float = 0.0  # m/m
    merge_sim: float = 0.5
    merge_radius: int = 2  # px
    merge_contact: int = 3  # boundary pixel pairs two components need to touch
    # components of the same class (cosine >= bridge_sim) whose camera-frame boxes are within bridge_gap m are one
    # instance even when not touching in the image: table legs under their top, a door's two jambs (door: wider,
    # its opening is the whole point); needs the pixel rays (`group(..., rays=)`)
    bridge_gap: float = 0.3  # m
    bridge_sim: float = 0.9
    bridge_wide: tuple[tuple[str, float], ...] = (("door", 1.1),)  # (category, m) wider bridges

    def __post_init__(self) -> None:
        if self.mode not in ("components", "centres"):
            raise ValueError(f"GroupParams.mode must be 'components' or 'centres', got {self.mode!r}")


@dataclass
class Instance:
    """One grouped instance in the reduced image."""
    mask: np.ndarray  # h×w bool
    category: int  # class index (vote of its pixels)
    confidence: float  # mean probability of that class over its pixels
    class_probs: np.ndarray  # mean class probabilities over its pixels
    colour_probs: np.ndarray  # mean colour probabilities over its pixels
    material_probs: np.ndarray  # mean material probabilities over its pixels
    yaw: float | None = None  # rad, box yaw from its visible points when its category has a size prior


def _components(thing: np.ndarray, depth: np.ndarray, p: GroupParams) -> tuple[np.ndarray, int]:
    """Labels (0 = none) of 4-connected object regions that no depth step crosses; a pixel on a step joins the
    neighbouring region of nearest depth when that neighbour is within the step tolerance."""
    from scipy import ndimage
    h, w = depth.shape
    tol = p.edge_abs + p.edge_rel * depth
    step = np.zeros((h, w), bool)
    step[1:] |= np.abs(depth[1:] - depth[:-1]) > tol[1:]
    step[:, 1:] |= np.abs(depth[:, 1:] - depth[:, :-1]) > tol[:, 1:]
    lab, k = ndimage.label(thing & ~step)
    todo = thing & step
    if k and todo.any():
        best_d = np.full((h, w), np.inf)
        best_l = np.zeros((h, w), lab.dtype)
        for dy, dx in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nl = np.zeros_like(lab)
            nd = np.full((h, w), np.inf)
            ys, yd = (slice(dy, None), slice(None, -dy)) if dy > 0 else (slice(None, dy or None), slice(-dy, None))
            xs, xd = (slice(dx, None), slice(None, -dx)) if dx > 0 else (slice(None, dx or None), slice(-dx, None))
            if dy == 0:
                ys = yd = slice(None)
            if dx == 0:
                xs = xd = slice(None)
            nl[yd, xd] = lab[ys, xs]
            nd[yd, xd] = depth[ys, xs]
            diff = np.abs(nd - depth)
            better = todo & (nl > 0) & (diff < best_d) & (diff <= tol)
            best_d[better], best_l[better] = diff[better], nl[better]
        lab = np.where(todo & (best_l > 0), best_l, lab)
    return lab, k


def group(out: dict[str, torch.Tensor], p: GroupParams, depth: np.ndarray | None = None,
          rays: tuple[np.ndarray, np.ndarray] | None = None) -> list[Instance]:
    """Instances of one frame from the network outputs of a batch of one; `depth` (m, reduced size, 0 = none)
    is needed by the "components" mode, `rays` ((x/z per column, y/z per row) of the reduced pixels) by bridging."""
    if p.mode == "components":
        if depth is None:
            raise ValueError("GroupParams.mode 'components' needs the reduced depth image")
        return _group_components(out, np.asarray(depth, np.float32), p, rays)
    return _group_centres(out, p)


def _group_components(out: dict[str, torch.Tensor], depth: np.ndarray, p: GroupParams,
                      rays: tuple[np.ndarray, np.ndarray] | None = None) -> list[Instance]:
    cat = F.softmax(out["cat"][0].float(), dim=0).numpy()  # C×h×w
    col = F.softmax(out["colour"][0].float(), dim=0).numpy()
    mat = F.softmax(out["material"][0].float(), dim=0).numpy()
    thing = cat.argmax(0) != 0
    if not thing.any():
        return []
    lab, k = _components(thing, depth, p)
    if p.merge_gap > 0 and k > 1:
        lab, k = _merge(lab, k, cat, depth, p)
    if rays is not None and p.bridge_gap > 0 and k > 1:
        lab, k = _bridge(lab, k, cat, depth, rays, p)
    flat = lab.ravel()
    n = np.bincount(flat, minlength=k + 1)
    sums = [np.stack([np.bincount(flat, weights=a[c].ravel(), minlength=k + 1) for c in range(a.shape[0])], 1)
            for a in (cat, col, mat)]
    keep = [j for j in np.argsort(-n[1:]) + 1 if n[j] >= p.min_pixels][:p.max_instances]
    result = []
    for j in keep:
        cp = sums[0][j] / n[j]
        cp[0] = 0.0  # an object pixel's class is never background
        c = int(cp.argmax())
        result.append(Instance(lab == j, c, float(cp[c] / max(float(cp.sum()), 1e-9)), cp, sums[1][j] / n[j],
                               sums[2][j] / n[j]))
    return result


def _merge(lab: np.ndarray, k: int, cat: np.ndarray, depth: np.ndarray, p: GroupParams) -> tuple[np.ndarray, int]:
    """Relabelled components after joining touching ones whose contact is shallow and whose classes agree."""
    h, w = lab.shape
    a_l, b_l, steps, dep = [], [], [], []
    for r in range(1, p.merge_radius + 1):
        for dy, dx in ((r, 0), (0, r)):
            la, lb = lab[:h - dy, :w - dx], lab[dy:, dx:]
            sel = (la > 0) & (lb > 0) & (la != lb)
            if sel.any():
                da, db = depth[:h - dy, :w - dx][sel], depth[dy:, dx:][sel]
                a_l.append(np.minimum(la[sel], lb[sel]))
                b_l.append(np.maximum(la[sel], lb[sel]))
                steps.append(np.abs(da - db))
                dep.append(np.minimum(da, db))
    if not a_l:
        return lab, k
    a, b, st, dp = (np.concatenate(v) for v in (a_l, b_l, steps, dep))
    key = a.astype(np.int64) * (k + 1) + b
    flat = lab.ravel()
    n = np.bincount(flat, minlength=k + 1).astype(np.float64)
    probs = np.stack([np.bincount(flat, weights=cat[c].ravel(), minlength=k + 1) for c in range(1, cat.shape[0])], 1)
    probs /= np.maximum(n[:, None], 1.0)
    unit = probs / np.maximum(np.linalg.norm(probs, axis=1, keepdims=True), 1e-9)
    pairs = []
    for kk in np.unique(key):
        sel = key == kk
        if int(sel.sum()) < p.merge_contact:
            continue
        i, j = int(kk // (k + 1)), int(kk % (k + 1))
        step, d = float(np.median(st[sel])), float(np.median(dp[sel]))
        if step <= p.merge_gap + p.merge_rel * d and float(unit[i] @ unit[j]) >= p.merge_sim:
            pairs.append((step, i, j))
    return _relabel(lab, k, pairs)


def _relabel(lab: np.ndarray, k: int, pairs: list[tuple[float, int, int]]) -> tuple[np.ndarray, int]:
    """Join the components of each (key, i, j) pair, smallest key first; labels renumbered 1..k'."""
    parent = np.arange(k + 1)

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    for _, i, j in sorted(pairs):
        ri, rj = root(i), root(j)
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    uniq, new = np.unique([root(i) for i in range(k + 1)], return_inverse=True)  # 0 (no object) stays 0
    return new[lab], len(uniq) - 1


def _bridge(lab: np.ndarray, k: int, cat: np.ndarray, depth: np.ndarray, rays: tuple[np.ndarray, np.ndarray],
            p: GroupParams) -> tuple[np.ndarray, int]:
    """Join same-class components whose camera-frame boxes (5-95 % of their points) are close in 3-D."""
    from vlmnode.learn.classes import CATEGORIES
    ys, xs = np.nonzero(lab)
    ids = lab[ys, xs]
    z = depth[ys, xs]
    ok = z > 0
    pts = np.stack([rays[0][xs] * z, rays[1][ys] * z, z], 1)
    lo, hi, unit, arg = {}, {}, {}, {}
    for i in range(1, k + 1):
        sel = (ids == i) & ok
        if int(sel.sum()) < 5:
            continue
        lo[i], hi[i] = np.percentile(pts[sel], 5, axis=0), np.percentile(pts[sel], 95, axis=0)
        v = cat[1:, ys[ids == i], xs[ids == i]].mean(axis=1)
        unit[i], arg[i] = v / max(float(np.linalg.norm(v)), 1e-9), int(v.argmax()) + 1
    wide = dict(p.bridge_wide)
    pairs = []
    keys = sorted(lo)
    for a_i, i in enumerate(keys):
        for j in keys[a_i + 1:]:
            if arg[i] != arg[j] or float(unit[i] @ unit[j]) < p.bridge_sim:
                continue
            gap = float(np.linalg.norm(np.maximum(0.0, np.maximum(lo[i] - hi[j], lo[j] - hi[i]))))
            if gap <= wide.get(CATEGORIES[arg[i]], p.bridge_gap):
                pairs.append((gap, i, j))
    return _relabel(lab, k, pairs) if pairs else (lab, k)


def _group_centres(out: dict[str, torch.Tensor], p: GroupParams) -> list[Instance]:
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
