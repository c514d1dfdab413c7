"""Asking back which one: words that tell candidates apart, and the question that lists them."""
from __future__ import annotations

from agent.llm import lexicon as L
from agent.llm import spatial
from agent.llm.objects import attrs_of, distance, radius_of, room_key
from agent.llm.rooms import FloorPlan

_ORD_WORDS = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth", 6: "sixth"}


def choices(cat: str, cands: list[dict], objects: list[dict], plan: FloorPlan | None = None) -> list[dict]:
    """What tells each candidate apart: [{"id","text","position","before","after"}]."""
    out = []
    for i, c in enumerate(cands):
        others = [o for o in cands if o is not c]
        before, after = "", ""
        uniq = [a for a in sorted(attrs_of(c)) if a in L.COLOURS and all(a not in attrs_of(o) for o in others)]
        uniq = uniq or [a for a in sorted(attrs_of(c)) if all(a not in attrs_of(o) for o in others)]
        lm = _landmark(c, objects, cat)
        key = _lm_key(c, lm)
        theirs = [_lm_key(o, _landmark(o, objects, cat)) for o in others]
        if uniq:
            before = uniq[0]
        elif key and all(t != key for t in theirs):  # another landmark, or on it vs beside it
            after = _lm_words(c, lm)
        elif _room_name(c, plan) and all(_room_name(o, plan) != _room_name(c, plan) for o in others):
            after = "in the " + _room_name(c, plan)
        else:
            after = f"{_ORD_WORDS.get(i + 1, str(i + 1))} from the left"
        text = " ".join(w for w in ("the", before, cat, after) if w)
        out.append({"id": c.get("id"), "text": text, "position": c.get("position"),
                    "before": before, "after": after})
    return out


def _room_name(o: dict, plan: FloorPlan | None) -> str:
    """The floor plan's name of the room an object is in ("office A"), else its own room words."""
    r = plan.of(o) if plan else None
    return r.name if r is not None else room_key(o.get("room"))


def _landmark(c: dict, objects: list[dict], cat: str) -> tuple[dict, float] | None:
    """The nearest other-kind object within 2.5 m of a candidate, with its distance (m)."""
    lab = str(c.get("label", "")).lower()
    best = None
    for o in objects:
        if str(o.get("label", "")).lower() == lab or o is c:
            continue
        d = max(0.0, distance(c, o) - radius_of(o))
        if d <= 2.5 and (best is None or d < best[1]):
            best = (o, d)
    return best


def _lm_key(c: dict, lm) -> tuple | None:
    """(landmark label, whether c is on it): what a landmark phrase tells apart."""
    return (str(lm[0].get("label")), spatial.is_on(c, lm[0])) if lm else None


def _lm_words(c: dict, lm) -> str:
    """'on the table' / 'next to the table' / 'by the table' for a candidate and its landmark, '' without one."""
    if not lm:
        return ""
    o, d = lm
    return ("on the " if spatial.is_on(c, o) else "next to the " if d < 1.0 else "by the ") + str(o.get("label"))


def question(cat: str, choices: list[dict]) -> str:
    """'Which chair do you mean: the chair by the door or the one next to the table?'"""
    parts = []
    for i, ch in enumerate(choices):
        if i == 0:
            parts.append(ch["text"])
        else:
            parts.append(" ".join(w for w in ("the", ch["before"], "one", ch["after"]) if w))
    listed = ", ".join(parts[:-1]) + " or " + parts[-1] if len(parts) > 1 else parts[0]
    return f"Which {cat} do you mean: {listed}?"
