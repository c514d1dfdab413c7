"""Intent class + word slots -> DESIGN §3 directive (with issue L's room, question and superlative fields).

Everything here is exact bookkeeping: which span is the target, what a relation
phrase means, what a number is. The learned part decided which words are which.
"""
from __future__ import annotations

import difflib
import re
from functools import lru_cache
from typing import Callable

from agent.llm import routes
from agent.llm.nlu import vocab as V
from agent.llm.nlu.amounts import amount_value, direction_of
from agent.llm.nlu.phrase_repair import (QUALIFIER_OF, ROOM_HEADS, hand_words, is_room_name, qualified,  # noqa: F401
                                         relation_words, room_words)
from agent.llm.nlu.real_words import is_real_word
from agent.llm.nlu.tags import spans
from agent.llm.normalize import clean, singular

from agent.llm.checker import NOT_A_NAME  # noqa: E402  (the one list, shared with every backend)
from agent.llm.lexicon import ASR_ALWAYS, ENGLISH_WORDS  # noqa: E402  (the rules' context-free ASR fixes: 'blew' -> 'blue')

_REL_PHRASE = {ph: t for t, phs in V.RELATIONS.items() for ph in phs}
_ROOM_NUM = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9,
             "ten": 10, "eleven": 11, "twelve": 12, "zero": 0}


def relation_type(phrase: str) -> str:
    """The DESIGN relation type a phrase names ('to the left of' -> left_of); 'near' when unsure."""
    p = re.sub(r"\s+", " ", phrase.strip().lower())
    if p in _REL_PHRASE:
        return _REL_PHRASE[p]
    for key, t in (("between", "between"), ("left", "left_of"), ("right", "right_of"), ("front", "in_front_of"),
                   ("facing", "in_front_of"), ("opposite", "in_front_of"), ("behind", "behind"), ("back", "behind"),
                   ("beyond", "behind"), ("under", "under"), ("below", "under"), ("beneath", "under"),
                   ("next", "next_to"), ("beside", "next_to"), ("side", "next_to"), ("adjacent", "next_to"),
                   ("top", "on"), ("on", "on"), ("upon", "on"), ("inside", "in"), ("within", "in"), ("in", "in")):
        if re.search(rf"\b{key}\b", p):
            return t
    return "near"


_KNOWN = {w for n in V.OBJECT_NAMES + V.STRUCTURE for w in n.split()}
_SINGULAR_OF = {p: s for s, p in V.IRREGULAR_PLURALS.items() if " " not in s}


def singular_noun(w: str) -> str:
    """'chairs' -> 'chair', 'tvs' -> 'tv', 'shelves' -> 'shelf'; pluralia ('scissors') stay."""
    if w in V.PLURALIA or w in _KNOWN:
        return w
    if w in _SINGULAR_OF:
        return _SINGULAR_OF[w]
    for cut, add in (("ies", "y"), ("ves", "f"), ("ves", "fe"), ("s", ""), ("es", "")):
        if w.endswith(cut) and w[: -len(cut)] + add in _KNOWN:
            return w[: -len(cut)] + add
    return singular(w)


_SPELLING = sorted(_KNOWN | {w for n in V.ROOM_TYPES + V.COLOURS + V.MATERIALS + V.SIZES + V.OTHER_ATTRS
                              for w in n.replace("-", " ").split()})
_SPELLING_SET = set(_SPELLING)
_NAMES = set(V.OBJECT_NAMES) | set(V.STRUCTURE)
_ATTR_WORDS = set(V.COLOURS) | set(V.MATERIALS) | set(V.SIZES)


@lru_cache(maxsize=4096)
def spelled(w: str) -> str:
    """A misspelt name word as the vocabulary spells it ('coffe' -> 'coffee', 'kitchn' -> 'kitchen'); words the
    vocabulary knows, short words, plurals of known words and close calls are kept as said."""
    if w in _SPELLING_SET or w in NOT_A_NAME or w in ENGLISH_WORDS or w in ROOM_HEADS:
        return w
    if w in ASR_ALWAYS:
        return ASR_ALWAYS[w]
    if len(w) < 4 or not w.isalpha() or w in _KNOWN or w in _SINGULAR_OF or singular_noun(w) != w:
        return w
    if is_real_word(w):  # 'writing', 'loading', 'recreation' were meant: never 'waiting', 'landing', 'reception'
        return w
    swaps = {w[:i] + w[i + 1] + w[i] + w[i + 2:] for i in range(len(w) - 1)} & _SPELLING_SET
    if len(swaps) == 1:  # two letters swapped: 'tabel' -> 'table'
        return swaps.pop()
    m = difflib.get_close_matches(w, _SPELLING, n=2, cutoff=0.8)
    return m[0] if len(m) == 1 or (m and difflib.SequenceMatcher(None, w, m[0]).ratio() >= 0.86) else w


# Words that address the listener or soften the request ("go to the sink robot!!!", "the lamp please mate"):
# never part of a name, wherever the tagger puts them (a name of the vocabulary, "robot arm", stays whole).
VOCATIVES = frozenset({"robot", "robots", "bot", "buddy", "mate", "pal", "dude", "friend", "bro", "boss", "sir",
                       "madam", "maam", "please", "pls", "plz", "pleas", "pleeze", "thanks", "thank", "thx", "ty",
                       "cheers", "hey", "ok", "okay", "yeah", "now", "asap", "mister", "little", "my"} |
                      {w for n in V.ROBOT_NAMES for w in n.split() if w not in ("you",)})
_VOC_HEAD_KEEP = frozenset({"little", "my", "now", "mister", "hey", "ok", "okay"})  # only before a vocative


def _named(ws: list[str]) -> bool:
    """The words are a name of the vocabulary, said in the singular or the plural ('robot arms')."""
    return bool(ws) and (" ".join(ws) in _NAMES or " ".join(ws[:-1] + [singular_noun(ws[-1])]) in _NAMES)


def strip_vocatives(ws: list[str]) -> list[str]:
    """A name's words without the addressee, politeness or punctuation runs at either end."""
    ws = [w for w in ws if any(c.isalnum() for c in w)]
    if _named(ws):
        return ws
    cut = False
    while len(ws) > 1 and (ws[-1] in VOCATIVES or (ws[-1] == "you" and ws[-2] in ("thank", "ty"))):
        if ws[-1] in _VOC_HEAD_KEEP and not cut:
            break  # "the chair now" is a vocative run only after "robot", "buddy", ...: "my" alone is kept
        ws, cut = ws[:-1], True
    while len(ws) > 1 and ws[0] in VOCATIVES - _VOC_HEAD_KEEP and not _named(ws):
        ws = ws[1:]
    return ws


def name_of(text: str) -> str | None:
    """A category from a tagged name: singular, lower-case, spelling fixed; None for a verb or function word."""
    ws = [spelled(w) for w in strip_vocatives(text.lower().split()) if w not in ("the", "a", "an")]
    if not ws:
        return None
    ws[-1] = singular_noun(ws[-1])
    if len(ws) == 1 and ws[0] in NOT_A_NAME:
        return None
    if len(ws) == 3 and ws[1] in ("of", "for") and " ".join(ws) not in _NAMES:  # "box of tissues" -> "tissue box"
        return f"{ws[2]} {ws[0]}"
    return " ".join(ws)


def room_of(text: str) -> str:
    """'Storage Room Two' -> 'storage room 2', 'office C' -> 'office c', 'room number 12' -> 'room 12'."""
    ws = [w for w in strip_vocatives(text.lower().split()) if w not in ("the", "number", "no", "#")]
    ws = [str(_ROOM_NUM[w]) if w in _ROOM_NUM else spelled(w) for w in ws]
    return " ".join(ws)


def _np(parts: list[tuple[str, str]], name_slot: str, attr_slot: str) -> dict | None:
    names = [t for s, t in parts if s == name_slot]
    if not names:
        return None
    said = [" ".join(spelled(w) for w in t.lower().split()) for s, t in parts if s == attr_slot]
    quals, rest = qualified(names[-1].lower().split())  # "the east window": a window, said to be east
    if is_room_name(names[-1].lower()) and names[-1].lower() not in _NAMES:
        quals, rest = [], names[-1].lower().split()  # "the east wing" is a room's whole name
    cat = name_of(" ".join(rest))
    if cat is None:
        return None
    quals = [QUALIFIER_OF.get(q, q) for q in quals]
    lead: list[str] = []
    while " " in cat and cat not in _NAMES and cat.split()[0] in _ATTR_WORDS and cat.split(" ", 1)[1] in _NAMES:
        first, cat = cat.split(" ", 1)  # "the blew box" tagged as one name: 'blue' is said of a box
        lead.append(first)
    d: dict = {"category": cat}
    attrs = [QUALIFIER_OF.get(a, a) for a in said if a.strip("-")] + lead + quals
    if attrs:
        d["attributes"] = attrs
    return d


def _two_anchors(parts: list[tuple[str, str]]) -> tuple[dict, dict] | None:
    """'between the red sofa and the table' with both names tagged ANC: each name with the attributes before it."""
    cut = next((i for i, (s, _) in enumerate(parts) if s == "ANC"), None)
    if cut is None or not any(s == "ANC" for s, _ in parts[cut + 1:]):
        return None
    a, b = _np(parts[:cut + 1], "ANC", "AATTR"), _np(parts[cut + 1:], "ANC", "AATTR")
    return (a, b) if a is not None and b is not None else None


def target_of(sp: list[tuple[str, str, int]]) -> dict:
    """The target of one clause's spans (category may be None: a spot by something, or a question)."""
    parts = [(s, t) for s, t, _ in sp]
    tgt = _np(parts, "TGT", "ATTR")
    # attributes said after the name ("the chair that is red") still belong to the target
    d: dict = tgt or {"category": None}
    if tgt is None and any(s == "ATTR" for s, _ in parts):
        d["attributes"] = [t for s, t in parts if s == "ATTR"]
    anc = _np(parts, "ANC", "AATTR")
    anc2 = _np(parts, "ANC2", "A2ATTR")
    rel = next((t for s, t in parts if s == "REL"), None)
    sup = next((t for s, t in parts if s == "SUP"), None)
    if rel is not None and anc is not None:
        rt = relation_type(rel)
        if rt == "between":  # two names tagged as one slot: the first and the last; "the two sofas": one for both
            if anc2 is None:
                anc, anc2 = _two_anchors(parts) or (anc, dict(anc))
            d["relation"] = {"type": "between", "anchors": [anc, anc2]}
        else:
            d["relation"] = {"type": rt, "anchor": anc}
    if sup is not None:
        kind = V.SUPERLATIVES.get(sup.lower(), "closest")
        anchor = anc if (rel is None and anc is not None and kind in ("closest", "farthest")) else None
        d["superlative"] = {"kind": kind, "anchor": anchor}
    ordw = next((t for s, t in parts if s == "ORD"), None)
    if ordw is not None:
        n = V.ORDINALS.get(ordw.lower())
        if n is None:
            m = re.match(r"(\d+)", ordw)
            n = int(m.group(1)) if m else None
        if n is not None:
            d["ordinal"] = n
            side = next((t for s, t in parts if s == "ORDF"), None)
            if side and direction_of(side):
                d["ordinal_from"] = direction_of(side)
    room = next((t for s, t in parts if s == "ROOM"), None)
    if room and not is_room_name(room_of(room)):  # "the cups in the cupboard": a thing, not a room
        thing = name_of(room)
        if thing and d.get("category") is None and "relation" not in d:
            d["category"] = thing
        elif thing and "relation" not in d:
            d["relation"] = {"type": "in", "anchor": {"category": thing}}
    elif room:
        d["room"] = room_of(room)
        if d.get("category") is None and "relation" not in d:
            d["category"] = "room"
    rel = d.get("relation") or {}
    acat = (rel.get("anchor") or {}).get("category") or ""
    if rel.get("type") == "in" and acat not in _NAMES and is_room_name(acat) and not d.get("room"):
        d.pop("relation")  # "the lamp in the east wing": a room's name, said as a place
        d["room"] = room_of(" ".join([*(rel["anchor"].get("attributes") or []), acat]))
    cat = d.get("category")
    if cat and cat != "room" and cat not in _NAMES and is_room_name(cat) and not set(d) - {"category", "attributes"}:
        d = {"category": "room", "room": room_of(" ".join([*(d.get("attributes") or []), cat]))}  # "the north wing"
    return d


_FIXED_TURNS = [(r"\b(360|full circle|all the way (a)?round|full turn|complete turn|whole turn|three sixty|spin(ning)? "
                 r"(a)?round)\b", 360.0),
                (r"\b(180|around|u ?-? ?turn|about face|other way|turn back|halfway (a)?round|one eighty)\b", 180.0),
                (r"\bturn(ing)? round\b(?!\s+(to|towards|left|right|clockwise|counter|anti))", 180.0),
                (r"\b(90|quarter turn)\b", 90.0)]


_PROPERTY_WORDS = [(set(V.SIZES) | {"big", "small", "large", "tall", "short", "wide", "long", "tiny", "huge"}, "size"),
                   (set(V.MATERIALS), "material"), (set(V.COLOURS), "colour")]


def _asked_property(ws: list[str], tags: list[str]) -> str:
    """The property a yes/no question names with a value outside the target ('is the table wood or metal')."""
    free = [w.lower() for w, t in zip(ws, tags) if t == "O"]
    for words, prop in _PROPERTY_WORDS:
        if any(w in words for w in free):
            return prop
    return "colour"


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
    if w not in _NAMES and singular_noun(w) not in _NAMES:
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
            if w in _NAMES or singular_noun(w) in _NAMES:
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
        tags = relation_words(ws, room_words(ws, hand_words(ws, tags)), things_only=intent not in ("navigate", "find"))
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
            d["property"] = next((v for k, v in sorted(V.PROPERTIES.items(), key=lambda kv: -len(kv[0]))
                                  if k in prop.lower()), None) or _asked_property(ws, tags)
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

