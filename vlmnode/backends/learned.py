"""Learned perception (nacbot-vision): instance masks, labels, colour and material from colour + depth only.

A small encoder–decoder trained here on rendered training scenes (vlmnode.learn) predicts per-pixel category,
instance centres and offsets, colour and material; instances are grouped at the reduced size and their masks
scaled back to the camera's. Unknown ("other") or low-confidence instances are reported as uncertain
"something", never as a confident label. Rooms come from the floor plan (/map/rooms), not the scene.
"""
from __future__ import annotations

import dataclasses
import json
import os
import time
from pathlib import Path

import numpy as np

from agent.core.geometry import point_in_polygon
from vlmnode.frame import Detection, Frame
from vlmnode.projection import mask_bbox, valid_depth

PERCEPTION = "nacbot-vision, learned from simulated scenes"
UNKNOWN = "something"
DEFAULT_WEIGHTS = Path(__file__).resolve().parent.parent / "learn" / "weights"
# class probability a label needs to be verified: chosen on the validation scenes (training range, never a bench
# scene) as the lowest level at which verified labels were right >= 95 % (0.85: 47 of 849 instances, all right;
# at VlmConfig.threshold 0.65 only 82 % were)
LEARNED_THRESHOLD = 0.85
COLOUR_THRESHOLD = 0.3


class LearnedBackend:
    """nacbot-vision on colour and depth; the VLMNode subscribes to no ground-truth topic for it."""
    perception = PERCEPTION
    needs_segmentation = False

    def __init__(self, cfg):
        import torch
        from safetensors.torch import load_file
        from vlmnode.learn.classes import CATEGORIES, COLOURS, MATERIALS
        from vlmnode.learn.group import GroupParams
        from vlmnode.learn.model import VisionNet, fuse_for_inference
        self.cfg = cfg
        self.torch = torch
        folder = Path(str(cfg.extra.get("learned_weights") or DEFAULT_WEIGHTS))
        wfile, mfile = folder / "model.safetensors", folder / "meta.json"
        if not (wfile.is_file() and mfile.is_file()):
            raise FileNotFoundError(f"nacbot-vision weights missing: {wfile} and {mfile} are needed "
                                    "(`nacbot train perception` writes them)")
        with open(mfile, encoding="utf-8") as f:
            self.meta = json.load(f)
        if tuple(self.meta["categories"]) != CATEGORIES or tuple(self.meta["colours"]) != COLOURS \
                or tuple(self.meta["materials"]) != MATERIALS:
            raise ValueError(f"{mfile}: the weights' label sets differ from vlmnode.learn.classes; retrain")
        self.model = VisionNet(int(self.meta["width"]))
        self.model.load_state_dict(load_file(str(wfile)))
        self.model = fuse_for_inference(self.model)
        self.threads = int(cfg.extra.get("learned_threads", 1))  # torch threads of the forward pass
        self.edge_tol = (0.03, 0.02)  # m, m/m: depth step (a + b·depth) that ends a mask inside a reduced cell
        self.categories, self.colours, self.materials = CATEGORIES, COLOURS, MATERIALS
        self.params = GroupParams(**dict(cfg.extra.get("learned_group") or {}))  # e.g. {"merge_gap": 0} (ablation)
        self.material_threshold = float(cfg.extra.get("material_threshold", 0.6))
        # colour head probability a colour word needs: on training-range scenes (never a bench scene) its argmax
        # was right 93 % of matched objects, but only 72 % of them reached VlmConfig.attribute_threshold 0.5
        # (the rest got no colour); at 0.3, 92.8 % got the right colour
        self.colour_threshold = float(cfg.extra.get("colour_threshold", COLOUR_THRESHOLD))
        # the whole-instance classifier (vlmnode.learn.instance): it relabels each grouped instance from its 3-D
        # extent, pooled features and colour; its own calibrated threshold replaces LEARNED_THRESHOLD, and an
        # instance it calls background ("not an object") with probability >= its drop threshold is left out.
        # `extra.learned_classifier=false` keeps the per-pixel votes (ablation)
        self.classifier, self.cmeta = None, {}
        if bool(cfg.extra.get("learned_classifier", True)):
            from vlmnode.learn.instance import load_classifier
            loaded = load_classifier(folder)
            if loaded is not None:
                self.classifier, self.cmeta = loaded
        # geometric proposals (vlmnode.learn.propose): what stands above the floor outside every network instance
        # is an extra instance for the classifier to name or drop (only with the classifier, which was trained on
        # them); `extra.learned_proposals=false` turns them off (ablation)
        self.proposals = None
        if self.classifier is not None and bool(cfg.extra.get("learned_proposals", True)) \
                and self.cmeta.get("config", {}).get("proposals", False):
            from vlmnode.learn.propose import ProposeParams
            self.proposals = ProposeParams()
        base = float(self.cmeta.get("threshold", LEARNED_THRESHOLD))
        self.threshold = float(cfg.extra.get("learned_threshold", max(cfg.threshold, base)))
        self.drop_threshold = float(cfg.extra.get("learned_drop", self.cmeta.get("drop_threshold", 1.01)))
        # size priors (vlmnode.learn.priors, from the training scenes' generator): a verified detection of a
        # category of nearly fixed size gets that size and a yaw, so memory fits the box's hidden faces;
        # `extra.size_priors=false` keeps the size-less cloud box (ablation)
        self.priors = None
        if self.classifier is not None and bool(cfg.extra.get("size_priors", True)):
            from vlmnode.learn.priors import PRIORS, SizePriors
            if PRIORS.is_file():
                self.priors = SizePriors(PRIORS, float(cfg.extra.get("size_prior_tight", 0.05)))
        self.rooms: list[tuple[str, list]] = []
        self.timings: dict[str, float] = {}

    def set_scene_objects(self, objects: list[dict]) -> None:
        """Learned perception never reads simulator ground truth."""

    def set_rooms(self, rooms: list[dict]) -> None:
        """The floor plan (/map/rooms): an object's room is the one whose outline holds it."""
        out = []
        for r in rooms:
            poly = r.get("polygon") or []
            if len(poly) >= 3:
                out.append((str(r.get("id") or r["name"]), [(float(p[0]), float(p[1])) for p in poly]))
        self.rooms = out

    def _room(self, frame: Frame, mask: np.ndarray) -> str | None:
        if not self.rooms:
            return None
        v, u = np.nonzero(mask & valid_depth(frame.depth, self.cfg.max_depth))
        if not len(v):
            return None
        d = frame.depth[v, u]
        j = int(np.argsort(d)[len(d) // 2])
        k = np.asarray(frame.k, float)
        z = float(d[j])
        p = np.array([(u[j] - k[0, 2]) * z / k[0, 0], (v[j] - k[1, 2]) * z / k[1, 1], z, 1.0])
        x, y = (frame.t_map_cam @ p)[:2]
        return next((name for name, poly in self.rooms if point_in_polygon(float(x), float(y), poly)), None)

    def detect(self, frame: Frame) -> list[Detection]:
        """Segment and label one frame; every instance ≥ min_mask_px becomes a detection."""
        from vlmnode.learn.group import group
        from vlmnode.learn.model import reduce_frame, to_input
        torch = self.torch
        saved = torch.get_num_threads()
        # one thread for all of it (input, network, softmaxes, classifier): on a shared 2-core CPU more threads
        # only wait (torch ops outside this block ran multi-threaded: to_input alone took ~28 ms under load)
        torch.set_num_threads(self.threads)
        try:
            t0 = time.perf_counter()
            small = reduce_frame(frame.rgb, frame.depth, frame.k, frame.t_map_cam)
            x = to_input(small[None].astype(np.float32))
            with torch.inference_mode():
                out = self.model(x)
            t1 = time.perf_counter()
            rays = self._rays(frame)
            depth = small[..., 3].astype(np.float32)
            insts = group(out, self.params, depth, rays)
            if self.classifier is not None:
                from vlmnode.learn.instance import frame_context
                ctx = frame_context(out, small.astype(np.float32), rays, frame.t_map_cam)
                if self.proposals is not None:
                    from vlmnode.learn.propose import propose
                    insts = insts + propose(out, insts, depth, ctx["height"], ctx["xy"], self.proposals, self.params)
                if insts:
                    insts = self.classify(insts, out, small, rays, frame, ctx)
            dets = self.to_detections(insts, frame)
            t2 = time.perf_counter()
        finally:
            torch.set_num_threads(saved)
        self.timings = {"caption_ms": 0.0, "segment_ms": (t1 - t0) * 1e3, "verify_ms": (t2 - t1) * 1e3}
        return dets

    def classify(self, insts: list, out: dict, small: np.ndarray, rays, frame: Frame, ctx: dict | None = None) -> list:
        """Relabel instances with the whole-instance classifier; those it calls background are left out."""
        from vlmnode.learn.instance import frame_context, instance_features
        if ctx is None:
            ctx = frame_context(out, small.astype(np.float32), rays, frame.t_map_cam)
        p = self.classifier.probs(np.stack([instance_features(i, ctx) for i in insts]))
        kept = []
        for inst, pi in zip(insts, p):
            if pi[0] >= self.drop_threshold:
                continue
            c = int(np.argmax(pi[1:])) + 1
            yaw = None
            prior = None if self.priors is None else self.priors.size(self.categories[c])
            if prior is not None:
                from vlmnode.learn.priors import fit_yaw
                sel = inst.mask & (ctx["depth"] > 0)
                if int(sel.sum()) >= 5:
                    yaw = fit_yaw(ctx["xy"][sel], prior)
            kept.append(dataclasses.replace(inst, category=c, confidence=float(pi[c]), class_probs=pi, yaw=yaw))
        return kept

    def _rays(self, frame: Frame) -> tuple[np.ndarray, np.ndarray]:
        """(x/z per reduced column, y/z per reduced row): each reduced pixel's camera ray (its sampled pixel)."""
        from vlmnode.learn.model import INPUT_HW, sample_index
        k = np.asarray(frame.k, float)
        H, W = frame.depth.shape
        return ((sample_index(INPUT_HW[1], W) - k[0, 2]) / k[0, 0], (sample_index(INPUT_HW[0], H) - k[1, 2]) / k[1, 1])

    def to_detections(self, insts: list, frame: Frame) -> list[Detection]:
        """Grouped instances (reduced size) -> Detections at the camera's size; "other" or a class probability
        below self.threshold is uncertain ("other" is labelled "something"); attributes need their thresholds
        (colour 0.3, material 0.6)."""
        from vlmnode.learn.model import INPUT_HW, reduce_labels
        cfg = self.cfg
        H, W = frame.depth.shape
        h, w = INPUT_HW
        rows = np.minimum((np.arange(H) * h) // H, h - 1)
        cols = np.minimum((np.arange(W) * w) // W, w - 1)
        seen = valid_depth(frame.depth, cfg.max_depth)
        if insts:  # a camera pixel keeps its cell's label only if it lies on the surface the cell's sample saw
            d = np.where(seen, frame.depth, 0.0)
            sample = reduce_labels(d, INPUT_HW)[rows][:, cols]
            seen = seen & (np.abs(d - sample) < self.edge_tol[0] + self.edge_tol[1] * d)
        dets = []
        for inst in insts:
            mask = inst.mask[rows][:, cols] & seen
            if int(mask.sum()) < cfg.min_mask_px:
                continue
            name = self.categories[inst.category]
            order = np.argsort(-inst.class_probs)
            cands = [(UNKNOWN if self.categories[i] == "other" else self.categories[i],
                      float(inst.class_probs[i] / max(float(inst.class_probs.sum()), 1e-9)))
                     for i in order[:5] if i != 0]
            label, conf = cands[0]
            uncertain = name == "other" or conf < self.threshold
            attrs = []
            ci = int(np.argmax(inst.colour_probs))
            if inst.colour_probs[ci] >= self.colour_threshold:
                attrs.append(self.colours[ci])
            mi = int(np.argmax(inst.material_probs))
            if inst.material_probs[mi] >= self.material_threshold:
                attrs.append(self.materials[mi])
            size = yaw = None
            if not uncertain and inst.yaw is not None and self.priors is not None:
                prior = self.priors.size(label)
                if prior is not None:
                    size, yaw = [float(v) for v in prior], float(inst.yaw)
            dets.append(Detection(label=label, confidence=conf, mask=mask, bbox=mask_bbox(mask), attributes=attrs,
                                  candidates=cands, uncertain=bool(uncertain), room=self._room(frame, mask),
                                  size=size, yaw=yaw))
        return dets


def weights_present(folder: str | os.PathLike | None = None) -> bool:
    """Whether the committed (or given) nacbot-vision weights are there."""
    f = Path(folder) if folder else DEFAULT_WEIGHTS
    return (f / "model.safetensors").is_file() and (f / "meta.json").is_file()
