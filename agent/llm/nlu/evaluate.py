"""Scores of a parser on a labelled set in issue L's label space (tests/data/nlu_dev_heldout.md).

`python -m agent.llm.nlu.evaluate [--backend learned|rules] [--data FILE]` prints intent accuracy (DESIGN
intents), class accuracy (the finer classes: question kinds, move kinds, unsupported, non-requests),
field accuracy, exact match, per-class scores, a confusion list and parse latency. The learned
parser is scored on its raw output (before `compat`), the rules on theirs: fields the rules cannot
express (rooms, superlatives, question kinds) count as misses for them.
"""
from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter, defaultdict
from pathlib import Path

from agent.llm.bench import flat_motion_plan_steps

DEV = Path(__file__).resolve().parents[3] / "tests" / "data" / "nlu_dev_heldout.jsonl"


def label_class(d: dict) -> str:
    """The fine class of a directive (the model's classes; 'unknown' for anything else)."""
    it = d.get("intent")
    if it == "move":
        return (d.get("motion") or {}).get("kind") or "move"
    if it == "locate":
        return d.get("question") or "where"
    if it == "chat":
        return "capabilities" if d.get("topic") == "capabilities" else "chat"
    if it == "unknown":
        if d.get("unsupported"):
            return "unsupported"
        if d.get("non_request"):
            return "non_request"
        return "unknown"
    return str(it)


def _np(t: dict | None, p: str, out: dict) -> None:
    if not isinstance(t, dict):
        out[p] = None
        return
    out[p + ".category"] = t.get("category")
    out[p + ".attributes"] = tuple(sorted(a.replace("colour", "color") for a in (t.get("attributes") or [])))


def fields(d: dict, p: str = "") -> dict:
    """Scored fields: path -> comparable value (missing and empty count as the same)."""
    out: dict = {}
    if "target" in d:
        t = d.get("target")
        _np(t, p + "target", out)
        if isinstance(t, dict):
            if t.get("ordinal") is not None:
                out[p + "target.ordinal"] = t.get("ordinal")
            if t.get("room"):
                out[p + "target.room"] = t["room"]
            sup = t.get("superlative")
            if isinstance(sup, dict):
                out[p + "target.superlative.kind"] = sup.get("kind")
                if sup.get("anchor"):
                    out[p + "target.superlative.anchor"] = (sup["anchor"] or {}).get("category")
            rel = t.get("relation")
            if isinstance(rel, dict):
                out[p + "target.relation.type"] = rel.get("type")
                anchors = rel.get("anchors") or ([rel["anchor"]] if rel.get("anchor") else [])
                out[p + "target.relation.anchors"] = tuple((a or {}).get("category") for a in anchors)
    if d.get("question"):
        out[p + "question"] = d["question"]
    if d.get("property"):
        out[p + "property"] = d["property"]
    flat_motion_plan_steps(d, p, out, fields, ("kind", "direction", "amount"))
    return out


def _eq(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= 0.02 * max(1.0, abs(b))
    return a == b


def evaluate(items: list[dict], parse) -> dict:
    """Scores of `parse(text) -> directive` on labelled items ({"text", "directive"})."""
    n = len(items)
    ok_int = ok_cls = ok_exact = n_f = ok_f = 0
    per: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    confusion: Counter = Counter()
    lat: list[float] = []
    fails: list[dict] = []
    for e in items:
        t0 = time.perf_counter()
        d = parse(e["text"])
        lat.append((time.perf_counter() - t0) * 1000.0)
        want = e["directive"]
        wc, gc = label_class(want), label_class(d)
        ok_int += d.get("intent") == want.get("intent")
        ok_cls += wc == gc
        per[wc][1] += 1
        ef, gf = fields(want), fields(d)
        bad = [k for k, v in ef.items() if not _eq(gf.get(k), v)]
        n_f += len(ef)
        ok_f += len(ef) - len(bad)
        exact = wc == gc and not bad
        ok_exact += exact
        per[wc][0] += exact
        if wc != gc:
            confusion[(wc, gc)] += 1
        if not exact:
            fails.append({"text": e["text"], "want": wc, "got": gc, "bad": bad,
                          "directive": {k: v for k, v in d.items() if k != "utterance"}})
    lat.sort()
    return {"n": n, "intent_accuracy": round(ok_int / max(1, n), 4), "class_accuracy": round(ok_cls / max(1, n), 4),
            "field_accuracy": round(ok_f / max(1, n_f), 4), "exact_match": round(ok_exact / max(1, n), 4),
            "per_class_exact": {k: round(a / b, 3) for k, (a, b) in sorted(per.items())},
            "confusion": {f"{a} -> {b}": c for (a, b), c in confusion.most_common(15)},
            "latency_ms": {"p50": round(statistics.median(lat), 2) if lat else 0.0,
                           "p95": round(lat[int(0.95 * (len(lat) - 1))], 2) if lat else 0.0},
            "failures": fails}


def as_labels(d: dict) -> dict:
    """A backend's final directive back in the label space (inverse of compat's placement and refusal forms)."""
    if d.get("intent") == "sequence":
        return {**d, "steps": [as_labels(s) for s in d.get("steps", [])]}
    if d.get("intent") == "move" and d.get("vague_amount") and isinstance(d.get("motion"), dict):
        d = {**d, "motion": {**d["motion"], "amount": None}}  # "a bit": no number was said (the robot's default)
    if d.get("intent") == "unknown" and "refused" in d and not d.get("unsupported"):
        return {**d, "non_request": True}
    t = d.get("target")
    if isinstance(t, dict) and t.get("room") and (t.get("relation") or {}).get("type") == "in" and \
            ((t["relation"].get("anchor") or {}).get("category")) == t["room"]:
        d = {**d, "target": {k: v for k, v in t.items() if k != "relation"}}  # compat's copy of the room
    t = d.get("target")
    if isinstance(t, dict) and t.get("side"):  # compat's "go hide behind the sofa": the spot, not the sofa
        anchor = {k: v for k, v in t.items() if k not in ("side", "room")}
        d = {**d, "target": {"category": None, "relation": {"type": t["side"], "anchor": anchor},
                             **({"room": t["room"]} if t.get("room") else {})}}
    if d.get("intent") == "locate" and d.get("placement") and isinstance(d.get("target"), dict):
        anchor = {k: v for k, v in d["target"].items() if k != "room"}
        t = {"category": None, "relation": {"type": d["placement"], "anchor": anchor}}
        if d["target"].get("room"):
            t["room"] = d["target"]["room"]
        return {**d, "target": t}
    return d


def parser_for(backend: str, model_dir: str | None = None):
    """`parse(text) -> directive` for a backend: 'learned' scores the raw model output (before compat);
    'learned-backend' the whole `--llm learned` path the robot uses (rules' checks, guard, compat)."""
    if backend == "learned-backend":
        from agent.llm.backends import make_backend
        from agent.llm.config import LlmConfig
        if model_dir:  # other weights (a new run's) behind the same whole path
            from agent.llm.nlu.backend import LearnedBackend
            b = LearnedBackend(LlmConfig(), model_dir)
        else:
            b = make_backend("learned", LlmConfig())
        b.parse("warm up")
        return lambda text: as_labels(b.parse(text))
    if backend == "learned":
        from agent.llm.nlu.parser import WEIGHTS, LearnedParser
        p = LearnedParser(model_dir or WEIGHTS)
        p.parse("warm up")
        return lambda text: p.parse(text)[0]
    from agent.llm.backends import make_backend
    from agent.llm.config import LlmConfig
    b = make_backend(backend, LlmConfig())
    b.parse("warm up")
    return lambda text: as_labels(b.parse(text))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agent.llm.nlu.evaluate")
    ap.add_argument("file", nargs="?", default=None)
    ap.add_argument("--data", default=None, help="the labelled JSONL set (default: the dev held-out set)")
    ap.add_argument("--backend", default="learned", help="learned (the model) | learned-backend | rules | ...")
    ap.add_argument("--model-dir", default=None)
    ap.add_argument("--failures", type=int, default=0, help="print this many failures")
    ap.add_argument("--record", default=None, metavar="DIR",
                    help="write the dev held-out figures into DIR/nlu.json (only with the dev held-out set)")
    a = ap.parse_args(argv)
    with open(a.data or a.file or str(DEV), encoding="utf-8") as f:
        items = [json.loads(line) for line in f if line.strip()]
    r = evaluate(items, parser_for(a.backend, a.model_dir))
    fails = r.pop("failures")
    print(json.dumps(r, indent=1))
    if a.record and Path(a.data or a.file or DEV).resolve() == DEV.resolve():
        from agent.llm.nlu.record import record_heldout
        record_heldout(a.record, "backend" if a.backend == "learned-backend" else "model", r)
    for x in fails[: a.failures]:
        print(json.dumps(x))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
