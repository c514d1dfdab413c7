"""Images the page shows: camera frames as RGB arrays, base64 thumbnails decoded."""
from __future__ import annotations

import base64
import io

import numpy as np

from agent.core.msgs import Image, image_to_array


def to_rgb(img: Image) -> np.ndarray:
    """An (H, W, 3) uint8 view/copy of an rgb8, bgr8 or mono8 Image; ValueError otherwise."""
    arr = image_to_array(img)
    if img.encoding == "rgb8":
        return arr
    if img.encoding == "bgr8":
        return arr[..., ::-1]
    if img.encoding == "mono8":
        return np.repeat(arr[..., None], 3, axis=2)
    raise ValueError(f"camera view needs rgb8/bgr8/mono8, got {img.encoding!r}")


def decode_png_b64(data: str) -> np.ndarray | None:
    """Decode a base64 PNG/JPEG into an RGB array; None when it is not a readable image."""
    from PIL import Image as PILImage
    try:
        if data.startswith("data:"):
            data = data.split(",", 1)[1]
        with PILImage.open(io.BytesIO(base64.b64decode(data, validate=False))) as im:
            return np.asarray(im.convert("RGB"))
    except Exception:
        return None
