"""Tiny random CLIP / BLIP-2 / SAM written to disk in the real formats, so tests and the bench take the user's path."""
from __future__ import annotations

import json
import os

from vlmnode.config import DEFAULT_COLOURS, DEFAULT_DISTRACTORS, DEFAULT_MATERIALS, DEFAULT_VOCABULARY

CLIP_CONFIG = {
    "model_cfg": {"embed_dim": 32,
                  "vision_cfg": {"image_size": 32, "layers": 1, "width": 32, "patch_size": 8, "head_width": 16},
                  "text_cfg": {"context_length": 16, "vocab_size": 49408, "width": 32, "heads": 2, "layers": 1}},
    "preprocess_cfg": {"mean": [0.481, 0.458, 0.408], "std": [0.269, 0.261, 0.276]},
}


def build_tiny_models(directory: str, seed: int = 0) -> dict[str, str]:
    """Write tiny random models under `directory`; returns the VlmConfig fields that load them."""
    import torch
    os.makedirs(directory, exist_ok=True)
    torch.manual_seed(seed)
    out = {"clip_model": _clip(os.path.join(directory, "clip")),
           "blip2_path": _blip2(os.path.join(directory, "blip2")),
           "sam_checkpoint": _sam(os.path.join(directory, "sam_vit_tiny.pth")),
           "sam_model_type": "vit_tiny"}
    return out


def _clip(d: str) -> str:
    import open_clip
    import torch
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "open_clip_config.json"), "w") as f:
        json.dump(CLIP_CONFIG, f)
    model = open_clip.create_model(f"local-dir:{d}")
    torch.save(model.state_dict(), os.path.join(d, "open_clip_pytorch_model.bin"))
    return f"local-dir:{d}"


def _blip2(d: str) -> str:
    from tokenizers import Tokenizer, models, pre_tokenizers
    from transformers import (Blip2Config, Blip2ForConditionalGeneration, Blip2Processor, BlipImageProcessor,
                              PreTrainedTokenizerFast)
    words = ["<pad>", "</s>", "<unk>", "<s>", "a", "an", "photo", "of", "the", "with", "on", "and", "in"]
    words += list(DEFAULT_VOCABULARY) + list(DEFAULT_COLOURS) + list(DEFAULT_MATERIALS) + list(DEFAULT_DISTRACTORS)
    vocab = {w: i for i, w in enumerate(dict.fromkeys(words))}
    tk = Tokenizer(models.WordLevel(vocab, unk_token="<unk>"))
    tk.pre_tokenizer = pre_tokenizers.Whitespace()
    tok = PreTrainedTokenizerFast(tokenizer_object=tk, pad_token="<pad>", eos_token="</s>", unk_token="<unk>",
                                  bos_token="<s>")
    tok.add_tokens(["<image>"], special_tokens=True)
    n = len(tok)
    cfg = Blip2Config(
        vision_config=dict(hidden_size=32, intermediate_size=64, num_hidden_layers=1, num_attention_heads=2,
                           image_size=32, patch_size=8),
        qformer_config=dict(hidden_size=32, num_hidden_layers=1, num_attention_heads=2, intermediate_size=64,
                            encoder_hidden_size=32, vocab_size=n),
        text_config=dict(model_type="opt", vocab_size=n, hidden_size=32, ffn_dim=64, num_hidden_layers=1,
                         num_attention_heads=2, word_embed_proj_dim=32, max_position_embeddings=128,
                         pad_token_id=0, eos_token_id=1, bos_token_id=3),
        num_query_tokens=4, image_token_index=tok.convert_tokens_to_ids("<image>"))
    model = Blip2ForConditionalGeneration(cfg).eval()
    proc = Blip2Processor(image_processor=BlipImageProcessor(size={"height": 32, "width": 32}), tokenizer=tok,
                          num_query_tokens=4)
    model.save_pretrained(d)
    proc.save_pretrained(d)
    return d


def _sam(path: str) -> str:
    import torch
    from vlmnode.backends.models import _sam_builders
    sam = _sam_builders()["vit_tiny"](checkpoint=None)
    torch.save(sam.state_dict(), path)
    return path
