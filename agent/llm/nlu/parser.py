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


class LearnedParser:
    """Loads once (thread-safe), then reads utterances on the CPU."""

    def __init__(self, model_dir: str | Path = WEIGHTS, threads: int | None = 1):
        self.model_dir = Path(model_dir)
        self.threads = threads
        self._lock = threading.Lock()
        self._model = None
        self._tok = None
        self.meta: dict = {}

    def _load(self):
        with self._lock:
            if self._model is None:
                from transformers import AutoTokenizer

                from agent.llm.nlu.model import encoder_path, load
                if self.threads:
                    torch.set_num_threads(self.threads)
                self._model, self.meta = load(self.model_dir)
                self._tok = AutoTokenizer.from_pretrained(encoder_path())
        return self._model, self._tok

    def read(self, ws: list[str]) -> tuple[str, list[str], float]:
        """(class, one tag per word, class probability) for one utterance's words."""
        model, tok = self._load()
        if not ws:
            return "chat", [], 0.0
        enc, firsts = encode_words(tok, [ws])
        with torch.no_grad():
            il, tl = model(enc["input_ids"], enc["attention_mask"])
        p = torch.softmax(il[0], -1)
        k = int(p.argmax())
        best = tl[0].argmax(-1).tolist()
        tags = [TAGS[best[i]] if i >= 0 else "O" for i in firsts[0]]
        return INTENTS[k], repair(tags), float(p[k])

    def parse(self, text: str) -> tuple[dict, float]:
        """(directive, confidence of its class)."""
        ws = words(text)
        intent, tags, conf = self.read(ws)
        d = D.decode(ws, intent, tags, text.strip(), parse=lambda sw: self.read(sw)[:2])
        return d, conf


def repair(tags: list[str]) -> list[str]:
    """An I- that does not continue its slot starts one (greedy decoding's only inconsistency)."""
    out = []
    for i, t in enumerate(tags):
        if t.startswith("I-") and (i == 0 or out[-1][2:] != t[2:]):
            t = "B-" + t[2:]
        out.append(t)
    return out
