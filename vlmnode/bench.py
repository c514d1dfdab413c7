"""Perception bench: localisation error, mask IoU, label accuracy, CHAIR-i, recall and stage times per scene.

Renders the SAPIEN world (ground truth allowed here: this is the bench) at poses facing scene objects,
runs the VLMNode pipeline on each frame, and compares with the scene and the segmentation render.
"""
from __future__ import annotations

import math
import tempfile
import time
from typing import Sequence

import numpy as np

from vlmnode.backends import make_backend
from vlmnode.config import VlmConfig
from vlmnode.describe import describe, mentioned
from vlmnode.frame import Frame
from vlmnode.memory import ObjectMemory
from vlmnode.pipeline import Pipeline
from vlmnode.synthetic import planar

DEFAULT_SCENES = ("office", "apartment", "lab", "gen:1", "gen:2")
VIEW_OFFSETS = (0.0, 0.35, -0.35)  # rad, rotations in place at each pose (a small exploration scan)


def _poses(world, n: int, rng: np.random.Generator) -> list[tuple[float, float, float]]:
    """Up to n free robot poses 1.2–2.5 m from scene objects, facing them."""
    objs = [o for o in world.scene.objects if o.seg_id > 0]
    rng.shuffle(objs)
    out = []
    for o in objs:
        for _ in range(20):
            r, a = rng.uniform(1.2, 2.5), rng.uniform(-math.pi, math.pi)
            x, y = o.position[0] + r * math.cos(a), o.position[1] + r * math.sin(a)
            yaw = math.atan2(o.position[1] - y, o.position[0] - x)
            try:
                world.set_pose(x, y, yaw)
            except ValueError:
                continue
            out.append((x, y, yaw))
            break
        if len(out) >= n:
            break
    return out


def _match_gt(mem_objs, scene, by_id: bool) -> list[float]:
    """Localisation errors (m) of memory objects vs ground-truth box centres."""
    gt = {o.id: o for o in scene.objects}
    errs = []
    for m in mem_objs:
        if by_id and m.id in gt:
            g = gt[m.id]
        else:
            same = [o for o in scene.objects if o.category == m.label] or list(scene.objects)
            g = min(same, key=lambda o: np.linalg.norm(np.asarray(o.position) - m.position))
        errs.append(float(np.linalg.norm(np.asarray(g.position) - m.position)))
    return errs


def _mean(v: Sequence[float]) -> float | None:
    return float(np.mean(v)) if len(v) else None


def bench_scene(scene: str, cfg: VlmConfig, backend, poses_per_scene: int, seed: int = 0) -> dict:
    """Run the pipeline over poses of one scene; returns that scene's metrics and raw counts."""
    from sim.world import World
    world = World(scene)
    try:
        cats = sorted({o.category for o in world.scene.objects})
        backend.set_scene_objects(world.scene.objects_json()["objects"])
        memory = ObjectMemory(cfg)
        pipe = Pipeline(cfg, backend, memory)
        ious, labels_ok, chair_num, chair_den, rec_num, rec_den = [], [], 0, 0, 0, 0
        stage: dict[str, list[float]] = {}
        t = 0.0
        for pose in _poses(world, poses_per_scene, np.random.default_rng(seed)):
            for dyaw in VIEW_OFFSETS:
                p = (pose[0], pose[1], pose[2] + dyaw)
                rgb, depth, seg = world.render(p)
                t += 0.2
                t0 = time.perf_counter()
                res = pipe.run(Frame(t, rgb, depth, world.K, planar(*p) @ world.T_base_camera,
                                     seg if backend.needs_segmentation else None))
                verified = [d for d in res.current_objects() if not d["uncertain"]]
                for d in verified:
                    m = memory.objects.get(d["id"])
                    if m is not None:
                        d.update(position=list(m.position), size=list(m.size), yaw=m.yaw)
                t1 = time.perf_counter()
                text = describe(verified, p)
                t2 = time.perf_counter()
                for k, v in res.timings.items():
                    stage.setdefault(k, []).append(v)
                stage.setdefault("describe_ms", []).append((t2 - t1) * 1e3)
                stage.setdefault("total_ms", []).append((t2 - t0) * 1e3)
                in_range = (depth > 0) & (depth <= cfg.max_depth)  # visible = seen within sensing range
                ids, counts = np.unique(seg[in_range], return_counts=True)
                vis_ids = [int(i) for i, c in zip(ids, counts) if i > 0 and c >= cfg.min_mask_px]
                lut = {o.seg_id: o for o in world.scene.objects}
                for det in res.detections:
                    best_iou, best = 0.0, None
                    for sid in vis_ids:
                        g = (seg == sid) & in_range
                        iou = float((g & det.mask).sum()) / float((g | det.mask).sum() or 1)
                        if iou > best_iou:
                            best_iou, best = iou, lut.get(sid)
                    ious.append(best_iou)
                    labels_ok.append(bool(best is not None and best_iou >= 0.5 and best.category == det.label))
                visible = {lut[s].category for s in vis_ids if s in lut}
                named = set(mentioned(text, cats))
                chair_num += len(named - visible)
                chair_den += len(named)
                rec_num += len(named & visible)
                rec_den += len(visible)
        mem_objs = list(memory.objects.values())
        errs = _match_gt(mem_objs, world.scene, by_id=backend.needs_segmentation)
        loc_ok = [bool(m.localised) for m in mem_objs]
    finally:
        world.close()
    loc = [e for e, ok in zip(errs, loc_ok) if ok]
    return {"localisation_error_cm": None if not errs else 100 * _mean(errs),
            "localisation_error_cm_median": None if not errs else 100 * float(np.median(errs)),
            "localisation_error_cm_localised": None if not loc else 100 * _mean(loc),
            "objects_not_localised": len(errs) - len(loc),
            "mask_iou": _mean(ious), "label_accuracy": _mean(labels_ok),
            "chair_i": chair_num / chair_den if chair_den else 0.0, "recall": rec_num / rec_den if rec_den else None,
            "objects": len(errs), "frames": len(stage.get("total_ms", [])),
            "stage_ms": {k: _mean(v) for k, v in stage.items()},
            "_counts": (chair_num, chair_den, rec_num, rec_den, ious, labels_ok, errs, loc)}


def run_perception_bench(scenes: Sequence[str] = DEFAULT_SCENES, backend: str = "oracle",
                         poses_per_scene: int = 4, cfg: VlmConfig | None = None, seed: int = 0) -> dict:
    """The `perception` suite: per-scene and pooled metrics (models backend defaults to tiny random models)."""
    cfg = cfg or VlmConfig(backend=backend)
    cfg.backend = backend
    if backend == "models" and not (cfg.clip_model and cfg.blip2_path and cfg.sam_checkpoint):
        from vlmnode.tiny import build_tiny_models
        for k, v in build_tiny_models(tempfile.mkdtemp(prefix="nacbot_tiny_")).items():
            setattr(cfg, k, v)
        cfg.sam_min_score = -1e9
        tiny = True
    else:
        tiny = False
    cfg.validate()
    be = make_backend(backend, cfg)
    by_scene, pooled = {}, ([], [], [], [], [], [], [], [])
    stage: dict[str, list[float]] = {}
    for s in scenes:
        r = bench_scene(s, cfg, be, poses_per_scene, seed)
        counts = r.pop("_counts")
        for acc, c in zip(pooled, counts):
            acc.append(c) if not isinstance(c, list) else acc.extend(c)
        for k, v in r["stage_ms"].items():
            if v is not None:
                stage.setdefault(k, []).append(v)
        by_scene[s] = r
    cn, cd, rn, rd = (sum(x) for x in pooled[:4])
    ious, labels, errs, loc = pooled[4], pooled[5], pooled[6], pooled[7]
    return {"suite": "perception", "backend": backend, "perception": be.perception, "tiny_random_models": tiny,
            "localisation_error_cm": None if not errs else 100 * _mean(errs),
            "localisation_error_cm_median": None if not errs else 100 * float(np.median(errs)),
            # the headline mean is over ALL memory objects; these two say how many were never seen well
            # enough to fix every axis (memory's own `localised` flag) and the mean without them
            "localisation_error_cm_localised": None if not loc else 100 * _mean(loc),
            "objects": len(errs), "objects_not_localised": len(errs) - len(loc),
            "mask_iou": _mean(ious), "label_accuracy": _mean(labels), "chair_i": cn / cd if cd else 0.0,
            "recall": rn / rd if rd else None, "stage_ms": {k: _mean(v) for k, v in stage.items()},
            **{k: _mean(v) for k, v in stage.items()}, "by_scene": by_scene}


if __name__ == "__main__":  # python -m vlmnode.bench [backend] [poses]
    import json
    import sys
    rep = run_perception_bench(backend=sys.argv[1] if len(sys.argv) > 1 else "oracle",
                               poses_per_scene=int(sys.argv[2]) if len(sys.argv) > 2 else 4)
    print(json.dumps(rep, indent=1, default=float))
