"""Perception breakdowns for the bench: per category, per distance band, attributes, recall within 4 m.

Every ground-truth object visible in a frame (≥ min_mask_px pixels within sensing range) is one record,
matched to the detection of best mask IoU; a match needs IoU ≥ 0.5. Ground truth comes from the bench's
render (segmentation and scene), never from the backend.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from vlmnode.learn.classes import COLOURS, IGNORE, MATERIALS, colour_index, material_index

BANDS = ((0.0, 2.0), (2.0, 4.0), (4.0, 8.0))  # m, camera-to-object horizontal distance bands
MATCH_IOU = 0.5


def frame_records(seg: np.ndarray, in_range: np.ndarray, lut: dict, detections: Sequence, cam_xy,
                  min_px: int) -> list[dict]:
    """One record per visible ground-truth object of a frame (see the module docstring)."""
    ids, counts = np.unique(seg[in_range], return_counts=True)
    out = []
    for sid, n in zip(ids.tolist(), counts.tolist()):
        o = lut.get(sid)
        if sid <= 0 or n < min_px or o is None:
            continue
        g = (seg == sid) & in_range
        best, bd = 0.0, None
        for d in detections:
            inter = int((g & d.mask).sum())
            if inter:
                iou = inter / float((g | d.mask).sum())
                if iou > best:
                    best, bd = iou, d
        rec = {"category": o.category, "pixels": int(n), "iou": best,
               "distance": float(np.hypot(o.position[0] - cam_xy[0], o.position[1] - cam_xy[1])),
               "matched": best >= MATCH_IOU}
        if rec["matched"]:
            rec.update(label=bd.label, uncertain=bool(bd.uncertain), label_ok=bd.label == o.category)
            gc, gm = colour_index(list(o.attributes)), material_index(list(o.attributes))
            words = set(bd.attributes)
            if gc != IGNORE:
                rec["colour_ok"] = COLOURS[gc] in words or (COLOURS[gc] == "gray" and "grey" in words)
            if gm != IGNORE:
                rec["material_ok"] = MATERIALS[gm] in words
        out.append(rec)
    return out


def _share(vals: list[bool]) -> float | None:
    return round(float(np.mean(vals)), 4) if vals else None


def summarise(recs: list[dict]) -> dict:
    """Recall (IoU ≥ 0.5), IoU and label/attribute accuracy of matched objects, uncertain share."""
    matched = [r for r in recs if r["matched"]]
    verified = [r for r in matched if not r["uncertain"]]
    return {"objects": len(recs), "recall": _share([r["matched"] for r in recs]),
            "mask_iou_matched": _share([r["iou"] for r in matched]),
            "label_accuracy": _share([r["label_ok"] for r in matched]),
            "label_accuracy_verified": _share([r["label_ok"] for r in verified]),
            "uncertain_share": _share([r["uncertain"] for r in matched]),
            "colour_accuracy": _share([r["colour_ok"] for r in matched if "colour_ok" in r]),
            "material_accuracy": _share([r["material_ok"] for r in matched if "material_ok" in r])}


def breakdown(recs: list[dict]) -> dict:
    """Headline object-level figures, by category and by distance band."""
    near = [r for r in recs if r["distance"] <= 4.0]
    out = {**{f"objects_{k}": v for k, v in summarise(recs).items()},
           "recall_4m": summarise(near)["recall"],
           "colour_accuracy": summarise(recs)["colour_accuracy"],
           "material_accuracy": summarise(recs)["material_accuracy"],
           "by_category": {c: summarise([r for r in recs if r["category"] == c])
                           for c in sorted({r["category"] for r in recs})},
           "by_distance": {f"{a:g}-{b:g} m": summarise([r for r in recs if a <= r["distance"] < b])
                           for a, b in BANDS}}
    return out
