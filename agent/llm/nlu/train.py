"""`nacbot train language`: generate the corpus, fine-tune the top of MiniLM with both heads, save.

Deterministic for a seed (corpus, init, batch order; CPU kernels with fixed threads).
"""
from __future__ import annotations

import json
import random
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import torch
from torch import nn

from agent.llm.nlu.corpus import Example, build
from agent.llm.nlu.parser import WEIGHTS, encode_words, parse_words, read_batch, step_spans
from agent.llm.nlu.tags import INTENT_ID, INTENTS, TAG_ID, TAGS


@dataclass
class TrainConfig:
    seed: int = 0
    n_train: int = 48000  # generated utterances (2 epochs: ~3000 steps of ~0.3 s on this 2-core CPU)
    n_val: int = 1500  # generated utterances held out from training (same grammar: the training-style set)
    epochs: int = 2
    batch: int = 32  # utterances per step
    lr: float = 1e-4  # encoder layers
    head_lr: float = 2e-3  # heads
    train_layers: int = 4  # top MiniLM layers fine-tuned (task D: 4 beat 3 on val exact 0.921 vs 0.883 in 17.5 min)
    threads: int = 2  # torch CPU threads (this machine has 2 cores)
    out: str = str(WEIGHTS)
    max_minutes: float = 90.0  # safety stop only (recorded): a run cut by it is not reproducible
    steps: int = 0  # optimiser steps at most (0: the epochs decide); a step cap keeps a run reproducible
    # the second corpus source (speaker.py) and enumerated lists mixed in: session 3 trained with it (21.5 min)
    # and it was not better on probe / probe2 (whole path exact 0.980 / 0.946 vs 0.993 / 0.954) nor on the
    # generated validation, so the committed weights are trained without it
    speaker: bool = False

    def __post_init__(self) -> None:
        if int(self.steps) < 0:
            raise ValueError(f"TrainConfig.steps must be >= 0 (0: no cap), got {self.steps!r}")
        for k in ("n_train", "n_val", "epochs", "batch", "train_layers", "threads"):
            if int(getattr(self, k)) <= 0:
                raise ValueError(f"TrainConfig.{k} must be > 0, got {getattr(self, k)!r}")
        if not 1 <= self.train_layers <= 6:
            raise ValueError(f"TrainConfig.train_layers must be in 1..6, got {self.train_layers}")
        if not (self.lr > 0 and self.head_lr > 0 and self.max_minutes > 0):
            raise ValueError("TrainConfig: lr, head_lr and max_minutes must be > 0")


def _labels(batch: list[Example], firsts: list[list[int]], width: int) -> torch.Tensor:
    y = torch.full((len(batch), width), -100, dtype=torch.long)
    for b, (ex, pos) in enumerate(zip(batch, firsts)):
        for w, i in enumerate(pos):
            if i >= 0:
                y[b, i] = TAG_ID[ex.tags[w]]
    return y


def step_class(d: dict) -> str:
    """The model class of one step's directive (a move by its kind)."""
    if d.get("intent") == "move":
        return (d.get("motion") or {}).get("kind") or "forward"
    if d.get("intent") == "locate":
        return d.get("question") or "where"
    if d.get("intent") == "chat":
        return "capabilities" if d.get("topic") == "capabilities" else "chat"
    return str(d.get("intent"))


def _step_labels(batch: list[Example], firsts: list[list[int]], mask: torch.Tensor):
    """(batch index, first, end sub-word) of every step of the batch's sequences and each step's class."""
    spans: list[tuple[int, int, int]] = []
    ys: list[int] = []
    lens = mask.sum(1).tolist()
    for b, ex in enumerate(batch):
        if ex.intent != "sequence":
            continue
        sp = step_spans(ex.words, ex.tags, firsts[b], int(lens[b]))
        steps = ex.directive.get("steps") or []
        if not sp or len(sp) != len(steps) or any(step_class(d) not in INTENT_ID for d in steps):
            continue
        spans += [(b, s, e) for s, e in sp]
        ys += [INTENT_ID[step_class(d)] for d in steps]
    return spans, ys


def _bottom_cache(model, tok, data: list[Example], batch: int = 128) -> list[tuple[torch.Tensor, list[int]]]:
    """Per utterance: the frozen layers' output over its real sub-words, and its words' first sub-words."""
    out: list[tuple[torch.Tensor, list[int]]] = []
    model.eval()
    with torch.no_grad():
        for s in range(0, len(data), batch):
            chunk = data[s:s + batch]
            enc, firsts = encode_words(tok, [e.words for e in chunk])
            h = model.bottom(enc["input_ids"], enc["attention_mask"])
            lens = enc["attention_mask"].sum(1).tolist()
            out += [(h[b, :n].clone(), firsts[b]) for b, n in enumerate(lens)]
    model.train()
    return out


def _batch_from_cache(cache, idx: list[int]) -> tuple[torch.Tensor, torch.Tensor, list[list[int]]]:
    width = max(cache[i][0].shape[0] for i in idx)
    h = torch.zeros(len(idx), width, cache[idx[0]][0].shape[1])
    mask = torch.zeros(len(idx), width, dtype=torch.long)
    for b, i in enumerate(idx):
        n = cache[i][0].shape[0]
        h[b, :n] = cache[i][0]
        mask[b, :n] = 1
    return h, mask, [cache[i][1] for i in idx]


def _batches(cache, batch: int, rng: random.Random, pool: int = 50) -> list[list[int]]:
    """Shuffled batches of similar length: shuffle, sort each pool of `pool` batches by length, cut, shuffle
    the batches (less padding: measured 0.30 -> 0.19 s per step)."""
    order = list(range(len(cache)))
    rng.shuffle(order)
    out: list[list[int]] = []
    for s in range(0, len(order), batch * pool):
        chunk = sorted(order[s:s + batch * pool], key=lambda i: cache[i][0].shape[0])
        out += [chunk[k:k + batch] for k in range(0, len(chunk) - batch + 1, batch)]
    rng.shuffle(out)
    return out


def evaluate(model, tok, data: list[Example], batch: int = 64) -> dict:
    """Class accuracy, word-tag accuracy and directive exact match, read as the parser reads (a sequence's
    steps from the step head when sure, else re-read)."""
    model.eval()
    ok_i = ok_t = n_t = ok_d = 0

    def reread(many: list[list[str]]) -> list[tuple[str, list[str]]]:
        return [r[:2] for r in read_batch(model, tok, many)]

    for s in range(0, len(data), batch):
        chunk = data[s:s + batch]
        for e, r in zip(chunk, read_batch(model, tok, [e.words for e in chunk])):
            ok_i += r[0] == e.intent
            ok_t += sum(a == b_ for a, b_ in zip(r[1], e.tags))
            n_t += len(e.tags)
            ok_d += _same(parse_words(e.words, r, e.text, reread), e.directive)
    model.train()
    n = max(1, len(data))
    return {"intent_accuracy": round(ok_i / n, 4), "tag_accuracy": round(ok_t / max(1, n_t), 4),
            "directive_exact": round(ok_d / n, 4), "n": len(data)}


def _strip(d):
    if isinstance(d, dict):
        return {k: _strip(v) for k, v in d.items() if k not in ("utterance", "text", "refused", "reason")}
    if isinstance(d, list):
        return [_strip(x) for x in d]
    return d


def _same(a: dict, b: dict) -> bool:
    return _strip(a) == _strip(b)


def train(cfg: TrainConfig, log=print) -> dict:
    from transformers import AutoTokenizer

    from agent.llm.nlu.model import JointParser, encoder_path, save
    t0 = time.monotonic()
    random.seed(cfg.seed)
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    data = build(cfg.n_train + cfg.n_val, seed=cfg.seed, speaker=cfg.speaker)
    rng = random.Random(cfg.seed)
    rng.shuffle(data)
    val, train_set = data[:cfg.n_val], data[cfg.n_val:]
    tok = AutoTokenizer.from_pretrained(encoder_path())
    model = JointParser(train_layers=cfg.train_layers)
    enc_params = [p for n, p in model.named_parameters() if p.requires_grad and n.startswith("encoder.")]
    head_params = [p for n, p in model.named_parameters() if p.requires_grad and not n.startswith("encoder.")]
    opt = torch.optim.AdamW([{"params": enc_params, "lr": cfg.lr}, {"params": head_params, "lr": cfg.head_lr}],
                            weight_decay=0.01)
    steps_total = cfg.epochs * (len(train_set) // cfg.batch)
    if cfg.steps:
        steps_total = min(steps_total, cfg.steps)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda s: min(1.0, (s + 1) / 200) * max(0.05, 1 - s / max(1, steps_total)))
    ce = nn.CrossEntropyLoss()
    ce_tag = nn.CrossEntropyLoss(ignore_index=-100)
    cache = _bottom_cache(model, tok, train_set)  # the frozen layers once, not every epoch (~2x faster)
    log(f"frozen layers cached for {len(train_set)} utterances in {(time.monotonic() - t0) / 60:.1f} min")
    model.train()
    step, stopped_early = 0, False
    for epoch in range(cfg.epochs):
        for idx in _batches(cache, cfg.batch, rng):
            batch = [train_set[i] for i in idx]
            h, mask, firsts = _batch_from_cache(cache, idx)
            y_int = torch.tensor([INTENT_ID[e.intent] for e in batch])
            y_tag = _labels(batch, firsts, h.shape[1])
            il, tl, hs = model.top(h, mask)
            loss = ce(il, y_int) + ce_tag(tl.reshape(-1, len(TAGS)), y_tag.reshape(-1))
            spans, y_step = _step_labels(batch, firsts, mask)
            if spans:  # each step of a sequence classified from the same pass (the parser's one-read path)
                loss = loss + ce(model.steps(hs, spans), torch.tensor(y_step))
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            opt.step()
            sched.step()
            step += 1
            if step % 100 == 0:
                log(f"epoch {epoch + 1} step {step}/{steps_total} loss {loss.item():.4f} "
                    f"{(time.monotonic() - t0) / 60:.1f} min")
            if (time.monotonic() - t0) / 60 > cfg.max_minutes:
                stopped_early = True
                break
            if step >= steps_total:
                break
        if step >= steps_total:
            break
        if stopped_early:
            break
    train_s = time.monotonic() - t0
    scores = evaluate(model, tok, val)
    meta = {"name": "nacbot-nlu", "config": asdict(cfg), "steps": step, "stopped_early": stopped_early,
            "train_minutes": round(train_s / 60, 2), "validation": scores,
            "note": "validation = held-out utterances of the training grammar (training-style set), not the "
                    "dev held-out set"}
    save(model, cfg.out, meta)
    log(json.dumps(meta["validation"]))
    return meta
