"""Issue L's additive directive fields (room, superlative, question, topic, unsupported) in the form grounding and answering read."""
from __future__ import annotations

_CANT = {"pick_up": "pick things up", "carry": "carry things", "put": "put things down or place them",
         "give": "hand things over", "bring": "fetch or bring things", "follow": "follow people",
         "guide": "guide people", "open": "open or close doors and windows", "clean": "clean",
         "other": "do that"}


def compat(d: dict) -> dict:
    """Issue L's extra fields in a form today's grounding and answering use (rooms as an 'in' anchor)."""
    if d.get("intent") == "sequence":
        return {**d, "steps": [compat(s) for s in d.get("steps", [])]}
    if d.get("intent") == "unknown" and "unsupported" in d:
        what = _CANT.get(d["unsupported"], "do that")
        return {**d, "refused": f"I can't {what}: I have no arm and I don't follow people. "
                                "I can go to a place or an object, look for something, or tell you where it is."}
    if d.get("intent") == "unknown" and d.get("non_request"):
        return {**d, "refused": "I only move when you ask me to, so I did not move."}
    t = d.get("target")
    if not isinstance(t, dict):
        return d
    t = dict(t)
    if t.get("category") == "room" and t.get("room"):
        t = {"category": t.pop("room"), "attributes": t.get("attributes", [])}
    elif t.get("room") and not t.get("relation"):
        t["relation"] = {"type": "in", "anchor": {"category": t.pop("room")}}
    sup = t.pop("superlative", None)
    if isinstance(sup, dict):
        if sup.get("anchor") and not t.get("relation"):
            t["relation"] = {"type": "near", "anchor": sup["anchor"]}
        elif sup.get("kind") in ("closest", "farthest") and t.get("ordinal") is None:
            t["ordinal"], t["ordinal_from"] = 1, "near" if sup["kind"] == "closest" else "far"
        elif sup.get("kind") in ("biggest", "smallest", "tallest", "shortest"):
            word = {"biggest": "large", "smallest": "small", "tallest": "tall", "shortest": "short"}[sup["kind"]]
            t["attributes"] = list(t.get("attributes", [])) + [word]
    t.pop("room", None)
    if t.get("category") is None and d.get("intent") == "locate" and isinstance(t.get("relation"), dict):
        anchor = t["relation"].get("anchor") or (t["relation"].get("anchors") or [None])[0]
        if anchor:  # "what is on the counter": until placement answers exist, say where the anchor is
            t = dict(anchor)
    if t.get("category") is None and not (isinstance(t.get("relation"), dict) and t["relation"].get("type") == "between"):
        anchor = (t.get("relation") or {}).get("anchor")
        if anchor:  # "go stand behind the sofa": go to the sofa (the side is not a goal yet)
            t = dict(anchor)
    return {**d, "target": t}
