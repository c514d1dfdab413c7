"""One frame through the stages: detect (caption/verify/segment) → back-project → fuse into memory."""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from vlmnode.frame import Detection, Frame
from vlmnode.memory import MemObject, ObjectMemory, Observation, UpdateResult
from vlmnode.projection import aabb, box_centre_known_size, depth_inliers, mask_cloud, project


@dataclass
class FrameResult:
    """What one processed frame produced."""
    detections: list[Detection]  # localised detections of this frame (verified or uncertain)
    observations: list[Observation]
    update: UpdateResult
    timings: dict[str, float] = field(default_factory=dict)  # ms per stage

    def current_objects(self) -> list[dict]:
        """The `/vlm/detections` entries of this frame."""
        out = []
        for d, o, oid in zip(self.detections, self.observations, self.update.ids):
            out.append({"id": oid, "label": d.label, "attributes": list(d.attributes),
                        "confidence": round(float(d.confidence), 4), "uncertain": bool(d.uncertain),
                        "position": [round(float(v), 4) for v in o.position], "bbox": list(d.bbox),
                        "mask_area": int(d.mask.sum()),
                        "size": None if o.size is None else [round(float(v), 4) for v in o.size],
                        "yaw": round(float(o.yaw), 4), "room": d.room})
        return out


class Pipeline:
    """Backend + geometry + memory, independent of the bus (the node and the bench both use it)."""

    def __init__(self, cfg, backend, memory: ObjectMemory):
        self.cfg, self.backend, self.memory = cfg, backend, memory

    def localise(self, frame: Frame, det: Detection) -> Observation | None:
        """Back-project a detection's mask to a map-frame box centre (None when it has no depth)."""
        cfg = self.cfg
        cloud = mask_cloud(det.mask, frame.depth, frame.k, frame.t_map_cam, cfg.max_depth,
                           cfg.depth_stride, cfg.pixel_offset)
        if len(cloud.points) < 5:
            return None
        area = int(det.mask.sum())
        if det.size is not None:
            pos, q_axes = box_centre_known_size(cloud, det.size, det.yaw or 0.0, frame.cam_pos)
            size, pts = np.asarray(det.size, float), None
            # per map axis: box-axis qualities rotated by yaw (x/y mix), z as is
            c, s_ = abs(np.cos(det.yaw or 0.0)), abs(np.sin(det.yaw or 0.0))
            q_map = np.array([c * q_axes[0] + s_ * q_axes[1], s_ * q_axes[0] + c * q_axes[1], q_axes[2]])
            quality = q_map * (min(1.0, cloud.n_pixels / 400.0) + 0.05)
        else:
            keep = depth_inliers(cloud.points, frame.cam_pos)
            pts = cloud.points[keep]
            if len(pts) < 5:
                return None
            pos, _ = aabb(pts)
            size, quality = None, min(1.0, len(pts) / 400.0)
        return Observation(label=det.label, confidence=det.confidence, position=pos, uncertain=det.uncertain,
                           attributes=list(det.attributes), size=size, yaw=float(det.yaw or 0.0), points=pts,
                           bbox=list(det.bbox), mask_area=area, object_id=det.object_id, room=det.room,
                           quality=quality)

    def should_see(self, frame: Frame):
        """Predicate: would this memory object be in view (and not hidden) in this frame?"""
        h, w = frame.depth.shape
        t_cam_map = np.linalg.inv(frame.t_map_cam)
        margin_u, margin_v = 0.05 * w, 0.05 * h

        def pred(m: MemObject) -> bool:
            pc = m.position @ t_cam_map[:3, :3].T + t_cam_map[:3, 3]
            (u, v), z = project(frame.k, pc[None, :])[0][0], pc[2]
            if not (0.2 < z < self.cfg.max_depth):
                return False
            if not (margin_u <= u < w - margin_u and margin_v <= v < h - margin_v):
                return False
            d = float(frame.depth[int(v), int(u)])
            reach = float(np.max(m.size)) / 2.0 + 0.15 if m.size is not None else 0.3
            return not (np.isfinite(d) and 0 < d < z - reach)  # something nearer hides it
        return pred

    def run(self, frame: Frame) -> FrameResult:
        """Process one frame end to end; raises ValueError on unusable input."""
        _check_frame(frame)
        t0 = time.perf_counter()
        dets = self.backend.detect(frame)
        t1 = time.perf_counter()
        kept, obs = [], []
        for d in dets:
            o = self.localise(frame, d)
            if o is not None:
                kept.append(d)
                obs.append(o)
        t2 = time.perf_counter()
        upd = self.memory.update(obs, frame.stamp, self.should_see(frame))
        t3 = time.perf_counter()
        timings = {k: float(v) for k, v in getattr(self.backend, "timings", {}).items()}
        timings.update(detect_ms=(t1 - t0) * 1e3, project_ms=(t2 - t1) * 1e3, memory_ms=(t3 - t2) * 1e3)
        return FrameResult(kept, obs, upd, timings)


def _check_frame(f: Frame) -> None:
    if f.rgb.ndim != 3 or f.rgb.shape[2] != 3:
        raise ValueError(f"colour image must be H×W×3, got {f.rgb.shape}")
    if f.depth.shape != f.rgb.shape[:2]:
        raise ValueError(f"depth {f.depth.shape} and colour {f.rgb.shape[:2]} image sizes differ")
    if f.seg is not None and f.seg.shape != f.depth.shape:
        raise ValueError(f"segmentation {f.seg.shape} and depth {f.depth.shape} image sizes differ")
    k = np.asarray(f.k, float)
    if k.shape != (3, 3) or not np.all(np.isfinite(k)) or k[0, 0] <= 0 or k[1, 1] <= 0:
        raise ValueError(f"camera K must be a finite 3×3 with fx, fy > 0, got {k.ravel().tolist()}")
