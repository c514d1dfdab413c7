"""Verification: CLIP image–text similarity picks the best caption/label (thesis eq. 3.2) and the threshold rule."""
from __future__ import annotations

import math
import os
from typing import Sequence

import numpy as np


def decide(candidates: Sequence[tuple[str, float]], threshold: float) -> tuple[str, float, bool]:
    """(best label, its score, uncertain) — uncertain when the best score is below the threshold."""
    if not candidates:
        raise ValueError("decide() needs at least one (label, score) candidate")
    for lab, s in candidates:
        if not isinstance(lab, str) or not lab or not (isinstance(s, (int, float)) and math.isfinite(s)):
            raise ValueError(f"bad candidate {(lab, s)!r}: want (non-empty label, finite score)")
    label, score = max(candidates, key=lambda c: c[1])
    return label, float(score), bool(score < threshold)


def aggregate(prompt_labels: Sequence[str], probs: np.ndarray) -> list[tuple[str, float]]:
    """Sum the probability of prompts naming the same label; best first."""
    acc: dict[str, float] = {}
    for lab, p in zip(prompt_labels, probs.tolist()):
        acc[lab] = acc.get(lab, 0.0) + float(p)
    return sorted(acc.items(), key=lambda kv: -kv[1])


def resolve_device(device: str) -> str:
    """'auto' → 'cuda' when a GPU is present, else 'cpu'."""
    import torch
    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device not in ("cpu", "cuda"):
        raise ValueError(f"unknown device {device!r}; choices: auto, cpu, cuda")
    return device


class ClipVerifier:
    """open_clip model loaded from local files; scores image crops against text prompts."""

    def __init__(self, model: str, pretrained: str = "", device: str = "auto"):
        import open_clip
        import torch
        self.torch = torch
        self.device = resolve_device(device)
        if not model:
            raise FileNotFoundError(
                "CLIP model not configured: set VlmConfig.clip_model to 'local-dir:/path' (a directory with "
                "open_clip_config.json and open_clip_pytorch_model.bin) or a built-in name such as 'ViT-B-32' "
                "with VlmConfig.clip_pretrained = the weights file")
        if model.startswith("local-dir:"):
            d = model[len("local-dir:"):]
            cfg_file = os.path.join(d, "open_clip_config.json")
            if not os.path.isfile(cfg_file):
                raise FileNotFoundError(f"CLIP config missing: {cfg_file} is needed (with the weights file "
                                        "open_clip_pytorch_model.bin or open_clip_model.safetensors beside it)")
            kw = {}
        else:
            if not pretrained or not os.path.isfile(pretrained):
                raise FileNotFoundError(f"CLIP weights missing: {pretrained or '(empty clip_pretrained)'} — "
                                        f"the weights file of {model!r} is needed (no download at run time)")
            kw = {"pretrained": pretrained}
        self.model, _, self.preprocess = open_clip.create_model_and_transforms(model, device=self.device, **kw)
        self.model.eval()
        self.tokenizer = open_clip.get_tokenizer(model)
        self._text_cache: dict[str, object] = {}

    def _texts(self, prompts: Sequence[str]):
        missing = [p for p in prompts if p not in self._text_cache]
        if missing:
            with self.torch.no_grad():
                emb = self.model.encode_text(self.tokenizer(list(missing)).to(self.device), normalize=True)
            for p, e in zip(missing, emb):
                self._text_cache[p] = e
        return self.torch.stack([self._text_cache[p] for p in prompts])

    def encode_images(self, crops: Sequence[np.ndarray]):
        """Unit image embeddings of rgb uint8 crops (one batch)."""
        from PIL import Image
        x = self.torch.stack([self.preprocess(Image.fromarray(c)) for c in crops]).to(self.device)
        with self.torch.no_grad():
            return self.model.encode_image(x, normalize=True)

    def probs(self, image_emb, prompts: Sequence[str]) -> np.ndarray:
        """Softmax over prompts of logit_scale · cosine similarity (z_i = I · T_i), per image row."""
        t = self._texts(prompts)
        scale = float(self.model.logit_scale.exp().item()) if hasattr(self.model, "logit_scale") else 100.0
        with self.torch.no_grad():
            logits = scale * image_emb @ t.T
            return logits.softmax(-1).float().cpu().numpy()
