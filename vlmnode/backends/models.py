"""Model perception: SAM proposes regions, BLIP-2 captions them, CLIP verifies label and attributes."""
from __future__ import annotations

import functools
import os
import re
import time
from typing import Sequence

import numpy as np

from vlmnode.frame import Detection, Frame
from vlmnode.projection import mask_bbox
from vlmnode.verify import ClipVerifier, aggregate, decide, resolve_device

PERCEPTION = "models"


def _build_sam_tiny(checkpoint: str | None = None):
    """The Sam class with a 1-layer 32-wide image encoder at 256 px and a 32-wide decoder (random weights)."""
    import torch
    from segment_anything.modeling import ImageEncoderViT, MaskDecoder, PromptEncoder, Sam, TwoWayTransformer
    img, patch, dim = 256, 16, 32
    sam = Sam(
        image_encoder=ImageEncoderViT(depth=1, embed_dim=32, img_size=img, mlp_ratio=4,
                                      norm_layer=functools.partial(torch.nn.LayerNorm, eps=1e-6), num_heads=1,
                                      patch_size=patch, qkv_bias=True, use_rel_pos=True, global_attn_indexes=[0],
                                      window_size=8, out_chans=dim),
        prompt_encoder=PromptEncoder(embed_dim=dim, image_embedding_size=(img // patch, img // patch),
                                     input_image_size=(img, img), mask_in_chans=8),
        mask_decoder=MaskDecoder(num_multimask_outputs=3, transformer_dim=dim, iou_head_depth=3,
                                 iou_head_hidden_dim=dim,
                                 transformer=TwoWayTransformer(depth=2, embedding_dim=dim, mlp_dim=64, num_heads=2)),
        pixel_mean=[123.675, 116.28, 103.53], pixel_std=[58.395, 57.12, 57.375])
    sam.eval()
    if checkpoint is not None:
        with open(checkpoint, "rb") as f:
            sam.load_state_dict(torch.load(f, map_location="cpu", weights_only=True))
    return sam


def _sam_builders() -> dict:
    from segment_anything import sam_model_registry
    builders = dict(sam_model_registry)
    builders.pop("default", None)
    builders["vit_tiny"] = _build_sam_tiny  # same Sam classes, tiny sizes: tests and the bench with random weights
    return builders


class SamSegmenter:
    """segment_anything Sam loaded from a local checkpoint; point prompts propose, box prompts refine."""

    def __init__(self, model_type: str, checkpoint: str, device: str = "auto"):
        import torch
        from segment_anything import SamPredictor
        builders = _sam_builders()
        if model_type not in builders:
            raise ValueError(f"unknown SAM model type {model_type!r}; choices: {', '.join(sorted(builders))}")
        if not checkpoint or not os.path.isfile(checkpoint):
            raise FileNotFoundError(f"SAM checkpoint missing: {checkpoint or '(empty sam_checkpoint)'} — a "
                                    f"{model_type} .pth file is needed (e.g. sam_vit_b_01ec64.pth); no download at run time")
        self.torch = torch
        self.device = resolve_device(device)
        sam = builders[model_type](checkpoint=checkpoint).to(self.device).eval()
        self.predictor = SamPredictor(sam)

    def propose(self, rgb: np.ndarray, points_per_side: int, min_score: float, nms_iou: float,
                min_px: int, max_regions: int) -> list[tuple[np.ndarray, float]]:
        """Masks from a grid of point prompts, de-duplicated, then refined with their box as prompt."""
        h, w = rgb.shape[:2]
        with self.torch.no_grad():
            self.predictor.set_image(rgb)
            g = (np.arange(points_per_side) + 0.5) / points_per_side
            pts = np.array([(x * w, y * h) for y in g for x in g], float)
            coords = self.torch.as_tensor(self.predictor.transform.apply_coords(pts, (h, w)),
                                          dtype=self.torch.float32, device=self.device)[:, None, :]
            labels = self.torch.ones(len(pts), 1, device=self.device)
            masks, scores, _ = self.predictor.predict_torch(point_coords=coords, point_labels=labels,
                                                            multimask_output=True)
            masks = masks.cpu().numpy()
            scores = scores.float().cpu().numpy()
        cands = []
        for pm, ps in zip(masks, scores):  # per point: best-scoring of its 3 masks that passes the filters
            for j in np.argsort(-ps):
                area = int(pm[j].sum())
                if ps[j] >= min_score and min_px <= area < 0.9 * h * w:
                    cands.append((pm[j], float(ps[j])))
                    break
        cands.sort(key=lambda c: -c[1])
        kept: list[tuple[np.ndarray, float]] = []
        for m, s in cands:
            if all(_iou(m, k) <= nms_iou for k, _ in kept):
                kept.append((m, s))
            if len(kept) >= max_regions:
                break
        refined = []
        with self.torch.no_grad():
            for m, s in kept:
                u0, v0, u1, v1 = mask_bbox(m)
                rm, rs, _ = self.predictor.predict(box=np.array([u0, v0, u1, v1], float), multimask_output=False)
                rm = rm[0].astype(bool)
                rm, rs = (rm, float(rs[0])) if rm.sum() >= min_px else (m, s)
                if all(_iou(rm, k) <= nms_iou for k, _ in refined):  # refinement can merge proposals
                    refined.append((rm, rs))
        return refined


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    inter = np.logical_and(a, b).sum()
    return float(inter) / float(np.logical_or(a, b).sum() or 1)


class Blip2Captioner:
    """transformers BLIP-2 (Blip2ForConditionalGeneration + Blip2Processor) from a local directory."""

    def __init__(self, path: str, device: str = "auto", prompt: str = "a photo of", max_tokens: int = 12):
        import torch
        from transformers import Blip2ForConditionalGeneration, Blip2Processor
        if not path or not os.path.isfile(os.path.join(path, "config.json")):
            raise FileNotFoundError(f"BLIP-2 model missing: {os.path.join(path or '(empty blip2_path)', 'config.json')} "
                                    "is needed — a directory written by save_pretrained with config.json, the weights "
                                    "(model.safetensors) and the processor/tokenizer files; no download at run time")
        self.torch = torch
        self.device = resolve_device(device)
        self.processor = Blip2Processor.from_pretrained(path, local_files_only=True)
        self.model = Blip2ForConditionalGeneration.from_pretrained(path, local_files_only=True).to(self.device).eval()
        self.prompt, self.max_tokens = prompt, max_tokens

    def caption(self, crops: Sequence[np.ndarray]) -> list[str]:
        """One greedy caption per crop (the prompt itself is not returned)."""
        if not crops:
            return []
        inp = self.processor(images=list(crops), text=[self.prompt] * len(crops), return_tensors="pt").to(self.device)
        with self.torch.no_grad():
            out = self.model.generate(**inp, max_new_tokens=self.max_tokens, do_sample=False, num_beams=1)
        n_in = inp["input_ids"].shape[1]
        new = out[:, n_in:] if out.shape[1] > n_in else out
        return [t.strip() for t in self.processor.batch_decode(new, skip_special_tokens=True)]


def labels_in(caption: str, vocabulary: Sequence[str]) -> list[str]:
    """Vocabulary labels a caption mentions (singular or plural), in caption order."""
    words = re.findall(r"[a-z]+", caption.lower())
    found = []
    for w in words:
        for lab in vocabulary:
            if w in (lab, lab + "s", lab + "es") and lab not in found:
                found.append(lab)
    return found


def crop(rgb: np.ndarray, bbox: Sequence[int], pad: float = 0.1) -> np.ndarray:
    """The bbox region with `pad` relative margin, at least 8×8 px."""
    h, w = rgb.shape[:2]
    u0, v0, u1, v1 = bbox
    pu, pv = int((u1 - u0 + 1) * pad) + 2, int((v1 - v0 + 1) * pad) + 2
    u0, v0, u1, v1 = max(0, u0 - pu), max(0, v0 - pv), min(w, u1 + pu + 1), min(h, v1 + pv + 1)
    out = rgb[v0:v1, u0:u1]
    if out.shape[0] < 8 or out.shape[1] < 8:
        out = np.pad(out, ((0, max(0, 8 - out.shape[0])), (0, max(0, 8 - out.shape[1])), (0, 0)), mode="edge")
    return np.ascontiguousarray(out)


class ModelsBackend:
    """BLIP-2 proposes what is there, CLIP verifies it, SAM cuts it out (thesis §3.4, §3.6)."""
    perception = PERCEPTION
    needs_segmentation = False

    def __init__(self, cfg):
        self.cfg = cfg
        self.clip = ClipVerifier(cfg.clip_model, cfg.clip_pretrained, cfg.device)
        self.blip = Blip2Captioner(cfg.blip2_path, cfg.device, cfg.blip2_prompt, cfg.blip2_max_tokens)
        self.sam = SamSegmenter(cfg.sam_model_type, cfg.sam_checkpoint, cfg.device)
        self.timings: dict[str, float] = {}
        vocab = list(dict.fromkeys(cfg.vocabulary))
        if not vocab:
            raise ValueError("VlmConfig.vocabulary must name at least one object label")
        self.labels = vocab + [d for d in cfg.distractors if d not in vocab]
        self.label_prompts = [f"a photo of a {lab}" for lab in self.labels]

    def set_scene_objects(self, objects: list[dict]) -> None:
        """Models perception ignores ground truth."""

    def detect(self, frame: Frame) -> list[Detection]:
        """Segment → caption → verify; returns every region, with `uncertain` set by the threshold."""
        cfg = self.cfg
        t0 = time.perf_counter()
        regions = self.sam.propose(frame.rgb, cfg.sam_points_per_side, cfg.sam_min_score, cfg.mask_nms_iou,
                                   cfg.min_mask_px, cfg.max_regions)
        t1 = time.perf_counter()
        bboxes = [mask_bbox(m) for m, _ in regions]
        crops = [crop(frame.rgb, b) for b in bboxes]
        captions = self.blip.caption(crops)
        t2 = time.perf_counter()
        dets: list[Detection] = []
        if crops:
            emb = self.clip.encode_images(crops)
            for i, (mask, _) in enumerate(regions):
                cap_labels = labels_in(captions[i], self.labels)
                prompts = self.label_prompts + ([captions[i]] if cap_labels else [])
                prompt_labels = self.labels + cap_labels[:1]
                cands = aggregate(prompt_labels, self.clip.probs(emb[i:i + 1], prompts)[0])
                label, conf, uncertain = decide(cands, cfg.threshold)
                if label in cfg.distractors:
                    continue
                attrs = self._attributes(emb[i:i + 1], label)
                dets.append(Detection(label=label, confidence=conf, mask=mask, bbox=bboxes[i], attributes=attrs,
                                      candidates=cands[:5], uncertain=uncertain, caption=captions[i]))
        t3 = time.perf_counter()
        self.timings = {"segment_ms": (t1 - t0) * 1e3, "caption_ms": (t2 - t1) * 1e3, "verify_ms": (t3 - t2) * 1e3}
        return dets

    def _attributes(self, emb, label: str) -> list[str]:
        """Colour and material words CLIP supports above attribute_threshold."""
        out = []
        for group in (self.cfg.colours, self.cfg.materials):
            if not group:
                continue
            p = self.clip.probs(emb, [f"a photo of a {a} {label}" for a in group])[0]
            j = int(np.argmax(p))
            if p[j] >= self.cfg.attribute_threshold:
                out.append(group[j])
        return out
