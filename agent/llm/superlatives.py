"""Superlatives: which one candidate 'the chair closest to the window', 'the biggest box', 'the leftmost chair' picks."""
from __future__ import annotations

import math

from agent.llm import spatial
from agent.llm.rooms import WALL_WORDS, seg_dist


def _xy(o: dict) -> tuple[float, float]:
    return spatial.xy(o)


def pick(g, cands: list[dict], sup: dict, objects: list[dict], pose) -> tuple[list[dict], str]:
    """([the one], "") or ([], why). ``g``: the Grounder (its anchors, floor plan and left-to-right order);
    closest/farthest to an anchor (walls: the plan's outlines) or to the robot, biggest/smallest by volume,
    tallest/shortest by height, leftmost/rightmost by bearing from the robot."""
    kind, anchor = sup.get("kind"), sup.get("anchor")
    if not cands:
        return [], "there is nothing to choose from"
    if kind in ("closest", "farthest"):
        if isinstance(anchor, dict) and anchor.get("category"):
            acat = str(anchor["category"]).lower()
            rooms = g.plan.match(acat, fuzzy=False).rooms if g.plan and not g.anchors(anchor, objects, cands) else []
            if rooms:  # "the chair closest to the kitchen": distance to the room's outline (0 inside)
                key = lambda c: min(0.0 if r.contains(*_xy(c)) else min(seg_dist(*_xy(c), a, b) for a, b in r.edges())
                                    for r in rooms)
            elif acat in WALL_WORDS:
                walls = g.plan.walls()
                if not walls:
                    return [], "I have no floor plan, so I don't know where the walls are"
                key = lambda c: spatial.wall_distance(c, walls)
            else:
                anchors = g.anchors(anchor, objects, cands)
                if not anchors:
                    return [], f"I don't know where the {anchor['category']} is"
                key = lambda c: min(spatial.gap(c, a) + 0.01 * math.dist(_xy(c), _xy(a)) for a in anchors)
        else:
            key = lambda c: math.hypot(_xy(c)[0] - pose[0], _xy(c)[1] - pose[1])
        return [sorted(cands, key=key, reverse=kind == "farthest")[0]], ""
    if kind in ("biggest", "smallest", "tallest", "shortest"):
        def measure(o):
            s = o.get("size") or [0.3, 0.3, 0.3]
            return float(s[2]) if kind in ("tallest", "shortest") else float(s[0]) * float(s[1]) * float(s[2])
        return [sorted(cands, key=measure, reverse=kind in ("biggest", "tallest"))[0]], ""
    if kind in ("leftmost", "rightmost"):
        return [g._order(cands, "left" if kind == "leftmost" else "right", pose)[0]], ""
    return cands, ""

