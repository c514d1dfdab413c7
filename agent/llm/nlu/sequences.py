"""Training grammar for compound commands: 2-4 steps, leading clauses, reordering ("but first"), tails.

The decoder reads a SEP span that names an earlier time ("but before that") as "the next step goes
first"; these generators produce exactly that, so labels and decoder agree by construction.
"""
from __future__ import annotations

import random

from agent.llm.nlu import talk_frames as TF
from agent.llm.nlu import grammar as G
from agent.llm.nlu.grammar import Clause, Seg, pick

_STEP_GENS = [G.navigate, G.navigate, G.navigate, G.find, G.rotate, G.rotate, G.forward, G.backward, G.describe]
_ELIDED = ["to {T}", "{T}", "over to {T}", "on to {T}", "onwards to {T}", "back to {T}"]
_FIRST = ["first", "first of all", "to start", "to begin with", "start by", "firstly"]


def _lead_step(rng: random.Random) -> Clause:
    """'once you get to the red door' as a navigate step (the lead words carry no slot)."""
    segs, t = G.target_np(rng, rich=0.4)
    return Clause(G.frame(pick(rng, TF.SEQ_LEAD), {"T": segs}), "navigate", {"intent": "navigate", "target": t})


def sequence(rng: random.Random) -> Clause:
    n = rng.choices([2, 3, 4], [0.68, 0.26, 0.06])[0]
    steps = [pick(rng, _STEP_GENS)(rng) for _ in range(n)]
    for i in range(1, n):  # "go to the table, then the sofa, then to the door": the verb said once
        if steps[i].intent == "navigate" and steps[i - 1].intent == "navigate" and rng.random() < 0.35:
            segs, t = G.target_np(rng, rich=0.4)
            steps[i] = Clause(G.frame(pick(rng, _ELIDED), {"T": segs}), "navigate", {"intent": "navigate", "target": t})
    lead = rng.random() < 0.12
    if lead:
        steps[0] = _lead_step(rng)
    order = list(range(n))
    segs: list[Seg] = []
    if not lead and rng.random() < 0.2:
        segs.append((pick(rng, _FIRST), None))
    reorder_at = rng.randrange(1, n) if (not lead and rng.random() < 0.12) else -1
    for i, s in enumerate(steps):
        if i:
            if i == reorder_at:
                sep = pick(rng, TF.SEPS_REORDER)
                order[i - 1], order[i] = order[i], order[i - 1]
            elif lead and i == 1:
                sep = pick(rng, [",", ",", "then", ", then", ", please"])
            else:
                sep = pick(rng, TF.SEPS)
                if i == n - 1 and n >= 3 and rng.random() < 0.4:
                    sep = pick(rng, ["and finally", "finally", "and lastly", "then finally", "and at the end"])
            segs.append((sep, "SEP"))
        segs += s.segs
    if rng.random() < 0.08 and steps[-1].intent == "navigate":
        segs.append((pick(rng, TF.SEQ_TAILS), None))
    return Clause(segs, "sequence", {"intent": "sequence", "steps": [steps[k].directive for k in order]})


_NUMS = ["one", "two", "three", "four"]
_ORDS = ["first", "second", "third", "fourth"]
_LABELS = ["waypoint", "stop", "step", "point", "goal", "destination", "leg", "stage", "place", "spot", "item"]


def _marker(rng: random.Random, style: int, label: str, k: int, n: int) -> str:
    """The k-th (0-based) of n enumeration markers in one style ('waypoint two:', '2)', 'second', ...)."""
    if style == 0:
        return f"{label} {pick(rng, [_NUMS[k], str(k + 1)])}{pick(rng, [':', ':', ' -', ',', '.'])}"
    if style == 1:
        return f"{label} {'abcd'[k]}:"
    if style == 2:
        return f"{_ORDS[k]} {label}:"
    if style == 3:
        return label.format(n=k + 1, a="abcd"[k])
    if k == n - 1 and n >= 3 and rng.random() < 0.5:
        return pick(rng, ["finally", "lastly", "and finally", "and last"])
    return pick(rng, [_ORDS[k], _ORDS[k] + "ly", _ORDS[k] + ","])


def enumerated(rng: random.Random) -> Clause:
    """'Waypoint one: the sofa. Waypoint two: the red door', 'first the oven, second the sink', '1) ... 2) ...':
    every marker (the first one too) is a step boundary; an item with no verb is a place to go."""
    n = rng.choices([2, 3, 4], [0.55, 0.35, 0.1])[0]
    style = rng.choices(range(5), [0.3, 0.08, 0.14, 0.2, 0.28])[0]
    label = pick(rng, _LABELS) if style != 3 else pick(rng, ["{n})", "({n})", "{n}.", "{a})", "{n} -"])
    join = pick(rng, [". ", ", ", "; ", " ", ". ", " then "])
    segs: list[Seg] = []
    steps: list[Clause] = []
    for k in range(n):
        if rng.random() < 0.6:
            t_segs, t = G.target_np(rng, rich=0.45)
            lead = pick(rng, ["", "", "", "to", "go to", "over to"])
            step = Clause(([(lead, None)] if lead else []) + t_segs, "navigate", {"intent": "navigate", "target": t})
        else:
            step = pick(rng, _STEP_GENS)(rng)
        if k and join.strip():
            segs.append((join.strip(), None))
        segs.append((_marker(rng, style, label, k, n), "SEP"))
        segs += step.segs
        steps.append(step)
    # dressed: no polite lead-in before the first marker (it would read as a step of its own)
    return Clause(segs, "sequence", {"intent": "sequence", "steps": [c.directive for c in steps]}, dressed=True)


_LIST_LEADS = ["", "", "", "", "waypoints:", "route:", "stops:", "the plan:", "places:", "your list:", "go:", "visit:",
               "itinerary:", "in this order:", "okay,", "right,", "please,", "go to", "visit", "check", "do", "then"]
_LIST_TAILS = ["", "", "", "", "please", "in that order", "go", "thanks", "and stop", "and that's it",
               "one after the other", "ok?", "quick", "now"]
_LIST_ORDER = [("first", "second", "third", "fourth"), ("first", "next", "then", "last"),
               ("first", "then", "after that", "finally"), ("one", "two", "three", "four")]


def bare_list(rng: random.Random) -> Clause:
    """Goals listed without a verb ('grey cart, yellow stool, blue stool', 'sofa. lamp. window.', 'lamp first,
    couch second', 'waypoints: door, desk, window'): each item is a place to go; the separators are the
    step boundaries (an order word after an item is none)."""
    n = rng.choices([2, 3, 4], [0.45, 0.4, 0.15])[0]
    style = rng.choices(["comma", "period", "and", "then", "ordered", "order_first"], [0.3, 0.18, 0.14, 0.14, 0.12, 0.12])[0]
    lead = pick(rng, _LIST_LEADS) if style not in ("ordered", "order_first") else ""
    segs: list[Seg] = [(lead, None)] if lead else []
    steps = []
    words = pick(rng, _LIST_ORDER)
    for k in range(n):
        if rng.random() < 0.15:
            rs, room = G.room_segs(rng, lead=False)
            det = [("the", None)] if rng.random() < 0.5 and not rs[0][0].startswith("room") else []
            item, t = det + rs, {"category": "room", "room": room}
        else:
            det_rich = rng.random()
            item, t = G.target_np(rng, rich=0.25 if det_rich < 0.7 else 0.5, room=rng.random() < 0.3)
            if rng.random() < 0.45 and item and item[0][1] is None and item[0][0] in ("the", "my", "that", "this", "our", "your", "a"):
                item = item[1:]  # telegraphic: no article
        if k:
            if style == "comma":
                sep = "," if k < n - 1 or rng.random() < 0.5 else pick(rng, [", and", "and", ", then"])
            elif style == "period":
                sep = pick(rng, [".", ".", "!", ";"])
            elif style == "and":
                sep = pick(rng, ["and", "and then", "&", "plus", "and also"])
            elif style == "then":
                sep = pick(rng, ["then", ", then", "then the", "after that", "and then", "next", "->", "then to"])
            else:
                sep = pick(rng, [",", ".", ", then", ";", "and"])
            if sep.endswith(" the") or sep.endswith(" to"):  # "then the sofa": the article after the boundary
                head, _, tail = sep.rpartition(" ")
                segs += [(head, "SEP"), (tail, None)]
            else:
                segs.append((sep, "SEP"))
        if style == "order_first":  # "first the bathroom, then the bedroom"
            if k:
                segs.append((pick(rng, [words[min(k, 3)], "then"]), None))
            else:
                segs.append((words[0], None))
        segs += item
        if style == "ordered":  # "lamp first, couch second"
            segs.append((words[k], None))
        steps.append({"intent": "navigate", "target": t})
    tail = pick(rng, _LIST_TAILS)
    if tail:
        segs.append((pick(rng, [",", ".", "", "-"]) or ",", None))
        segs.append((tail, None))
    if style == "period" and rng.random() < 0.6:
        segs.append((".", None))
    return Clause(segs, "sequence", {"intent": "sequence", "steps": steps}, dressed=True)
