"""Language benchmark: intent / field / route-plan accuracy, clarification precision/recall, latency."""
from __future__ import annotations

import json
import statistics
import time
from pathlib import Path

from agent.llm import routes
from agent.llm.backends import make_backend
from agent.llm.config import LlmConfig
from agent.llm.grounding import Grounder

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"


def flat(d: dict | None, p: str = "") -> dict:
    """Scored fields of a directive as path -> comparable value."""
    out: dict = {}
    if not isinstance(d, dict):
        return out
    if "target" in d:
        t = d["target"]
        if not isinstance(t, dict):
            out[p + "target"] = None
        else:
            out[p + "target.category"] = t.get("category")
            out[p + "target.attributes"] = tuple(sorted(t.get("attributes") or []))
            out[p + "target.ordinal"] = t.get("ordinal")
            if "ordinal_from" in t:
                out[p + "target.ordinal_from"] = t["ordinal_from"]
            rel = t.get("relation")
            if not isinstance(rel, dict):
                out[p + "target.relation"] = None
            else:
                out[p + "target.relation.type"] = rel.get("type")
                if "anchors" in rel:
                    out[p + "target.relation.anchors"] = tuple(a.get("category") for a in rel.get("anchors") or [])
                else:
                    a = rel.get("anchor") or {}
                    out[p + "target.relation.anchor.category"] = a.get("category")
                    out[p + "target.relation.anchor.attributes"] = tuple(sorted(a.get("attributes") or []))
    flat_motion_plan_steps(d, p, out, flat, ("kind", "direction", "amount", "unit"))
    return out


def flat_motion_plan_steps(d: dict, p: str, out: dict, recurse, motion_keys: tuple[str, ...]) -> None:
    """The motion, plan and steps fields of a directive into `out` (steps through `recurse`)."""
    if isinstance(d.get("motion"), dict):
        for k in motion_keys:
            out[p + "motion." + k] = d["motion"].get(k)
    if "plan" in d:
        out[p + "plan"] = tuple(d.get("plan") or [])
    if isinstance(d.get("steps"), list):
        out[p + "steps.count"] = len(d["steps"])
        for i, s in enumerate(d["steps"]):
            if isinstance(s, dict):
                out[f"{p}steps[{i}].intent"] = s.get("intent")
                out.update(recurse(s, f"{p}steps[{i}]."))


def _eq(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= 1e-3 * max(1.0, abs(a))
    return a == b


def load(path: Path | str) -> list[dict]:
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def load_worlds(path: Path | str | None = None) -> dict[str, dict]:
    return {w["name"]: w for w in load(path or DATA / "language_worlds.jsonl")}


def score(items: list[dict], backend: str = "rules", cfg: LlmConfig | None = None,
          worlds: dict | None = None) -> dict:
    """Score one labelled set; returns summary metrics and the failing items."""
    cfg = cfg or LlmConfig()
    b = make_backend(backend, cfg)
    grounder = Grounder(cfg, getattr(b, "embedder", None) or getattr(getattr(b, "rules", None), "embedder", None))
    worlds = worlds if worlds is not None else load_worlds()
    b.parse("warm up the parser")  # first call loads lazily; not an utterance of the set
    n_int = n_field = n_field_ok = n_plan = n_plan_ok = n_follow = n_follow_ok = 0
    tp = fp = fn = 0
    n_ground = n_ground_ok = 0
    lat: list[float] = []
    fails: list[dict] = []
    episodes: list[dict] = []
    per_intent: dict[str, list[int]] = {}
    confusion: dict[str, int] = {}
    for i, e in enumerate(items):
        t0 = time.perf_counter()
        d = b.parse(e["text"])
        if "context" in e and isinstance(e["context"].get("plan"), list):
            frag = routes.plan_fragment(_clean_text(e["text"]))
            d = {"intent": "route", "plan": routes.merge(e["context"]["plan"], frag), "utterance": e["text"]}
        lat.append((time.perf_counter() - t0) * 1000.0)
        exp = e["directive"]
        d = old_form(d)  # these sets write rooms as relation "in" (DESIGN §3 before issue L's target.room)
        ok_int = d.get("intent") == exp.get("intent")
        n_int += ok_int
        pi = per_intent.setdefault(str(exp.get("intent")), [0, 0])
        pi[0] += ok_int
        pi[1] += 1
        if not ok_int:
            key = f"{exp.get('intent')} -> {d.get('intent')}"
            confusion[key] = confusion.get(key, 0) + 1
        ef, gf = flat(exp), flat(d)
        bad = [k for k, v in ef.items() if not _eq(gf.get(k, "<missing>"), v)]
        n_field += len(ef)
        n_field_ok += len(ef) - len(bad)
        ok_plan = None
        if "plan" in exp:
            n_plan += 1
            ok_plan = d.get("plan") == exp["plan"]
            n_plan_ok += ok_plan
        if "followup" in e:
            n_follow += 1
            n_follow_ok += routes.follow_up(d.get("plan") or ["?"]) == e["followup"]
        ok_clar = ok_gid = None
        if "world" in e and e["world"] in worlds:
            w = worlds[e["world"]]
            g = grounder.ground(d.get("target"), w["objects"], tuple(w.get("start", (0, 0, 0))))
            asked = g.status in ("ambiguous", "uncertain")
            want = bool(e.get("clarify"))
            tp += asked and want
            fp += asked and not want
            fn += want and not asked
            ok_clar = asked == want
            if "target_id" in e:
                n_ground += 1
                gid = g.object.get("id") if g.object else None
                ok_gid = gid == e["target_id"]
                n_ground_ok += ok_gid
        success = ok_int and not bad and ok_clar is not False and ok_gid is not False
        episodes.append({"id": f"lang_{i:04d}", "level": (e.get("tags") or ["?"])[0], "scene": e.get("world", "none"),
                         "success": bool(success), "text": e["text"]})
        if not success:
            fails.append({"text": e["text"], "got": {k: v for k, v in d.items() if k != "utterance"},
                          "bad_fields": bad, "clarify_ok": ok_clar, "ground_ok": ok_gid})
    summary = {
        "n": len(items),
        "intent_accuracy": n_int / max(1, len(items)),
        "field_accuracy": n_field_ok / max(1, n_field),
        "plan_exact_match": n_plan_ok / max(1, n_plan),
        "followup_accuracy": n_follow_ok / max(1, n_follow),
        "clarify_precision": tp / (tp + fp) if tp + fp else 1.0,
        "clarify_recall": tp / (tp + fn) if tp + fn else 1.0,
        "grounding_accuracy": n_ground_ok / max(1, n_ground),
        "intent_accuracy_by_intent": {k: round(a / b, 4) for k, (a, b) in sorted(per_intent.items())},
        "confusion": dict(sorted(confusion.items(), key=lambda kv: -kv[1])),
        "latency_ms": {"p50": statistics.median(lat) if lat else 0.0,
                       "p95": sorted(lat)[int(0.95 * (len(lat) - 1))] if lat else 0.0,
                       "max": max(lat) if lat else 0.0},
    }
    return {"summary": summary, "failures": fails, "episodes": episodes}


def old_form(d: dict) -> dict:
    """Issue L's `target.room` in the older labels' form (relation "in" the room; a room goal as its name),
    so the template sets score meaning, not spelling."""
    if d.get("intent") == "sequence":
        return {**d, "steps": [old_form(s) for s in d.get("steps", [])]}
    t = d.get("target")
    if not isinstance(t, dict) or not t.get("room") or isinstance(t.get("room"), dict) and not t["room"].get("name"):
        return d
    t = dict(t)
    room = t.pop("room")
    room = room.get("name") if isinstance(room, dict) else room
    if t.get("category") == "room":
        return {**d, "target": {**t, "category": room}}
    if not t.get("relation"):
        t["relation"] = {"type": "in", "anchor": {"category": room}}
    return {**d, "target": t}


def _clean_text(text: str) -> str:
    from agent.llm.normalize import clean
    return clean(text).text


def run_language_bench(path: str | Path | None = None, backend: str = "rules",
                       cfg: LlmConfig | None = None) -> dict:
    """`nacbot bench --suite language`: main set (or `path`) and the held-out set scored separately."""
    main = score(load(path or DATA / "language.jsonl"), backend, cfg)
    report = {"suite": "language", "episodes": main["episodes"], "summary": main["summary"],
              "failures": main["failures"]}
    held = DATA / "language_heldout.jsonl"
    if path is None and held.exists():
        h = score(load(held), backend, cfg)
        report["heldout"] = h["summary"]
        report["heldout_failures"] = h["failures"]
    return report


if __name__ == "__main__":  # python -m agent.llm.bench [FILE]
    import sys
    r = run_language_bench(sys.argv[1] if len(sys.argv) > 1 else None)
    print(json.dumps({"summary": r["summary"], "heldout": r.get("heldout")}, indent=1))
