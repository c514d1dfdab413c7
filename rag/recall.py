"""Memory answers in words: where an object is (object memory, then observation log) and what the robot did."""
from __future__ import annotations

import math
import re

from agent.core.payloads import TERMINAL_STATES
from agent.core.wording import ago
from rag.ingest import category_of, task_words

TERMINAL = TERMINAL_STATES


def singular(word: str) -> str:
    """Crude English singular: 'boxes' -> 'box', 'keys' -> 'key', 'batteries' -> 'battery', 'glass' kept."""
    w = word.lower()
    if len(w) <= 3 or w.endswith("ss"):
        return w
    if w.endswith("ies"):
        return w[:-3] + "y"
    if w.endswith(("ches", "shes", "xes", "zes", "sses")):
        return w[:-2]
    return w[:-1] if w.endswith("s") and not w.endswith(("us", "is")) else w


def _xyz(obj: dict) -> tuple[float, float, float] | None:
    p = obj.get("position")
    try:
        x, y = float(p[0]), float(p[1])
        z = float(p[2]) if len(p) > 2 else 0.0
    except (TypeError, ValueError, IndexError):
        return None
    return (x, y, z) if all(math.isfinite(v) for v in (x, y, z)) else None


def _name(obj: dict) -> str:
    return str(obj.get("label") or category_of(obj.get("id", "object")))


def relation_words(obj: dict, others: list[dict], near_radius: float = 2.0) -> str | None:
    """'on the table (table_1)', 'under the desk (desk_1)' or 'near the sofa (sofa_1)' from positions and sizes."""
    p = _xyz(obj)
    if p is None:
        return None
    best, best_d = None, near_radius
    for o in others:
        if o.get("id") == obj.get("id"):
            continue
        q = _xyz(o)
        if q is None:
            continue
        size = o.get("size") if isinstance(o.get("size"), (list, tuple)) and len(o.get("size")) >= 3 else None
        tag = f"the {_name(o)} ({o['id']})" if o.get("id") else f"the {_name(o)}"
        if size:
            sx, sy, sz = (abs(float(s)) for s in size[:3])
            inside = abs(p[0] - q[0]) <= sx / 2 + 0.05 and abs(p[1] - q[1]) <= sy / 2 + 0.05
            if inside and sx * sy > 0.04:
                if p[2] >= q[2] + sz / 2 - 0.05:
                    return f"on {tag}"
                if p[2] < q[2] - 0.05 or p[2] < q[2] + sz / 2 - 0.1:
                    return f"under {tag}"
        d = math.hypot(p[0] - q[0], p[1] - q[1])
        if d < best_d:
            best, best_d = tag, d
    return f"near {best}" if best else None


def match_score(obj: dict, words: list[str]) -> int:
    """How well an object matches target words (last word = category); 0 = not this category."""
    if not words:
        return 0
    label = _name(obj).lower()
    lab_words = [singular(w) for w in re.findall(r"[a-z0-9]+", label)]
    cat = singular(words[-1])
    phrase = " ".join(singular(w) for w in words)
    if not (cat in lab_words or phrase == " ".join(lab_words) or singular(category_of(obj.get("id", ""))) == cat):
        return 0
    attrs = {str(a).lower() for a in obj.get("attributes") or []}
    return 1 + sum(1 for w in words[:-1] if w.lower() in attrs or singular(w) in lab_words)


def describe_location(obj: dict, rel: str | None, now: float | None, t_seen: float | None) -> str:
    """One sentence: where the object is relative to landmarks/rooms and when it was last seen."""
    where = []
    if rel:
        where.append(rel)
    if obj.get("room"):
        where.append(f"in the {str(obj['room']).replace('_', ' ')}")
    p = _xyz(obj)
    place = " ".join(where) if where else (f"at map position ({p[0]:.1f}, {p[1]:.1f})" if p else "somewhere I can't place")
    when = ago(None if now is None or t_seen is None else now - t_seen)
    tail = "; it may have moved since." if (obj.get("stale") or (now is not None and t_seen is not None
                                                                    and now - t_seen > 600)) else "."
    ident = f" ({obj['id']})" if obj.get("id") else ""
    return f"The {_name(obj)}{ident} is {place}; I last saw it {when}{tail}"


def task_sentence(meta: dict, now: float | None) -> str:
    """'went to the sofa (sofa_1) and succeeded 2 minutes ago' from a task record's meta."""
    what = task_words(meta)
    state = meta.get("state", "unknown")
    verb = {"succeeded": "succeeded", "failed": "failed", "canceled": "was canceled",
            "interrupted": "was interrupted"}.get(state, state)
    when = ago(None if now is None else now - float(meta.get("t", now)))
    msg = f" ({meta['message']})" if meta.get("message") and state != "succeeded" else ""
    return f"I was asked to {what} and {verb}{msg}, {when}"


def task_mentions(meta: dict, words: list[str]) -> bool:
    """Whether a task's target or request mentions the target words' category."""
    if not words:
        return False
    cat = singular(words[-1])
    hay = " ".join(str(meta.get(k) or "") for k in ("target_id", "target", "utterance", "message")).lower()
    hay_words = {singular(w) for w in re.findall(r"[a-z0-9]+", hay.replace("_", " "))}
    return cat in hay_words
