"""A bare room beside a thing in a verb-less list is where the thing is: "hallway, wooden door" and "white
door, hallway. quick" name one goal (the wooden door in the hallway), not a walk to the hallway and then a
door. Exact bookkeeping on the parse: only a two-step sequence with one bare room step and one thing step
without a room, from a text with no sequence marker ("then", "and", "after", ...) and at most one verb of
going, is merged; "go to the kitchen, then the fridge", "kitchen and then the fridge" and "go to the
kitchen, go to the fridge" stay two steps.
"""
from __future__ import annotations

import re

# markers of order make a list of two steps really two; so does a verb of going for each step
_MARKERS = re.compile(r"\b(then|and|after|afterwards|next|followed|first|before|later|finally|also|plus)\b")
_VERBS = re.compile(r"\b(go|goes|going|drive|head|move|walk|come|get|take|visit|find|look|search|return|"
                    r"navigate|proceed|stop|wait)\b")


def _bare_room(step: dict) -> str | None:
    """The room a step goes to when it is only a room ("the hallway"), else None."""
    t = step.get("target") or {}
    if step.get("intent") != "navigate" or t.get("category") != "room" or not isinstance(t.get("room"), str):
        return None
    if any(k not in ("category", "room") for k in t):
        return None
    return t["room"]


def _roomless_thing(step: dict) -> bool:
    """A step to a thing that names no room and no relation of its own."""
    t = step.get("target") or {}
    cat = t.get("category")
    return (step.get("intent") in ("navigate", "find") and isinstance(cat, str) and cat != "room"
            and not t.get("room") and not t.get("relation"))


def merge_room_into_thing(d: dict, text: str) -> dict:
    """``d`` with a verb-less "room, thing" (or "thing, room") pair made one goal in that room; else ``d``."""
    steps = d.get("steps")
    if d.get("intent") != "sequence" or not isinstance(steps, list) or len(steps) != 2:
        return d
    words = re.sub(r"[^a-z0-9' ]+", " ", str(text).lower())
    if _MARKERS.search(words) or len(_VERBS.findall(words)) > 1:
        return d
    for i in (0, 1):
        room, thing = _bare_room(steps[i]), steps[1 - i]
        if room is not None and _roomless_thing(thing):
            t = {**thing["target"], "room": room, "relation": {"type": "in", "anchor": {"category": room}}}
            out = {k: v for k, v in d.items() if k != "steps"}
            return {**out, **{k: v for k, v in thing.items() if k not in ("target", "utterance")},
                    "intent": thing["intent"], "target": t}
    return d
