"""One frame through the stages: detect (caption/verify/segment) → back-project → fuse into memory."""
from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from vlmnode.frame import Detection, Frame
from vlmnode.memory import MemObject, ObjectMemory, Observation, UpdateResult
from agent.core.geometry import rot_z
from vlmnode.boxfit import FitParams, box_evidence
from vlmnode.projection import aabb, depth_inliers, free_space_probe, mask_cloud, pixel_heights, project
from vlmnode.validate import finite_size, position_problem

log = logging.getLogger("nacbot.vlm.pipeline")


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
        self.rejected: dict[str, int] = {}  # reason -> observations refused before memory (issue K)

    def admissible(self, o: Observation) -> bool:
        """An observation memory may take: a finite position inside the building's bounds, a finite size;
        surface points outside the bounds are dropped. Refusals are counted by reason."""
        bxy = getattr(self.cfg, "bound_xy", 200.0)
        bz = getattr(self.cfg, "bound_z", (-1.0, 5.0))
        why = position_problem(o.position, bxy, bz)
        if why is None and not finite_size(o.size, getattr(self.cfg, "max_object_size", 50.0)):
            why = "size_invalid"
        if why is not None:
            if why not in self.rejected:  # logged once per reason; counted on /vlm/status
                log.warning("refusing a %s observation at %s: %s (further ones are counted)", o.label,
                            np.asarray(o.position).tolist(), why)
            self.rejected[why] = self.rejected.get(why, 0) + 1
            return False
        if o.points is not None and len(o.points):
            p = o.points
            ok = np.all(np.isfinite(p), axis=1) & (np.abs(p[:, 0]) <= bxy) & (np.abs(p[:, 1]) <= bxy) & (
                p[:, 2] >= bz[0]) & (p[:, 2] <= bz[1])
            if not ok.all():
                o.points = p[ok]
        return True

    def fit_params(self) -> FitParams:
        c = self.cfg
        return FitParams(face_tol=c.face_tol, full_extent_tol=c.full_extent_tol, min_face_extent=c.min_face_extent,
                         edge_tol=c.edge_tol)

    def localise(self, frame: Frame, det: Detection, heights: np.ndarray | None = None) -> Observation | None:
        """Back-project a detection's mask to a map-frame box centre (None when it has no depth)."""
        cfg = self.cfg
        cloud = mask_cloud(det.mask, frame.depth, frame.k, frame.t_map_cam, cfg.max_depth,
                           cfg.depth_stride, cfg.pixel_offset, heights, cfg.occlusion_tol)
        if len(cloud.points) < 5:
            return None
        area = int(det.mask.sum())
        ev = None
        if det.size is not None:
            space = free_space_probe(det.mask, frame.depth, frame.k, frame.t_map_cam, cfg.max_depth,
                                     pixel_offset=cfg.pixel_offset)
            ev = box_evidence(cloud.points, cloud.truncated, cloud.n_pixels, det.size, det.yaw or 0.0,
                              frame.cam_pos, self.fit_params(), cloud.border_cut, cloud.occluded,
                              (0,) if det.label in cfg.hollow_width_categories else (), space)
            pos, size, pts = ev.centre_map(), np.asarray(det.size, float), None
            quality = float(np.mean(ev.tier)) / 3.0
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
                           quality=quality, evidence=ev, border_cut=cloud.border_cut, occluded=cloud.occluded,
                           cam_pos=np.asarray(frame.cam_pos, float).copy())

    def should_see(self, frame: Frame):
        """Predicate: would this memory object be in view (mostly inside the frustum, big enough, not hidden)?

        The object's box is projected; it must lie mostly inside the image, cover at least
        3·min_mask_px pixels and, on a grid of depth samples over it, not be mostly behind something
        clearly nearer than its nearest corner.
        """
        h, w = frame.depth.shape
        t_cam_map = np.linalg.inv(frame.t_map_cam)
        cfg = self.cfg
        corners = np.array([[sx, sy, sz] for sx in (-.5, .5) for sy in (-.5, .5) for sz in (-.5, .5)] + [[0, 0, 0]])

        rz, tz = t_cam_map[2, :3].tolist(), float(t_cam_map[2, 3])

        def pred(m: MemObject) -> bool:
            zc = rz[0] * m.position[0] + rz[1] * m.position[1] + rz[2] * m.position[2] + tz  # centre's depth
            if not (0.2 - 1e-6 < zc < cfg.max_depth + 1e-6):
                return False  # surely behind or beyond range (the margin covers rounding): skip the box maths
            size = np.maximum(np.asarray(m.size, float), 0.05)
            pts = (corners * size) @ rot_z(m.yaw).T + m.position
            pc = pts @ t_cam_map[:3, :3].T + t_cam_map[:3, 3]
            z = pc[:, 2]
            if not (0.2 < z[-1] < cfg.max_depth) or np.any(z[:8] < 0.05):
                return False
            uv, _ = project(frame.k, pc[:8])
            (u0, v0), (u1, v1) = uv.min(axis=0), uv.max(axis=0)
            cu0, cv0, cu1, cv1 = max(u0, 0.0), max(v0, 0.0), min(u1, w - 1.0), min(v1, h - 1.0)
            if cu1 <= cu0 or cv1 <= cv0:
                return False
            inside = (cu1 - cu0) * (cv1 - cv0)
            if inside < 3 * cfg.min_mask_px or inside < 0.5 * (u1 - u0) * (v1 - v0):
                return False  # too small, or mostly out of view: a partial sighting is not promised
            gu = np.linspace(cu0 + 0.2 * (cu1 - cu0), cu1 - 0.2 * (cu1 - cu0), 5).astype(int)
            gv = np.linspace(cv0 + 0.2 * (cv1 - cv0), cv1 - 0.2 * (cv1 - cv0), 5).astype(int)
            d = frame.depth[np.ix_(gv, gu)]
            blocked = np.isfinite(d) & (d > 0) & (d < float(z[:8].min()) - 0.1)
            return float(blocked.mean()) < 0.6
        return pred

    def _ablate(self, dets: list[Detection]) -> list[Detection]:
        """The thesis's ablations: labels unverified (`verify=False`), boxes for masks (`use_masks=False`)."""
        if self.cfg.verify and self.cfg.use_masks:
            return dets
        out = []
        for d in dets:
            if not self.cfg.verify:
                d = dataclasses.replace(d, uncertain=False, confidence=1.0)
            if not self.cfg.use_masks:
                u0, v0, u1, v1 = (int(round(float(b))) for b in d.bbox)
                box = np.zeros_like(d.mask, dtype=bool)
                box[max(v0, 0):max(v1, 0) + 1, max(u0, 0):max(u1, 0) + 1] = True
                d = dataclasses.replace(d, mask=box, size=None)
            out.append(d)
        return out

    def run(self, frame: Frame) -> FrameResult:
        """Process one frame end to end; raises ValueError on unusable input."""
        _check_frame(frame)
        t0 = time.perf_counter()
        dets = self._ablate(self.backend.detect(frame))
        t1 = time.perf_counter()
        kept, obs = [], []
        heights = pixel_heights(frame.depth, frame.k, frame.t_map_cam, self.cfg.pixel_offset) if dets else None
        for d in dets:
            o = self.localise(frame, d, heights)
            if o is not None and self.admissible(o):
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
