"""Position qualifiers said of a thing ("the east window", "the left-hand door", "the far wall"): words that
say where it is, never what it is. Grounding never filters on them (perception reports no 'east'); when several
things fit, the qualifier picks one by where it is (east: largest map x, north: largest map y, left: leftmost
from the robot, far: farthest from the robot)."""
from __future__ import annotations

import math

from agent.llm.spatial import xy

# Words that say where a thing is in a room or a building, not what it is ("the east window")
QUALIFIERS = frozenset({"north", "south", "east", "west", "northern", "southern", "eastern", "western",
                        "northeast", "northwest", "southeast", "southwest", "north-east", "north-west",
                        "south-east", "south-west", "left", "right", "left-hand", "right-hand", "lefthand",
                        "righthand", "far", "near", "nearside", "farside", "middle", "centre", "center",
                        "central", "end", "rear", "back", "front", "upper", "lower", "top", "bottom", "inner", "outer",
                        "left-most", "right-most", "side"})
# one spelling of each qualifier ("left hand" and "lefthand" are "left-hand"; "centre" is "middle")
QUALIFIER_OF = {"lefthand": "left-hand", "righthand": "right-hand", "left-most": "left", "right-most": "right",
                "centre": "middle", "center": "middle", "central": "middle", "northern": "north",
                "southern": "south", "eastern": "east", "western": "west", "northeast": "north-east",
                "northwest": "north-west", "southeast": "south-east", "southwest": "south-west"}
_COMPASS = {"east": (1, 0), "west": (-1, 0), "north": (0, 1), "south": (0, -1), "north-east": (1, 1),
            "north-west": (-1, 1), "south-east": (1, -1), "south-west": (-1, -1)}
APART_M = 0.5  # the chosen one must lead the next by this much (m) along the qualifier's direction


def is_qualifier(word: object) -> bool:
    """A word that says where a thing is (never filtered against perception's attributes)."""
    return isinstance(word, str) and QUALIFIER_OF.get(word, word) in QUALIFIERS


def pick(cands: list[dict], quals: list[str], pose: tuple[float, float, float]) -> list[dict]:
    """The candidates the qualifiers leave: the one furthest along each direction they name, when it clearly
    leads (else all of them, and the robot asks which); qualifiers without a direction leave all."""
    for q in quals:
        q = QUALIFIER_OF.get(q, q)
        if len(cands) < 2:
            break
        if q in _COMPASS:
            ux, uy = _COMPASS[q]
            key = lambda o: ux * xy(o)[0] + uy * xy(o)[1]
        elif q in ("left", "left-hand", "right", "right-hand"):
            sign = 1.0 if q.startswith("left") else -1.0
            c, s = math.cos(pose[2]), math.sin(pose[2])
            key = lambda o: sign * math.atan2(-s * (xy(o)[0] - pose[0]) + c * (xy(o)[1] - pose[1]),
                                              c * (xy(o)[0] - pose[0]) + s * (xy(o)[1] - pose[1]))
        elif q in ("far", "near"):
            sign = 1.0 if q == "far" else -1.0
            key = lambda o: sign * math.hypot(xy(o)[0] - pose[0], xy(o)[1] - pose[1])
        else:
            continue
        ranked = sorted(cands, key=key, reverse=True)
        gap = key(ranked[0]) - key(ranked[1])
        if gap >= (APART_M if q in _COMPASS or q in ("far", "near") else 0.2):  # radians for left/right
            cands = ranked[:1]
    return cands
