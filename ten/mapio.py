"""Save and load maps in the Nav2 map_server format (binary PGM + YAML, trinary mode)."""
from __future__ import annotations

import os

import numpy as np
import yaml

FREE_PX, OCC_PX, UNKNOWN_PX = 254, 0, 205


def save_map(path_yaml: str, data: np.ndarray, width: int, height: int, resolution: float,
             origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
             occupied_thresh: float = 0.65, free_thresh: float = 0.196) -> tuple[str, str]:
    """Write ``NAME.yaml`` + ``NAME.pgm`` from OccupancyGrid data (int8, -1 unknown, 0..100)."""
    d = np.asarray(data).reshape(height, width).astype(np.int16)
    img = np.full((height, width), UNKNOWN_PX, np.uint8)
    img[(d >= 0) & (d <= free_thresh * 100)] = FREE_PX
    img[d >= occupied_thresh * 100] = OCC_PX
    img = img[::-1]  # PGM row 0 is the top of the map (largest y)
    base = os.path.splitext(path_yaml)[0]
    pgm = base + ".pgm"
    os.makedirs(os.path.dirname(os.path.abspath(path_yaml)), exist_ok=True)
    with open(pgm, "wb") as f:
        f.write(f"P5\n# nacbot map\n{width} {height}\n255\n".encode("ascii"))
        f.write(img.tobytes())
    meta = {"image": os.path.basename(pgm), "mode": "trinary", "resolution": float(resolution),
            "origin": [float(origin[0]), float(origin[1]), float(origin[2]) if len(origin) > 2 else 0.0],
            "negate": 0, "occupied_thresh": float(occupied_thresh), "free_thresh": float(free_thresh)}
    with open(path_yaml, "w", encoding="utf-8") as f:
        yaml.safe_dump(meta, f, sort_keys=False)
    return path_yaml, pgm


def _read_pgm(path: str) -> np.ndarray:
    with open(path, "rb") as f:
        raw = f.read()
    tokens: list[bytes] = []
    i = 0
    while len(tokens) < 4:  # magic, width, height, maxval (comments allowed)
        while i < len(raw) and raw[i:i + 1].isspace():
            i += 1
        if raw[i:i + 1] == b"#":
            while i < len(raw) and raw[i:i + 1] != b"\n":
                i += 1
            continue
        j = i
        while j < len(raw) and not raw[j:j + 1].isspace():
            j += 1
        tokens.append(raw[i:j])
        i = j
    if tokens[0] != b"P5":
        raise ValueError(f"{path}: only binary PGM (P5) is supported, got {tokens[0]!r}")
    w, h, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    if maxval > 255:
        raise ValueError(f"{path}: 16-bit PGM is not supported")
    body = raw[i + 1:i + 1 + w * h]
    if len(body) != w * h:
        raise ValueError(f"{path}: expected {w * h} pixels, found {len(body)}")
    return np.frombuffer(body, np.uint8).reshape(h, w)


def load_map(path_yaml: str) -> dict:
    """Read a map_server YAML + PGM; returns {"data" int8 row-major, "width", "height", "resolution", "origin"}."""
    with open(path_yaml, encoding="utf-8") as f:
        meta = yaml.safe_load(f)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise ValueError(f"{path_yaml}: missing key {key!r}")
    img_path = meta["image"]
    if not os.path.isabs(img_path):
        img_path = os.path.join(os.path.dirname(os.path.abspath(path_yaml)), img_path)
    img = _read_pgm(img_path)[::-1].astype(np.float64)  # back to row 0 = smallest y
    p = img / 255.0 if meta.get("negate", 0) else (255.0 - img) / 255.0
    occ_t, free_t = float(meta.get("occupied_thresh", 0.65)), float(meta.get("free_thresh", 0.196))
    data = np.full(img.shape, -1, np.int8)
    data[p > occ_t] = 100
    data[p < free_t] = 0
    if meta.get("mode", "trinary") == "scale":
        mid = (p >= free_t) & (p <= occ_t)
        data[mid] = np.rint(p[mid] * 100).astype(np.int8)
    h, w = img.shape
    return {"data": data.reshape(-1), "width": w, "height": h, "resolution": float(meta["resolution"]),
            "origin": tuple(float(v) for v in meta["origin"])}
