"""Intent class + word slots -> DESIGN §3 directive (with issue L's room, question and superlative fields).

Everything here is exact bookkeeping: which span is the target (targets.py reads it), what an amount is,
where the steps of a sequence are. The learned part decided which words are which.
"""
from __future__ import annotations

import difflib
import re
from typing import Callable

from agent.llm import routes
from agent.llm.checker import NOT_A_NAME  # noqa: F401  (re-exported: the one list, shared with every backend)
from agent.llm.nlu import vocab as V
from agent.llm.nlu.amounts import amount_value, direction_of
from agent.llm.nlu.phrase_repair import (hand_words, is_room_name, relation_words, room_words,  # noqa: F401
                                         thing_tagged_room)
from agent.llm.nlu.tags import spans
# is_room_name and a name's readers (name_of, room_of, spelled, ...) are re-exported: callers import them from here
from agent.llm.nlu.targets import (NAMES, VOCATIVES, name_of, relation_type, room_of, singular_noun,  # noqa: F401
                                   spelled, strip_vocatives, target_of)
from agent.llm.normalize import clean

_FIXED_TURNS = [(r"\b(360|full circle|all the way (a)?round|full turn|complete turn|whole turn|three sixty|spin(ning)? "
                 r"(a)?round)\b", 360.0),
                (r"\b(180|around|u ?-? ?turn|about face|other way|turn back|halfway (a)?round|one eighty)\b", 180.0),
                (r"\bturn(ing)? round\b(?!\s+(to|towards|left|right|clockwise|counter|anti))", 180.0),
                (r"\b(90|quarter turn)\b", 90.0)]


_PROPERTY_WORDS = [(set(V.SIZES) | {"big", "small", "large", "tall", "short", "wide", "long", "tiny", "huge"}, "size"),
                   (set(V.MATERIALS), "material"), (set(V.COLOURS), "colour")]


def _asked_property(ws: list[str], tags: list[str]) -> str | None:
    """The property a yes/no question names with a value outside the target ('is the table wood or metal');
    None when no property word is said."""
    free = [w.lower() for w, t in zip(ws, tags) if t == "O"]
    for words, prop in _PROPERTY_WORDS:
        if any(w in words for w in free):
            return prop
    return None


def motion_of(kind: str, ws: list[str], sp: list[tuple[str, str, int]]) -> dict:
    parts = [(s, t) for s, t, _ in sp]
    amt = next((t for s, t in parts if s == "AMT"), None)
    unit = next((t for s, t in parts if s == "UNIT"), "")
    m = {"kind": kind, "direction": None, "amount": None, "unit": "deg" if kind == "rotate" else "m"}
    if kind == "rotate":
        d = next((direction_of(t) for s, t in parts if s == "DIR"), None)
        m["direction"] = d
    if amt is not None:
        m["amount"], _ = amount_value(amt, unit, kind)
    elif kind == "rotate":
        text = " ".join(ws)
        for pat, deg in _FIXED_TURNS:
            if re.search(pat, text):
                m["amount"] = deg
                break
    return m


_GERUNDS = {"you", "u", "ya", "going", "goin", "heading", "headin", "driving", "getting", "moving", "turning", "finding",
            "looking", "searching", "visiting", "doing", "coming", "popping", "i"}


def _leads_with_before(ws: list[str]) -> bool:
    """'before going to the garage' / 'could you, before you head to X' (typed slips too: 'befor u go'); not a
    place 'before the window'."""
    for i, w in enumerate(ws[:-1]):
        if w == "before" or (len(w) >= 5 and w[0] == "b" and difflib.SequenceMatcher(None, w, "before").ratio() >= 0.72):
            nxt = ws[i + 1: i + 3]
            return bool(nxt) and (nxt[0] in _GERUNDS or (len(nxt) > 1 and nxt[1] in _GERUNDS))
    return False


_THEN_AFTER_FIRST = re.compile(r"\b(first|before)\b.*\b(then|after|next)\b")  # "X first, then Y": in order


def step_indices(ws: list[str], tags: list[str]) -> list[list[int]]:
    """The word indices of each step (SEP spans cut, dropped), in the order the steps are to be done:
    a boundary naming an earlier time ("but first", "before that") puts the next step first."""
    out: list[tuple[list[int], str]] = [([], "")]
    for i, (w, t) in enumerate(zip(ws, tags)):
        if t.endswith("-SEP"):
            if t.startswith("B-") and out[-1][0]:
                out.append(([], w))
            elif out[-1][0] or len(out) > 1:
                out[-1] = (out[-1][0], (out[-1][1] + " " + w).strip())
            continue
        out[-1][0].append(i)
    pieces = [(a, sep) for a, sep in out if any(x.isalnum() for i in a for x in ws[i])]
    ordered: list[list[int]] = []
    for a, sep in pieces:
        if ordered and re.search(r"\b(before|first)\b", sep) and not _THEN_AFTER_FIRST.search(sep):
            ordered.insert(len(ordered) - 1, a)
        else:
            ordered.append(a)
    if len(ordered) >= 2 and pieces[0][0] is ordered[0] and \
            _leads_with_before([ws[i] for i in ordered[0]]):
        ordered[0], ordered[1] = ordered[1], ordered[0]  # "before going to the garage, go to the kitchen"
    return ordered


def split_steps(ws: list[str], tags: list[str]) -> list[tuple[list[str], list[str]]]:
    """Cut an utterance at its step boundaries: (words, tags) of each step, in the order to be done."""
    return [([ws[i] for i in idx], [tags[i] for i in idx]) for idx in step_indices(ws, tags)]


def route_plan(ws: list[str]) -> list[str]:
    """The route grammar's plan of hallway directions, read after the rules' cleaning ('strait' -> 'straight')."""
    return routes.complete(routes.plan_fragment(clean(" ".join(ws)).text))


Parser = Callable[[list[list[str]]], list[tuple[str, list[str]]]]  # words of each step -> (class, tags) each


def thing_before_room(ws: list[str], tags: list[str]) -> list[str]:
    """'the door|O in the kitchen|ROOM' with no thing tagged: a known name right before 'in/of the
    <room>' is the thing (the room is where it is), not a room goal."""
    r = next((i for i, t in enumerate(tags) if t == "B-ROOM"), None)
    j = (r or 0) - 1
    while j > 0 and ws[j] in ("the", "a", "an"):
        j -= 1
    if r is None or j < 1 or ws[j] not in ("in", "of", "inside", "at") or tags[j - 1] != "O":
        return tags
    w = ws[j - 1]
    if w not in NAMES and singular_noun(w) not in NAMES:
        return tags
    out = list(tags)
    out[j - 1] = "B-TGT"
    return out


_STOP_TAIL = re.compile(r"\b(?:and|then) (?:stop|halt|wait|stay)(?: there| here)?(?: please)?\s*[.!]*$")  # as rules.py
_HOW_MANY = re.compile(r"^(?:how many|number of|count(?: the)?)$")


def counted_thing(ws: list[str], tags: list[str]) -> list[str]:
    """'how many people|O are in the living room': with no thing tagged, the known name right after 'how many'
    ('number of', 'count the') is what is counted (the grammar of the question, not a guess)."""
    if any(t.endswith("-TGT") for t in tags):
        return tags
    for i in range(len(ws) - 1):
        head = " ".join(ws[max(0, i - 1):i + 1])
        if (_HOW_MANY.match(head) or _HOW_MANY.match(ws[i])) and tags[i + 1] == "O":
            w = ws[i + 1]
            if w in NAMES or singular_noun(w) in NAMES:
                out = list(tags)
                out[i + 1] = "B-TGT"
                return out
    return tags


def decode(ws: list[str], intent: str, tags: list[str], utterance: str, parse: Parser | None = None,
           depth: int = 0) -> dict:
    """A directive for one utterance; `parse([words, ...]) -> [(class, tags), ...]` re-reads the steps of a
    sequence (all of them in one call: one batched forward pass)."""
    sp = spans(ws, tags)
    if intent == "sequence" and parse is not None and depth == 0:
        steps = []
        pieces = [sw for sw, _ in split_steps(ws, tags)]
        for sw, (si, st) in zip(pieces, parse(pieces) if pieces else []):
            if si == "sequence":  # a step cannot be a sequence: read it as its tags say
                si = "navigate" if any(t.endswith("-TGT") for t in st) else "unknown"
            d = decode(sw, si, st, " ".join(sw), parse, depth + 1)
            if d.get("intent") not in ("unknown", "chat"):
                steps.append(d)
        if steps and steps[-1].get("intent") == "stop" and _STOP_TAIL.search(" ".join(ws)) and len(pieces) >= 2:
            steps.pop()  # "..., then stop": the robot stops when done anyway (the labels' and the rules' reading);
            # with nothing else read, the steps were not made out (never a halt read from the tail alone)
        if len(steps) >= 2:
            return {"intent": "sequence", "steps": steps, "utterance": utterance}
        if steps:
            return {**steps[0], "utterance": utterance}
        return {"intent": "unknown", "reason": "I could not make out the steps.", "utterance": utterance}
    d: dict
    if intent in ("navigate", "find", "where", "count", "property", "placement", "exists"):
        tags = relation_words(ws, thing_tagged_room(ws, room_words(ws, hand_words(ws, tags))),
                              things_only=intent not in ("navigate", "find"))
        sp = spans(ws, tags)
    if intent in ("navigate", "find"):
        if not any(x.endswith("-TGT") for x in tags):
            tags = thing_before_room(ws, tags)
            sp = spans(ws, tags)
        t = target_of(sp)
        if t.get("category") is None and "relation" not in t:
            d = {"intent": "unknown", "reason": "I did not catch where to go."}
        else:
            d = {"intent": intent, "target": t}
    elif intent in ("rotate", "forward", "backward"):
        d = {"intent": "move", "motion": motion_of(intent, ws, sp)}
    elif intent == "route":
        d = {"intent": "route", "plan": route_plan(ws)}
    elif intent in ("stop", "describe", "state"):
        d = {"intent": intent}
    elif intent == "capabilities":
        d = {"intent": "chat", "topic": "capabilities", "text": utterance}
    elif intent == "chat":
        d = {"intent": "chat", "text": utterance}
    elif intent in ("where", "count", "property", "placement", "exists"):
        if intent == "count":
            tags = counted_thing(ws, tags)
            sp = spans(ws, tags)
        t = target_of(sp)
        d = {"intent": "locate", "question": intent, "target": t}
        if intent == "property":
            prop = next((tx for s, tx, _ in sp if s == "PROP"), "")
            asked = next((v for k, v in sorted(V.PROPERTIES.items(), key=lambda kv: -len(kv[0]))
                          if k in prop.lower()), None) or _asked_property(ws, tags)
            if asked is None and ws and ws[0].lower() == "which" and t.get("superlative"):
                d["question"] = "where"  # "which chair is nearest the window": that chair, not its colour
            else:
                d["property"] = asked or "colour"
        if intent != "placement" and t.get("category") is None:
            d = {"intent": "unknown", "reason": "I did not catch what you are asking about."}
    elif intent == "unsupported":
        act = next((tx for s, tx, _ in sp if s == "ACT"), "")
        kind = V.UNSUPPORTED.get(act.lower(), None)
        if kind is None:
            text = " ".join(ws)
            kind = next((v for k, v in V.UNSUPPORTED.items() if re.search(rf"\b{k}\b", text)), "other")
        d = {"intent": "unknown", "unsupported": kind}
    elif intent == "non_request":
        d = {"intent": "unknown", "non_request": True}
    else:
        d = {"intent": "unknown"}
    d["utterance"] = utterance
    return d

