"""The nacbot-vision network: a compact RGB-D encoder–decoder with per-pixel heads.

Heads (Panoptic-DeepLab style): category logits (background, known categories, "other"), an instance-centre
heatmap, per-pixel offsets to the instance centre (pixels of the reduced image), colour and material logits.
Input is the camera frame reduced to INPUT_HW: rgb, depth, depth validity and each pixel's height above the
floor (map-frame z from depth and the camera pose, which the robot knows from TF): the height tells a table top
from a seat or the floor far better than colour does.
"""
from __future__ import annotations

import numpy as np
import torch
from torch import nn
import torch.nn.functional as F

from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS

INPUT_HW = (120, 160)  # px (h, w) the network sees; masks are scaled back to the camera's size
MAX_DEPTH = 8.0  # m, depth beyond this counts as no return
IN_CHANNELS = 6  # network input channels (to_input)


def sample_index(n_out: int, n_in: int) -> np.ndarray:
    """Index of the full-size row (column) each reduced row (column) samples."""
    return np.minimum(((np.arange(n_out) + 0.5) * n_in / n_out).astype(int), n_in - 1)


_rows = sample_index


def reduce_labels(img: np.ndarray, hw: tuple[int, int] = INPUT_HW) -> np.ndarray:
    """Nearest-pixel reduction (labels, depth): the same pixels for every map of a frame."""
    return img[_rows(hw[0], img.shape[0])][:, _rows(hw[1], img.shape[1])]


def reduce_frame(rgb: np.ndarray, depth: np.ndarray, k: np.ndarray, t_map_cam: np.ndarray,
                 hw: tuple[int, int] = INPUT_HW) -> np.ndarray:
    """(h, w, 5) float16: rgb in [0, 1] (block mean when the size is a multiple of hw), depth m (0 = none) and
    map-frame height m of that depth return (0 where there is none)."""
    from vlmnode.projection import pixel_heights
    H, W = depth.shape
    h, w = hw
    if H % h == 0 and W % w == 0:
        fy, fx = H // h, W // w
        col = rgb.reshape(h, fy, w, fx, 3).mean(axis=(1, 3), dtype=np.float32) / 255.0
    else:
        col = reduce_labels(rgb, hw).astype(np.float32) / 255.0
    d = reduce_labels(np.asarray(depth, np.float32), hw)
    ok = np.isfinite(d) & (d > 0) & (d <= MAX_DEPTH)
    d = np.where(ok, d, 0.0)
    z = reduce_labels(pixel_heights(np.asarray(depth, np.float32), k, t_map_cam), hw)
    z = np.where(ok & np.isfinite(z), np.clip(z, -1.0, 4.0), 0.0)
    return np.concatenate([col, d[..., None], z[..., None]], axis=-1).astype(np.float16)


def to_input(x: np.ndarray | torch.Tensor) -> torch.Tensor:
    """(N, h, w, 5) reduced frames -> (N, 6, h, w) network input (normalised colour, depth, validity, height)."""
    t = torch.as_tensor(x).float()
    col = (t[..., :3] - 0.5) / 0.25
    d = t[..., 3:4]
    valid = (d > 0).float()
    dn = torch.where(d > 0, d / 2.0 - 1.5, torch.full_like(d, -2.0))
    zn = torch.where(d > 0, t[..., 4:5] - 0.75, torch.full_like(d, -2.0))
    return torch.cat([col, dn, valid, zn], dim=-1).permute(0, 3, 1, 2).contiguous()


def _cbr(cin: int, cout: int, stride: int = 1, dil: int = 1) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, 3, stride, padding=dil, dilation=dil, bias=False),
                         nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class VisionNet(nn.Module):
    """U-shaped encoder–decoder, 4 downsamplings; one light layer and the heads at the input resolution."""

    def __init__(self, width: int = 16):
        super().__init__()
        c = [width, width * 2, width * 3, width * 4, width * 6]
        self.stem = _cbr(IN_CHANNELS, c[0])
        self.down = nn.ModuleList([nn.Sequential(_cbr(c[i], c[i + 1], 2), _cbr(c[i + 1], c[i + 1]))
                                   for i in range(4)])
        self.context = nn.Sequential(_cbr(c[4], c[4], dil=2), _cbr(c[4], c[4], dil=1))
        self.up = nn.ModuleList([_cbr(c[i + 1] + c[i], c[i]) for i in reversed(range(1, 4))])
        self.fine = _cbr(c[1] + c[0], c[0])
        self.n_cat, self.n_col, self.n_mat = len(CATEGORIES), len(COLOURS), len(MATERIALS)
        self.head = nn.Conv2d(c[0], self.n_cat + 3 + self.n_col + self.n_mat, 1)

    def forward(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        feats = [self.stem(x)]
        for d in self.down:
            feats.append(d(feats[-1]))
        y = self.context(feats[-1])
        for i, up in enumerate(self.up):
            skip = feats[-2 - i]
            y = F.interpolate(y, size=skip.shape[-2:], mode="bilinear", align_corners=False)
            y = up(torch.cat([y, skip], dim=1))
        y = F.interpolate(y, size=feats[0].shape[-2:], mode="bilinear", align_corners=False)
        feat = self.fine(torch.cat([y, feats[0]], dim=1))
        out = self.head(feat)
        a, b = self.n_cat, self.n_cat + 3
        # "feat": the per-pixel features the heads read, mean-pooled over an instance by vlmnode.learn.instance
        return {"cat": out[:, :a], "centre": torch.sigmoid(out[:, a]), "offset": out[:, a + 1:b] * 10.0,
                "colour": out[:, b:b + self.n_col], "material": out[:, b + self.n_col:], "feat": feat}


def fuse_for_inference(model: VisionNet) -> VisionNet:
    """Fold every BatchNorm into its convolution (eval mode, same outputs, fewer passes over the image)."""
    model.eval()
    for mod in model.modules():
        if isinstance(mod, nn.Sequential) and len(mod) == 3 and isinstance(mod[0], nn.Conv2d) \
                and isinstance(mod[1], nn.BatchNorm2d):
            conv, bn = mod[0], mod[1]
            scale = bn.weight.detach() / torch.sqrt(bn.running_var + bn.eps)
            fused = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, conv.stride, conv.padding,
                              conv.dilation, bias=True)
            with torch.no_grad():
                fused.weight.copy_(conv.weight * scale[:, None, None, None])
                fused.bias.copy_(bn.bias - bn.running_mean * scale)
            mod[0], mod[1] = fused, nn.Identity()
    return model
