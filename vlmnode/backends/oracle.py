"""Oracle perception: masks from the simulator's segmentation, labels and attributes from scene metadata."""
from __future__ import annotations

import logging
import time

import numpy as np

from vlmnode.frame import Detection, Frame
from vlmnode.projection import mask_bbox, valid_depth
from vlmnode.verify import decide

log = logging.getLogger("nacbot.vlm.oracle")
PERCEPTION = "simulator ground truth"


class OracleBackend:
    """Simulator ground truth: every visible seg id with metadata becomes a verified detection."""
    perception = PERCEPTION
    needs_segmentation = True

    def __init__(self, cfg):
        self.cfg = cfg
        self.by_seg: dict[int, dict] = {}
        self.timings: dict[str, float] = {}
        self._warned: set[int] = set()

    def set_scene_objects(self, objects: list[dict]) -> None:
        """Index `/sim/objects` entries by seg_id; entries without one are skipped."""
        by_seg = {}
        for o in objects:
            if not isinstance(o, dict) or "seg_id" not in o or "category" not in o:
                raise ValueError(f"/sim/objects entry needs 'seg_id' and 'category': {o!r}")
            by_seg[int(o["seg_id"])] = o
        self.by_seg = by_seg

    def detect(self, frame: Frame) -> list[Detection]:
        """One detection per visible seg id (mask ≥ min_mask_px); labels verified by metadata."""
        t0 = time.perf_counter()
        if frame.seg is None:
            raise ValueError("oracle perception needs /camera/segmentation/image_raw for every frame")
        # only what the depth sensor reaches is "seen" (beyond max_depth nothing can be localised either)
        seg = np.where(valid_depth(frame.depth, self.cfg.max_depth), frame.seg, 0)
        flat = seg.ravel()
        if flat.size and 0 <= int(flat.min()) and int(flat.max()) < 1 << 20:  # seg ids are small: count, not sort
            counts = np.bincount(flat)
            ids = np.flatnonzero(counts)
            counts = counts[ids]
        else:
            ids, counts = np.unique(seg, return_counts=True)
        t1 = time.perf_counter()
        dets = []
        for sid, n in zip(ids.tolist(), counts.tolist()):
            if sid == 0 or n < self.cfg.min_mask_px:
                continue
            meta = self.by_seg.get(sid)
            if meta is None:
                if sid not in self._warned:
                    self._warned.add(sid)
                    log.warning("seg id %d has no /sim/objects entry (yet); ignored", sid)
                continue
            mask = seg == sid
            label = str(meta["category"])
            cands = [(label, 1.0)]
            label, conf, uncertain = decide(cands, self.cfg.threshold)
            dets.append(Detection(
                label=label, confidence=conf, mask=mask, bbox=mask_bbox(mask),
                attributes=[str(a) for a in (meta.get("attributes") or [])], candidates=cands,
                uncertain=uncertain, object_id=str(meta.get("id", f"{label}_{sid}")),
                size=[float(v) for v in meta["size"]] if meta.get("size") is not None else None,
                yaw=float(meta.get("yaw") or 0.0), room=meta.get("room")))
        t2 = time.perf_counter()
        self.timings = {"caption_ms": 0.0, "verify_ms": (t2 - t1) * 1e3, "segment_ms": (t1 - t0) * 1e3}
        return dets
