"""The annotated camera image for the page: masks, boxes, labels and confidences drawn on the frame."""
from __future__ import annotations

import base64
import io
from typing import Sequence

import numpy as np

PALETTE = np.array([(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48),
                    (145, 30, 180), (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212)], np.float32)


def annotate(rgb: np.ndarray, detections: Sequence, ids: Sequence[str] | None = None, alpha: float = 0.45) -> np.ndarray:
    """rgb uint8 H×W×3 with each detection's mask tinted, its box outlined and 'label 0.93' written."""
    from PIL import Image, ImageDraw
    out = rgb.astype(np.float32).copy()
    for i, d in enumerate(detections):
        col = PALETTE[i % len(PALETTE)] if not d.uncertain else np.array((160, 160, 160), np.float32)
        out[d.mask] = (1 - alpha) * out[d.mask] + alpha * col
    img = Image.fromarray(out.clip(0, 255).astype(np.uint8))
    dr = ImageDraw.Draw(img)
    for i, d in enumerate(detections):
        col = tuple(int(c) for c in (PALETTE[i % len(PALETTE)] if not d.uncertain else (160, 160, 160)))
        u0, v0, u1, v1 = d.bbox
        dr.rectangle([u0, v0, u1, v1], outline=col, width=1)
        text = f"{d.label}{'?' if d.uncertain else ''} {d.confidence:.2f}"
        ty = max(0, v0 - 11)
        tw = dr.textlength(text) if hasattr(dr, "textlength") else 6 * len(text)
        dr.rectangle([u0, ty, u0 + tw + 2, ty + 10], fill=(0, 0, 0))
        dr.text((u0 + 1, ty), text, fill=col)
    return np.asarray(img, np.uint8)


def png_b64(rgb: np.ndarray) -> str:
    """Base64 PNG of an rgb uint8 image (for JSON replies)."""
    from PIL import Image
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb, np.uint8)).save(buf, format="PNG")
    return base64.b64encode(buf.getvalue()).decode("ascii")
