"""Issue L's additive directive fields in a form that passes the schema and that grounding reads as is.

Kept: ``target.room``, ``{"category": "room", "room": ...}`` goals, ``target.superlative``, ``question`` and
``property`` (agent.llm.grounding / agent.llm.questions read them). Changed only where the schema needs an
object: a placement question ("what is on the counter?", category null) becomes the anchor as target plus
``"placement": <relation type>``; "go hide behind the sofa" (no object) becomes the sofa with ``"side":
"behind"`` (a spot on that side, agent.llm.places); "wait next to the door" goes to the door.
``in_room_relation``: a motion target's room also as relation 'in' (what the TEN's search reads).
"""
from __future__ import annotations

from agent.llm.places import SIDES

_CANT = {"pick_up": "pick things up", "carry": "carry things", "put": "put things down or place them",
         "give": "hand things over", "bring": "fetch or bring things", "follow": "follow people",
         "guide": "guide people", "open": "open or close doors and windows", "clean": "clean",
         "other": "do that"}
_WHY = {"follow": "I only drive to places and things you name", "guide": "I only drive to places and things you name",
        "clean": "I have no cleaning tools", "other": "that is beyond what I was built for"}
INSTEAD = "I can go to a place, a room or an object, look for something, or tell you what I see and where things are."


def refusal(kind: str) -> str:
    """'I can't pick things up: I have no arm. I can go to ...' for an unsupported action."""
    what = _CANT.get(kind, "do that")
    return f"I can't {what}: {_WHY.get(kind, 'I have no arm')}. {INSTEAD}"


def compat(d: dict) -> dict:
    """The parser's directive with its additive fields kept, in schema-valid form."""
    if d.get("intent") == "sequence":
        return {**d, "steps": [compat(s) for s in d.get("steps", [])]}
    if d.get("intent") == "unknown" and "unsupported" in d:
        return {**d, "refused": refusal(str(d["unsupported"]))}
    if d.get("intent") == "unknown" and d.get("non_request"):
        return {**d, "refused": "I only move when you ask me to, so I did not move."}
    t = d.get("target")
    if not isinstance(t, dict):
        return d
    t = dict(t)
    rel = t.get("relation") if isinstance(t.get("relation"), dict) else None
    if t.get("category") is None and rel and rel.get("type") != "between":
        anchor = rel.get("anchor") or (rel.get("anchors") or [None])[0]
        if anchor:
            room = t.get("room")
            t = dict(anchor)
            if room and not t.get("room"):
                t["room"] = room
            if d.get("intent") == "locate":  # "what is on the counter": the anchor, and what to list around it
                return {**d, "target": t, "question": "placement", "placement": rel.get("type")}
            if rel.get("type") in SIDES:  # "go hide behind the sofa": that side of the sofa (agent.llm.places)
                t["side"] = rel["type"]
    return {**d, "target": t}


def in_room_relation(d: dict) -> dict:
    """A motion directive to an object in a named room, with no other relation, also carries DESIGN §3's
    ``relation`` 'in' that room: the form the TEN's search reads to look there (``room`` stays for grounding)."""
    if d.get("intent") == "sequence":
        return {**d, "steps": [in_room_relation(s) for s in d.get("steps", [])]}
    t = d.get("target")
    if d.get("intent") not in ("navigate", "find") or not isinstance(t, dict):
        return d
    room = t.get("room")
    if not isinstance(room, str) or not room or t.get("category") in (None, "room") or t.get("relation"):
        return d
    return {**d, "target": {**t, "relation": {"type": "in", "anchor": {"category": room}}}}
