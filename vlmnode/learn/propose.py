"""Class-agnostic geometric proposals: what stands above the floor that no network instance covers.

The per-pixel network calls some objects background (white appliances: sink, toilet, fridge; a tv on its wall),
so grouping never proposes them and the whole-instance classifier never sees them. From depth and the camera
pose alone, every reduced pixel whose point lies above the floor (height > `min_height`) and outside every
network instance is a candidate; candidates are split at depth steps (`group._components`, with a tighter step)
into connected regions, and a region that is one large vertical plane (a piece of wall) is left out. Each other
region becomes an extra `Instance`, voted like a network instance from the network's per-pixel probabilities;
the whole-instance classifier (trained on such proposals too, `train_instances`) names it or calls it
background ("not an object") and drops it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import torch
import torch.nn.functional as F

from vlmnode.learn.group import GroupParams, Instance, _components


@dataclass
class ProposeParams:
    """Thresholds of the geometric proposals (metres; reduced-image pixels)."""
    min_height: float = 0.03  # m above the floor a point needs (the floor itself is never a proposal)
    edge_abs: float = 0.03  # m, depth step a + b·depth that splits two regions (tighter than grouping's: an
    edge_rel: float = 0.02  # object standing against a wall is only a few cm in front of it)
    min_pixels: int = 24  # px a region needs (as GroupParams.min_pixels)
    covered_dilate: int = 1  # px the network instances' union is grown by (their rims are not new objects)
    wall_flat: float = 0.03  # m, a region whose points lie within this of one plane (rms) ...
    wall_vertical: float = 0.25  # ... whose normal is this close to horizontal (|n_z|) ...
    wall_extent: float = 1.6  # m ... and that spans this much along the plane or reaches wall_top: a wall piece
    wall_top: float = 2.3  # m
    max_proposals: int = 12  # most proposals per frame (largest first)


def _grow(mask: np.ndarray, r: int) -> np.ndarray:
    if r <= 0:
        return mask
    from scipy import ndimage
    return ndimage.binary_dilation(mask, iterations=r)


def is_wall(pts: np.ndarray, p: ProposeParams) -> bool:
    """Whether points (N×3, map frame: x, y, height) are one large vertical plane."""
    if len(pts) < 5:
        return False
    c = pts - pts.mean(0)
    ev, vec = np.linalg.eigh(c.T @ c / len(c))
    rms, normal = float(np.sqrt(max(ev[0], 0.0))), vec[:, 0]
    if rms > p.wall_flat or abs(float(normal[2])) > p.wall_vertical:
        return False
    span = float(np.ptp(c @ vec[:, 2]))
    return span >= p.wall_extent or float(np.percentile(pts[:, 2], 98)) >= p.wall_top


def propose(out: dict[str, torch.Tensor], insts: list[Instance], depth: np.ndarray, height: np.ndarray,
            xy: np.ndarray, p: ProposeParams | None = None, gp: GroupParams | None = None) -> list[Instance]:
    """Extra instances (see the module docstring) of one frame: `depth` and `height` (m, reduced size, 0 = none),
    `xy` (h×w×2 map-frame x, y of each reduced pixel) and the network's instances `insts` of that frame."""
    p = p or ProposeParams()
    cand = (depth > 0) & (height > p.min_height)
    if insts:
        covered = np.zeros(depth.shape, bool)
        for inst in insts:
            covered |= inst.mask
        cand &= ~_grow(covered, p.covered_dilate)
    if int(cand.sum()) < p.min_pixels:
        return []
    gp = replace(gp or GroupParams(), edge_abs=p.edge_abs, edge_rel=p.edge_rel)
    lab, k = _components(cand, depth, gp)
    if not k:
        return []
    flat = lab.ravel()
    n = np.bincount(flat, minlength=k + 1)
    big = [j for j in np.argsort(-n[1:]) + 1 if n[j] >= p.min_pixels]
    if not big:
        return []
    regions = []
    for j in big:
        m = lab == j
        if not is_wall(np.concatenate([xy[m], height[m][:, None]], 1), p):
            regions.append(m)
        if len(regions) >= p.max_proposals:
            break
    if not regions:
        return []
    sel = torch.from_numpy(np.logical_or.reduce(regions))  # softmaxes of the proposed pixels only
    probs = [F.softmax(out[key][0].float()[:, sel], dim=0).numpy() for key in ("cat", "colour", "material")]
    where = np.zeros(depth.shape, np.int64)
    where[sel.numpy()] = np.arange(int(sel.sum()))
    result: list[Instance] = []
    for m in regions:
        at = where[m]
        cp, col, mat = (a[:, at].mean(1) for a in probs)
        cp[0] = 0.0  # as for network instances: the vote is over the object classes
        c = int(cp.argmax())
        result.append(Instance(m, c, float(cp[c] / max(float(cp.sum()), 1e-9)), cp, col, mat))
    return result
