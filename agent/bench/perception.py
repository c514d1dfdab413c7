"""Perception bench: localisation error, mask IoU, label accuracy, CHAIR-i, recall and stage times per scene.

Renders the SAPIEN world (ground truth allowed here: this is the bench) at poses facing scene objects,
runs the VLMNode pipeline on each frame, and compares with the scene and the segmentation render.
After those passive views, an active step looks again at every object memory has not localised, from
the next best views memory itself proposes (vlmnode.nextview); both results are reported.
"""
from __future__ import annotations

import copy
import math
import tempfile
import time
from typing import Sequence

import numpy as np

from vlmnode.backends import make_backend
from vlmnode.config import VlmConfig
from vlmnode.describe import describe, mentioned
from vlmnode.frame import Frame
from vlmnode.learn.evaluate import breakdown, frame_records
from vlmnode.memory import ObjectMemory
from vlmnode.pipeline import Pipeline
from agent.core.geometry import planar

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


def _match_gt(mem_objs, scene, by_id: bool, votes: dict | None = None) -> list[float]:
    """Localisation errors (m) of memory objects vs ground-truth box centres: by scene id (oracle), else by
    `votes` (memory id -> {seg id: mask pixels}, the object most of its detections' pixels showed), else the
    nearest object of the label perception gave it (a wrong label then counts as a large error)."""
    gt = {o.id: o for o in scene.objects}
    by_seg = {o.seg_id: o for o in scene.objects if o.seg_id > 0}
    errs = []
    for m in mem_objs:
        v = {k: c for k, c in (votes or {}).get(m.id, {}).items() if k in by_seg}
        if by_id and m.id in gt:
            g = gt[m.id]
        elif v:
            g = by_seg[max(v, key=v.get)]
        else:
            same = [o for o in scene.objects if o.category == m.label] or list(scene.objects)
            g = min(same, key=lambda o: np.linalg.norm(np.asarray(o.position) - m.position))
        errs.append(float(np.linalg.norm(np.asarray(g.position) - m.position)))
    return errs


def _mean(v: Sequence[float]) -> float | None:
    return float(np.mean(v)) if len(v) else None


class _Acc:
    """Per-frame metric accumulators of one scene."""

    def __init__(self):
        self.ious, self.labels_ok = [], []
        self.chair_num = self.chair_den = self.rec_num = self.rec_den = 0
        self.stage: dict[str, list[float]] = {}
        self.records: list[dict] = []  # one per visible ground-truth object per frame (vlmnode.learn.evaluate)

    def snapshot(self) -> "_Acc":
        a = _Acc()
        a.ious, a.labels_ok = list(self.ious), list(self.labels_ok)
        a.chair_num, a.chair_den, a.rec_num, a.rec_den = self.chair_num, self.chair_den, self.rec_num, self.rec_den
        a.stage = {k: list(v) for k, v in self.stage.items()}
        a.records = list(self.records)
        return a


def _loc_metrics(errs: Sequence[float], loc: Sequence[float], id_errs: Sequence[float] = (),
                 id_loc: Sequence[float] = ()) -> dict:
    return {"localisation_error_cm": None if not errs else 100 * _mean(errs),
            # matched by identity (the ground-truth object most of the memory object's pixels showed): the
            # geometric error alone, a wrong label not counted; the same as the above for the oracle
            "localisation_error_cm_identity": None if not id_errs else 100 * _mean(id_errs),
            "localisation_error_cm_identity_median": None if not id_errs else 100 * float(np.median(id_errs)),
            "localisation_error_cm_identity_localised": None if not id_loc else 100 * _mean(id_loc),
            "localisation_error_cm_median": None if not errs else 100 * float(np.median(errs)),
            # the mean is over ALL memory objects; these say how many were never seen well enough to fix
            # every axis (memory's own `localised` flag) and the mean over the others
            "localisation_error_cm_localised": None if not loc else 100 * _mean(loc),
            "objects": len(errs), "objects_not_localised": len(errs) - len(loc)}


def _scene_metrics(acc: _Acc, errs: list[float], loc: list[float], id_errs: list[float],
                   id_loc: list[float]) -> dict:
    return {**_loc_metrics(errs, loc, id_errs, id_loc), **breakdown(acc.records),
            "mask_iou": _mean(acc.ious), "label_accuracy": _mean(acc.labels_ok),
            "chair_i": acc.chair_num / acc.chair_den if acc.chair_den else 0.0,
            "recall": acc.rec_num / acc.rec_den if acc.rec_den else None,
            "frames": len(acc.stage.get("total_ms", [])),
            "stage_ms": {k: _mean(v) for k, v in acc.stage.items()},
            "_counts": (acc.chair_num, acc.chair_den, acc.rec_num, acc.rec_den, acc.ious, acc.labels_ok, errs, loc,
                        acc.records, id_errs, id_loc)}


def map_checks(world):
    """(is_free(x, y), sight(memory object) → line_of_sight(x0, y0, x1, y1)) from a world's 2-D map.

    Stands in for the robot's map in the active step: free = reachable from the scene start without
    touching anything; sight = on the floor plan nothing lies between the camera and the memory
    estimate's footprint but what that estimate stands on or in (a wall holding a window, a table).
    """
    from sim.groundtruth import reachable_mask, world_to_cell
    reach, origin = reachable_mask(world.scene)
    obstacles = world.obstacles

    def is_free(x: float, y: float) -> bool:
        r, c = world_to_cell(x, y, origin, 0.05)
        return bool(0 <= r < reach.shape[0] and 0 <= c < reach.shape[1] and reach[r, c])

    def sight(m):
        under = obstacles.distances(np.array(m.position[0]), np.array(m.position[1])) <= 0.0
        half = np.maximum(np.asarray(m.size[:2], float) / 2, 0.01)
        c, s = math.cos(m.yaw), math.sin(m.yaw)
        unsure = 0.0 if m.fusion is None else float(np.max(np.minimum(
            np.nan_to_num(m.fusion.spread()[:2], posinf=0.4), 0.4)))

        def clear(x0: float, y0: float, x1: float, y1: float) -> bool:
            d = math.hypot(x1 - x0, y1 - y0)
            ang = math.atan2(y1 - y0, x1 - x0)
            # where the ray enters the estimated footprint (slab test in the box frame)
            o = np.array([(x0 - x1) * c + (y0 - y1) * s, -(x0 - x1) * s + (y0 - y1) * c])
            u = np.array([math.cos(ang) * c + math.sin(ang) * s, -math.cos(ang) * s + math.sin(ang) * c])
            u = np.where(np.abs(u) < 1e-12, 1e-12, u)
            entry = float(np.max(np.minimum((-half - o) / u, (half - o) / u)))
            rng, idx = obstacles.raycast(x0, y0, np.array([ang]), d)
            return bool(idx[0] < 0 or rng[0] >= entry - 0.05 - unsure or under[idx[0]])
        return clear
    return is_free, sight


def bench_scene(scene: str, cfg: VlmConfig, backend, poses_per_scene: int, seed: int = 0,
                active_rounds: int = 3, views_per_object: int = 2) -> dict:
    """Run the pipeline over poses of one scene, then the active step; returns that scene's metrics and counts.

    Passive: `poses_per_scene` poses facing scene objects, each with the VIEW_OFFSETS scan. Active: for
    every memory object memory has not localised, the next-best-view candidates of vlmnode.nextview
    (computed from memory's own estimate and viewpoints), tried in rank order (poses not reachable from
    the scene start, or colliding, are skipped), at most `views_per_object` frames per object per round,
    `active_rounds` rounds. The headline keys are after the active step; "passive" holds them before it.
    """
    from sim.world import World
    from vlmnode.nextview import CameraModel, candidate_views, needs_view
    world = World(scene)
    try:
        cats = sorted({o.category for o in world.scene.objects})
        lut = {o.seg_id: o for o in world.scene.objects}
        backend.set_scene_objects(world.scene.objects_json()["objects"])
        if hasattr(backend, "set_rooms"):  # the floor plan (/map/rooms), as the VLMNode gets it
            from sim.floorplan import floor_plan
            backend.set_rooms(floor_plan(world.scene))
        memory = ObjectMemory(cfg)
        pipe = Pipeline(cfg, backend, memory)
        acc = _Acc()
        clock = [0.0]
        votes: dict[str, dict[int, int]] = {}  # memory id -> {seg id: pixels of its detections' masks}

        def view(p) -> None:
            rgb, depth, seg = world.render(p)
            clock[0] += 0.2
            t0 = time.perf_counter()
            res = pipe.run(Frame(clock[0], rgb, depth, world.K, planar(*p) @ world.T_base_camera,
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
                acc.stage.setdefault(k, []).append(v)
            acc.stage.setdefault("describe_ms", []).append((t2 - t1) * 1e3)
            acc.stage.setdefault("total_ms", []).append((t2 - t0) * 1e3)
            for det, mid in zip(res.detections, res.update.ids):
                sids, n = np.unique(seg[det.mask], return_counts=True)
                tally = votes.setdefault(mid, {})
                for sid, c in zip(sids.tolist(), n.tolist()):
                    tally[sid] = tally.get(sid, 0) + c
            in_range = (depth > 0) & (depth <= cfg.max_depth)  # visible = seen within sensing range
            ids, counts = np.unique(seg[in_range], return_counts=True)
            vis_ids = [int(i) for i, c in zip(ids, counts) if i > 0 and c >= cfg.min_mask_px]
            acc.records.extend(frame_records(seg, in_range, lut, res.detections, p[:2], cfg.min_mask_px))
            for det in res.detections:
                best_iou, best = 0.0, None
                for sid in vis_ids:
                    g = (seg == sid) & in_range
                    iou = float((g & det.mask).sum()) / float((g | det.mask).sum() or 1)
                    if iou > best_iou:
                        best_iou, best = iou, lut.get(sid)
                acc.ious.append(best_iou)
                acc.labels_ok.append(bool(best is not None and best_iou >= 0.5 and best.category == det.label))
            visible = {lut[s].category for s in vis_ids if s in lut}
            named = set(mentioned(text, cats))
            acc.chair_num += len(named - visible)
            acc.chair_den += len(named)
            acc.rec_num += len(named & visible)
            acc.rec_den += len(visible)

        def errors() -> tuple[list[float], list[float], list, list[float], list[float]]:
            mem_objs = list(memory.objects.values())
            errs = _match_gt(mem_objs, world.scene, by_id=backend.needs_segmentation)
            ide = _match_gt(mem_objs, world.scene, by_id=backend.needs_segmentation, votes=votes)
            return (errs, [e for e, m in zip(errs, mem_objs) if m.localised], mem_objs, ide,
                    [e for e, m in zip(ide, mem_objs) if m.localised])

        for pose in _poses(world, poses_per_scene, np.random.default_rng(seed)):
            for dyaw in VIEW_OFFSETS:
                view((pose[0], pose[1], pose[2] + dyaw))
        passive_acc = acc.snapshot()
        p_errs, p_loc, p_objs, p_ide, p_idl = errors()
        p_ids = {m.id for m in p_objs}

        # active step: the robot's map (here the 2-D ground truth) says where it can stand and see from
        is_free, sight = map_checks(world)
        camera = CameraModel.from_intrinsics(world.K, world.cfg.width, world.cfg.height, world.T_base_camera)
        active_frames, tried = 0, set()
        for _ in range(active_rounds):
            todo = [m for m in memory.objects.values() if needs_view(m)]
            if not todo:
                break
            for m in todo:
                n = 0
                for cand in candidate_views(m, is_free, others=list(memory.objects.values()), camera=camera,
                                            line_of_sight=sight(m)):
                    if n >= views_per_object or not needs_view(m):
                        break
                    key = (round(cand.x, 2), round(cand.y, 2), round(cand.yaw, 2))
                    if key in tried:
                        continue
                    try:
                        world.set_pose(*cand.pose())
                    except ValueError:
                        continue
                    tried.add(key)
                    view(cand.pose())
                    n += 1
                    active_frames += 1
        errs, loc, mem_objs, ide, idl = errors()
        same = [e for e, m in zip(errs, mem_objs) if m.id in p_ids]  # the objects the passive views saw
        left = [{"id": m.id, "label": m.label, "error_cm": round(100 * e, 2),
                 "views": len(m.views)} for e, m in zip(errs, mem_objs) if not m.localised]
    finally:
        world.close()
    out = _scene_metrics(acc, errs, loc, ide, idl)
    passive = _scene_metrics(passive_acc, p_errs, p_loc, p_ide, p_idl)
    out["_counts_passive"] = passive.pop("_counts")
    passive.pop("stage_ms")
    out.update(passive=passive, active_frames=active_frames, not_localised=left,
               localisation_error_cm_passive_objects=None if not same else 100 * _mean(same), _same=same,
               _loc_records=[(m.label, e, bool(m.localised)) for e, m in zip(errs, mem_objs)])
    return out


def localisation_by_label(recs: Sequence[tuple[str, float, bool]]) -> dict:
    """Memory objects by the label perception gave them: count, localised count, mean error (cm) of all and of
    the localised ones (a wrong label is matched to the nearest object of that label, so its error is large)."""
    out = {}
    for lab in sorted({r[0] for r in recs}):
        e = [r[1] for r in recs if r[0] == lab]
        el = [r[1] for r in recs if r[0] == lab and r[2]]
        out[lab] = {"objects": len(e), "localised": len(el), "error_cm": round(100 * float(np.mean(e)), 2),
                    "error_cm_localised": None if not el else round(100 * float(np.mean(el)), 2)}
    return out


def _pooled(pooled) -> dict:
    cn, cd, rn, rd = (sum(x) for x in pooled[:4])
    ious, labels, errs, loc = pooled[4], pooled[5], pooled[6], pooled[7]
    return {**_loc_metrics(errs, loc, pooled[9], pooled[10]), **breakdown(pooled[8]), "mask_iou": _mean(ious), "label_accuracy": _mean(labels),
            "chair_i": cn / cd if cd else 0.0, "recall": rn / rd if rd else None}


HEADLINE = ("mask_iou", "label_accuracy", "objects_label_accuracy_verified", "colour_accuracy", "material_accuracy",
            "chair_i", "recall", "recall_4m", "objects_recall", "localisation_error_cm",
            "localisation_error_cm_localised", "localisation_error_cm_identity",
            "localisation_error_cm_identity_localised", "objects_uncertain_share", "total_ms", "detect_ms")


def run_perception_bench(scenes: Sequence[str] = DEFAULT_SCENES, backend: str | None = None,
                         poses_per_scene: int = 4, cfg: VlmConfig | None = None, seed: int = 0,
                         active_rounds: int = 3, views_per_object: int = 2, beside_oracle: bool = True) -> dict:
    """The `perception` suite for `backend` (default cfg.backend, else oracle) and, when that is not the
    oracle and `beside_oracle`, the oracle on the same scenes and poses in the same run (key "oracle",
    and "side_by_side" for the headline figures). The oracle's figures are true by construction."""
    cfg = cfg or VlmConfig()
    backend = backend or cfg.backend
    rep = _run_one(scenes, backend, poses_per_scene, copy.deepcopy(cfg), seed, active_rounds, views_per_object)
    if backend != "oracle" and beside_oracle:
        orc = _run_one(scenes, "oracle", poses_per_scene, copy.deepcopy(cfg), seed, active_rounds, views_per_object)
        rep["oracle"] = orc
        rep["side_by_side"] = {k: {backend: rep.get(k), "oracle": orc.get(k)} for k in HEADLINE}
    return rep


def _run_one(scenes: Sequence[str], backend: str, poses_per_scene: int, cfg: VlmConfig, seed: int,
             active_rounds: int, views_per_object: int) -> dict:
    """One backend over the scenes: per-scene and pooled metrics (models defaults to tiny random models).

    Headline keys are after the active (next-best-view) step; "passive" holds the same metrics after the
    passive views only, "active_frames" the number of extra frames the active step took.
    `active_rounds=0` turns the active step off.
    """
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
    by_scene = {}
    pooled, pooled_p = tuple([] for _ in range(11)), tuple([] for _ in range(11))
    stage: dict[str, list[float]] = {}
    frames = active = 0
    same: list[float] = []
    loc_recs: list[tuple[str, float, bool]] = []
    for s in scenes:
        r = bench_scene(s, cfg, be, poses_per_scene, seed, active_rounds, views_per_object)
        for acc, counts in ((pooled, r.pop("_counts")), (pooled_p, r.pop("_counts_passive"))):
            for a, c in zip(acc, counts):
                a.append(c) if not isinstance(c, list) else a.extend(c)
        for k, v in r["stage_ms"].items():
            if v is not None:
                stage.setdefault(k, []).append(v)
        frames += r["frames"]
        active += r["active_frames"]
        same.extend(r.pop("_same"))
        loc_recs.extend(r.pop("_loc_records"))
        by_scene[s] = r
    passive = _pooled(pooled_p)
    passive["frames"] = frames - active
    return {"suite": "perception", "backend": backend, "perception": be.perception, "tiny_random_models": tiny,
            "true_by_construction": backend == "oracle", **_pooled(pooled), "frames": frames, "active_frames": active,
            # after the active step, over only the objects the passive views had seen (like for like)
            "localisation_error_cm_passive_objects": None if not same else 100 * _mean(same), "passive": passive,
            "stage_ms": {k: _mean(v) for k, v in stage.items()},
            "localisation_by_label": localisation_by_label(loc_recs),
            **{k: _mean(v) for k, v in stage.items()}, "by_scene": by_scene}


if __name__ == "__main__":  # python -m agent.bench.perception [backend] [poses]
    import json
    import sys
    rep = run_perception_bench(backend=sys.argv[1] if len(sys.argv) > 1 else None,
                               poses_per_scene=int(sys.argv[2]) if len(sys.argv) > 2 else 4)
    print(json.dumps(rep, indent=1, default=float))
