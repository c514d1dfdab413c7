"""Object-memory entries as geometry and words: where one is, how big, its attributes, its room key.

Shared by grounding, asking back and the answers (one copy of each reading of an entry's fields).
"""
from __future__ import annotations

import math

from agent.core.wording import attribute_word
from agent.llm.spatial import xy as xy_of  # the one reading of an entry's map position


def room_key(r: object) -> str:
    """A room's words in one form: 'Living_Room ' -> 'living room'."""
    return str(r or "").replace("_", " ").strip().lower()


def distance(a: dict, b: dict) -> float:
    """Planar distance (m) between two entries' centres."""
    (ax, ay), (bx, by) = xy_of(a), xy_of(b)
    return math.hypot(ax - bx, ay - by)


def radius_of(o: dict) -> float:
    """Half the larger footprint side (m): how far an entry reaches from its centre."""
    s = o.get("size") or [0.4, 0.4, 0.4]
    return 0.5 * max(float(s[0]), float(s[1]))


def extent_of(o: dict) -> tuple[float, float]:
    """Footprint (dx, dy) in metres, a 0.4 m default for an entry without a size."""
    s = o.get("size") or [0.4, 0.4, 0.4]
    return float(s[0]), float(s[1])


def attrs_of(o: dict) -> set[str]:
    """An entry's attributes in the lexicon's words (materials, sizes, 'gray' -> 'grey')."""
    return {attribute_word(a) for a in o.get("attributes") or []}


def plural(w: str) -> str:
    """English plural of a label ('box' -> 'boxes', 'lady' -> 'ladies'; a word ending in s stays)."""
    return w if w.endswith("s") else (w[:-1] + "ies" if w.endswith("y") and w[-2:-1] not in "aeiou" else
                                      w + ("es" if w.endswith(("x", "ch", "sh")) else "s"))


def robot_frame(o: dict, pose: tuple[float, float, float]) -> tuple[float, float]:
    """(ahead, left) coordinates of an object in the robot frame, metres."""
    x, y = xy_of(o)
    dx, dy = x - pose[0], y - pose[1]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return c * dx + s * dy, -s * dx + c * dy
