"""Which step of a long errand needs an earlier one: relative motion and steps that point back.

A step that fails does not stop the errand (issue N); the steps that cannot be done without it are
skipped. Relative motion ("turn left", "forward 1 m", directions) starts from where the last motion step
left the robot, so it depends on that step; a step that names its goal by pointing back ("look on it",
"the chair next to it", "go there") depends on the last goal it points at. Absolute goals ("go to the
sofa", "find a cup") stand alone.
"""
from __future__ import annotations

import re

MOTION = ("navigate", "find", "move", "route")
RELATIVE = ("move", "route")
GOALS = ("navigate", "find")
BACK_WORDS = {"it", "them", "there", "that", "this", "its", "one"}  # a target or anchor that points back
_BACK = re.compile(r"(?<!\bis )(?<!\bare )(?<!\bwas )(?<!\bwere )\b(it|them|there)\b"
                   r"(?!\s+(is|are|was|were|'s)\b)")  # not "there is a cup", "is there a cup"
_RELATION = (r"(?:next to|near|nearby|beside|by|behind|under|underneath|below|above|on top of|on|in front of|"
             r"close to|(?:to the )?(?:left|right) of|in|inside|at)")


def refers_back(s: dict) -> bool:
    """Whether a step names its goal by pointing back at an earlier one ('it', 'there')."""
    t = s.get("target") or {}
    anchor = ((t.get("relation") or {}).get("anchor") or {}).get("category")
    if any(isinstance(c, str) and c.strip().lower() in BACK_WORDS for c in (t.get("category"), anchor)):
        return True
    words = " ".join(str(s.get("utterance") or "").lower().split())
    if not words:
        return False
    cat = t.get("category")
    if s.get("intent") not in GOALS or not isinstance(cat, str) or not cat:
        return bool(_BACK.search(words))  # "look on it", "tell me what you see there"
    # a goal of its own, placed by a pointer the parser may have dropped: "the chair next to it"
    pointer = rf"\b{re.escape(cat.lower())}\s+(?:that is |which is )?{_RELATION}\s+(?:it|them|there|that)\b"
    return bool(re.search(pointer, words))


def depends_on(steps: list[dict], i: int) -> int | None:
    """The index of the earlier step that step ``i`` cannot do without, or None."""
    s = steps[i]
    motion = [j for j in range(i) if steps[j].get("intent") in MOTION]
    if s.get("intent") in RELATIVE:
        return motion[-1] if motion else None
    if refers_back(s):
        goals = [j for j in range(i) if steps[j].get("intent") in GOALS]
        return goals[-1] if goals else None
    return None
