"""Inference with the committed nacbot-nlu weights: text -> (class, word tags) -> directive."""
from __future__ import annotations

import threading
from pathlib import Path

import torch

from agent.llm.nlu import decode as D
from agent.llm.nlu.tags import INTENTS, TAGS, words

WEIGHTS = Path(__file__).resolve().parent / "weights"
MODEL_NAME = "nacbot-nlu"


def encode_words(tok, batch: list[list[str]], max_len: int = 64):
    """Sub-word ids plus, per utterance, the index of each word's first sub-word (-1: cut off)."""
    enc = tok(batch, is_split_into_words=True, return_tensors="pt", padding=True, truncation=True,
              max_length=max_len)
    firsts = []
    for b in range(len(batch)):
        ids = enc.word_ids(b)
        pos = [-1] * len(batch[b])
        for i, w in enumerate(ids):
            if w is not None and pos[w] < 0:
                pos[w] = i
        firsts.append(pos)
    return enc, firsts


_SHARED: dict[tuple, tuple] = {}
_SHARED_LOCK = threading.Lock()


def shared_model(model_dir: Path, quantize: bool) -> tuple:
    """(model, tokenizer, meta), loaded once per process and weights file (a bench worker builds an LLMNode
    per episode: ~2 s of loading each time otherwise). Inference only, so sharing across threads is safe."""
    from transformers import AutoTokenizer

    from agent.llm.nlu.model import encoder_path, load
    f = Path(model_dir) / "nlu.safetensors"
    key = (str(f.resolve()), f.stat().st_mtime_ns if f.exists() else 0, quantize)
    with _SHARED_LOCK:
        if key not in _SHARED:
            model, meta = load(model_dir, quantize=quantize)
            _SHARED[key] = (model, AutoTokenizer.from_pretrained(encoder_path()), meta)
        return _SHARED[key]


class LearnedParser:
    """Loads once (thread-safe), then reads utterances on the CPU."""

    def __init__(self, model_dir: str | Path = WEIGHTS, threads: int | None = 1, quantize: bool = False):
        self.model_dir = Path(model_dir)
        self.threads = threads
        self.quantize = quantize
        self._lock = threading.Lock()
        self._model = None
        self._tok = None
        self.meta: dict = {}

    def _load(self):
        with self._lock:
            if self._model is None:
                if self.threads:
                    torch.set_num_threads(self.threads)
                self._model, self._tok, self.meta = shared_model(self.model_dir, self.quantize)
        return self._model, self._tok

    def read(self, ws: list[str]) -> tuple[str, list[str], float]:
        """(class, one tag per word, class probability) for one utterance's words."""
        return self.read_many([ws])[0]

    def read_many(self, batch: list[list[str]]) -> list[tuple[str, list[str], float]]:
        """`read` for several utterances in one forward pass (a sequence's steps)."""
        model, tok = self._load()
        out: list[tuple[str, list[str], float]] = [("chat", [], 0.0)] * len(batch)
        todo = [i for i, ws in enumerate(batch) if ws]
        if not todo:
            return out
        enc, firsts = encode_words(tok, [batch[i] for i in todo])
        with torch.no_grad():
            il, tl = model(enc["input_ids"], enc["attention_mask"])
        p = torch.softmax(il, -1)
        best = tl.argmax(-1).tolist()
        for b, i in enumerate(todo):
            k = int(p[b].argmax())
            tags = [TAGS[best[b][j]] if j >= 0 else "O" for j in firsts[b]]
            out[i] = (INTENTS[k], repair(tags), float(p[b, k]))
        return out

    def parse_steps(self, texts: list[str]) -> list[dict]:
        """Each text read as one step (another reader's split of a sequence), all in one forward pass."""
        many = [words(t) for t in texts]
        out = []
        for ws, text, (intent, tags, _) in zip(many, texts, self.read_many(many)):
            if intent == "sequence":  # a step cannot be a sequence: read it as its tags say
                intent = "navigate" if any(t.endswith("-TGT") for t in tags) else "unknown"
            out.append(D.decode(ws, intent, tags, text.strip(), depth=1))
        return out

    def parse(self, text: str) -> tuple[dict, float]:
        """(directive, confidence of its class)."""
        ws = words(text)
        intent, tags, conf = self.read(ws)
        d = D.decode(ws, intent, tags, text.strip(), parse=lambda many: [r[:2] for r in self.read_many(many)])
        return d, conf


def repair(tags: list[str]) -> list[str]:
    """An I- that does not continue its slot starts one (greedy decoding's only inconsistency)."""
    out = []
    for i, t in enumerate(tags):
        if t.startswith("I-") and (i == 0 or out[-1][2:] != t[2:]):
            t = "B-" + t[2:]
        out.append(t)
    return out
