"""Exact repairs of a decoded directive's noun phrases, from the words as said (issue L's defect groups):

- an attribute said after the name ("the chair, the white one", "the mug that's red") is the thing's;
- a two-word colour or material ("stainless steel", "light blue") is one attribute;
- a compound name of the vocabulary ("front door", "kitchen counter") said whole stays one name (the labels'
  convention; grounding splits a room word off itself), and an anchor's name is not cut in two by the tagger;
- "search the east wing for X", "look in the greenhouse for X": the room is the search's scope, and a thing
  'in' a room word is in that room (never an object called "greenhouse");
- "a third of a circle" is 120 degrees; "the sofa after the kitchen" goes to the kitchen first.
"""
from __future__ import annotations

import re

from agent.llm.lexicon import is_room
from agent.llm.nlu import vocab as V
from agent.llm.nlu.phrase_repair import is_room_name

_COLOURS = set(V.COLOURS) | {"gray", "grey"}
_MATERIALS = set(V.MATERIALS) | {"steel", "wood", "oak", "metal", "glass", "leather", "plastic", "stone"}
_ATTR_WORDS = _COLOURS | _MATERIALS | set(V.SIZES) | set(V.OTHER_ATTRS)
# words that make one attribute with the colour or material after them ("light blue", "stainless steel")
SHADES = frozenset({"light", "dark", "pale", "bright", "deep", "navy", "sky", "baby", "royal", "forest", "olive",
                    "lime", "hot", "dusty", "pastel", "neon", "off", "jet", "pitch", "midnight", "powder", "sea",
                    "emerald", "charcoal", "slate", "matte", "matt", "glossy", "metallic"})
MATERIAL_KINDS = frozenset({"stainless", "solid", "brushed", "polished", "frosted", "stained", "reclaimed", "faux",
                            "real", "genuine", "painted", "tempered", "cast", "wrought", "sheet", "hard", "dark",
                            "light", "pale", "natural", "bare", "treated", "recycled", "clear"})


def _two_word(a: str, b: str) -> bool:
    return (a in SHADES and b in _COLOURS) or (a in MATERIAL_KINDS and b in _MATERIALS)


def joined(attrs: list[str], text: str) -> list[str]:
    """['stainless', 'steel'] -> ['stainless steel'] when said together: one colour or material, as said."""
    out: list[str] = []
    low = " " + " ".join(text.lower().split()) + " "
    for a in attrs:
        if out and out[-1].endswith("-") and _two_word(out[-1][:-1], a):  # "stainless-steel"
            out[-1] = f"{out[-1][:-1]} {a}"
        elif out and _two_word(out[-1], a) and f" {out[-1]} {a} " in low:
            out[-1] = f"{out[-1]} {a}"
        else:
            out.append(a)
    return out


_ATTR_RE = "(?:" + "|".join(re.escape(w) for w in sorted(_ATTR_WORDS | SHADES | MATERIAL_KINDS, key=lambda w: -len(w)))\
           + ")"
_ATTRS_RE = rf"{_ATTR_RE}(?:(?:,| and|,? ?and)? {_ATTR_RE})*"


def _after_name(cat: str) -> re.Pattern:
    head = re.escape(cat.split()[-1])
    return re.compile(
        rf"\b{head}s?\b\s*(?:,|--|—|–| - |-|\.\.\.)?\s*(?:(?:(?:which|that|who) (?:is|'s|are|was)|that's|thats|"
        rf"which's)(?: made (?:of|from|out of))?|"
        rf"it's|its|it is|the|a|an|the one that's|the one which is|the one that is|one that's|i mean the)"
        rf" ((?:{_ATTRS_RE}))(?: (?:one|ones|coloured|colored))?\b")


def attributes_after(np: dict, text: str) -> dict:
    """'the chair, the white one', 'the mug that's red', 'the table -- the wooden one': the attributes said after
    the name are the thing's too (after those said before it)."""
    cat = np.get("category")
    if not isinstance(cat, str) or not cat or cat == "room":
        return np
    m = _after_name(cat).search(" ".join(text.lower().replace("’", "'").split()))
    if not m:
        return np
    said = [w for w in re.split(r",? and |, | ", m.group(1)) if w]
    have = list(np.get("attributes") or [])
    new = [a for a in joined(said, m.group(1)) if a not in have and not any(a in h.split() for h in have)]
    if not new:
        return np
    return {**np, "attributes": joined(have + new, text) if have else new}


_NAMES = frozenset(V.OBJECT_NAMES) | frozenset(V.STRUCTURE)


def rejoined(np: dict, text: str) -> dict:
    """A compound name of the vocabulary said whole ("the front door", "the kitchen counter") is one name, as the
    labels write it (grounding splits a room word off itself): never a 'front' door or a counter 'in the kitchen'
    when the words were said side by side as the name."""
    cat = np.get("category")
    if not isinstance(cat, str) or not cat or cat == "room":
        return np
    low = " " + " ".join(text.lower().replace("’", "'").split()) + " "
    attrs = list(np.get("attributes") or [])
    if attrs and f"{attrs[-1]} {cat}" in _NAMES and f" {attrs[-1]} {cat} " in low:
        rest = attrs[:-1]
        out = {k: v for k, v in np.items() if k != "attributes"}
        return {**out, "category": f"{attrs[-1]} {cat}", **({"attributes": rest} if rest else {})}
    room = np.get("room")
    if isinstance(room, str) and f"{room} {cat}" in _NAMES and f" {room} {cat} " in low and \
            not re.search(rf"\b(in|inside|of|from) (the |my |our )?{re.escape(room)}\b", low):
        rel = np.get("relation") or {}
        drop_rel = rel.get("type") == "in" and (rel.get("anchor") or {}).get("category") == room
        out = {k: v for k, v in np.items() if k != "room" and not (k == "relation" and drop_rel)}
        return {**out, "category": f"{room} {cat}"}
    return room_compound(np)


_ROOM_FIRST = sorted({r for r in V.ROOM_TYPES if r not in ("toilet", "closet", "hall", "landing", "ward", "den",
                                                            "study", "reception", "garden")}, key=lambda r: -len(r))


def room_compound(np: dict) -> dict:
    """'the kitchen window', 'the bedroom lamp' (no name of the vocabulary): the thing (a window, a lamp) in that
    room, as 'the window in the kitchen' reads; a vocabulary name ('kitchen sink') stays whole."""
    cat = np.get("category")
    if not isinstance(cat, str) or cat in _NAMES or np.get("room") or np.get("relation"):
        return np
    for r in _ROOM_FIRST:
        rest = cat[len(r) + 1:] if cat.startswith(r + " ") else ""
        if rest and rest in _NAMES and not is_room_name(rest):
            return {**np, "category": rest, "room": r}
    return np


# rooms a house or a building has that the room lexicon does not know by kind
EXTRA_ROOMS = frozenset({"greenhouse", "shed", "wing", "annex", "annexe", "atrium", "lounge", "cloakroom", "vestibule",
                         "gallery", "chapel", "warehouse", "workshop", "sauna", "gym", "garage", "porch", "loft",
                         "attic", "cellar", "basement", "pantry", "utility", "laundry", "nursery", "study", "den",
                         "sunroom", "conservatory", "larder", "scullery", "bathroom", "kitchen", "office"})


def room_like(phrase: str) -> bool:
    """A phrase that names a room or part of a building ('east wing', 'greenhouse', 'office c'), not a thing."""
    p = " ".join(w for w in phrase.lower().split() if w not in ("the", "my", "our", "your", "a"))
    if not p:
        return False
    if is_room(p) or is_room_name(p) or p in V.ROOM_TYPES:
        return True
    ws = [w for w in p.split() if not (w.isdigit() or len(w) == 1)]
    return bool(ws) and ws[-1] in EXTRA_ROOMS


_SCOPE = re.compile(r"^(?:(?:please|can you|could you|would you|will you|go and|go|now|ok|okay|hey|robot)[, ]+)*"
                    r"(search|check|look in|look inside|look through|look around|look round|have a look in|"
                    r"have a look around|take a look in|explore|scour|comb|sweep|go through|hunt through|hunt in|"
                    r"scan)\s+(?:the |my |our |your )?([a-z0-9' -]+?)\s+for\s+(.+?)[.!?]*$")


def room_scope(text: str) -> tuple[str, str] | None:
    """('east wing', 'the red box') for 'search the east wing for the red box': the room is where to search
    (None when the place searched is a thing, as in 'check the drawer for my keys')."""
    m = _SCOPE.match(" ".join(text.lower().replace("’", "'").split()))
    if not m or not (room_like(m.group(2)) or m.group(2).strip() in WHOLE):
        return None
    return m.group(2).strip(), m.group(3).strip()


def room_of_in(np: dict) -> dict:
    """A thing 'in' a room word ('the watering can in the greenhouse') is in that room, never inside an object."""
    rel = np.get("relation")
    if not isinstance(rel, dict) or rel.get("type") != "in" or np.get("room"):
        return np
    a = rel.get("anchor") or {}
    cat = a.get("category")
    if not isinstance(cat, str) or set(a) - {"category", "attributes"} or not room_like(cat):
        return np
    room = " ".join([*(a.get("attributes") or []), cat])
    return {**{k: v for k, v in np.items() if k != "relation"}, "room": room}


_ADDRESSED = frozenset({"robot", "nacbot", "bot", "turtlebot", "robbie", "buddy", "mate", "pal", "r2", "tb3"})


def addressed_room(t: dict, text: str) -> dict:
    """'go to the bathroom robot': the robot addressed after a room is no thing in that room; the room is the goal."""
    cat, room = t.get("category"), t.get("room")
    ws = re.findall(r"[a-z0-9]+", text.lower())
    if cat in _ADDRESSED and isinstance(room, str) and room and ws and ws[-1] == cat and \
            not (set(t) - {"category", "room", "relation", "attributes"}) and not t.get("attributes") and \
            ((t.get("relation") or {}).get("anchor") or {}).get("category") in (None, room):
        return {"category": "room", "room": room}
    return t


def repaired(d: dict, text: str) -> dict:
    """A decoded step's target and anchors with the repairs above."""
    t = d.get("target")
    if d.get("intent") not in ("navigate", "find", "locate") or not isinstance(t, dict):
        return d
    t = addressed_room(t, text)
    if t.get("category") == "room":
        return {**d, "target": t}

    def fix(np: dict) -> dict:
        np = rejoined(np, text)
        if np.get("attributes"):
            np = {**np, "attributes": joined(list(np["attributes"]), text)}
        return np
    t = room_of_in(fix(attributes_after(t, text)))
    rel = t.get("relation")
    if isinstance(rel, dict):
        rel = dict(rel)
        if isinstance(rel.get("anchor"), dict):
            rel["anchor"] = fix(rel["anchor"])
        if isinstance(rel.get("anchors"), list):
            rel["anchors"] = [fix(a) if isinstance(a, dict) else a for a in rel["anchors"]]
        t = {**t, "relation": rel}
    return {**d, "target": t}


_FRAC = {"half": 1 / 2, "third": 1 / 3, "quarter": 1 / 4, "fifth": 1 / 5, "sixth": 1 / 6, "eighth": 1 / 8}
_COUNT = {"a": 1, "an": 1, "one": 1, "two": 2, "three": 3, "five": 5, "seven": 7}
_TURN_FRACTION = re.compile(r"\b(?:(a|an|one|two|three|five|seven) )?(half|third|quarter|fifth|sixth|eighth)s?"
                            r" (?:of )?(?:a |one |the )?(?:full |whole |complete )?(turn|circle|rotation|revolution|spin|"
                            r"way (?:a)?round)\b")


def turn_fraction(text: str) -> float | None:
    """Degrees of 'a third of a circle' (120), 'two thirds of a turn' (240), 'a quarter of a rotation' (90)."""
    m = _TURN_FRACTION.search(text.lower())
    if not m:
        return None
    n = _COUNT.get(m.group(1) or "a", 1)
    return round(360.0 * n * _FRAC[m.group(2)], 3)


_AFTER = re.compile(r"^(?P<first>.+?\S)\s*,?\s+after\s+(?!that\b|this\b|which\b|wards\b|all\b|you\b|i\b|we\b)"
                    r"(?:going to |visiting |checking |you've been to |you have been to |stopping at |)(?P<then>the .+)$")


def said_after(text: str) -> bool:
    """'go to the sofa after the kitchen': the step said after 'after' is done first."""
    low = " ".join(text.lower().split())
    if re.search(r"\b(and after|then|first|before|afterwards|after that)\b", low):
        return False
    return bool(_AFTER.match(low))


_VAGUE = re.compile(r"\b(a (?:little|tiny|wee|teeny|teeny tiny) bit|a (?:little|bit|tad|smidge|smidgen|touch|hair|"
                    r"fraction|nudge|jot|skosh)|slightly|a few steps|a (?:single |small )?step|one step|just a bit|"
                    r"a bit more|a little more|some more|marginally|a few inches|a few centimetres|a few centimeters)\b")
_NUMBER = re.compile(r"\d|\b(one|two|three|four|five|six|seven|eight|nine|ten|twenty|thirty|forty|fifty|sixty|"
                     r"ninety|hundred|couple|half|quarter|third|dozen|foot|feet|yard|yards|inches|metre|meter|"
                     r"metres|meters|degrees?)\b")


def vague_amount(text: str) -> str | None:
    """'a bit', 'a smidge', 'a few steps': the amount said with no number (the robot uses its small default and
    says so); None when a number or a unit was said ('a couple of metres', 'about a foot')."""
    low = " ".join(text.lower().replace("’", "'").split())
    m = _VAGUE.search(low)
    if not m:
        return None
    rest = low[:m.start()] + " " + low[m.end():]
    return None if _NUMBER.search(rest) else m.group(1)


def after_as_steps(d: dict, text: str) -> dict:
    """'go to the printer after the fridge' read as a printer 'near' the fridge: the fridge first, then the
    printer (a thing said after 'after' is a step before, never an anchor)."""
    t = d.get("target")
    if d.get("intent") not in ("navigate", "find") or not isinstance(t, dict):
        return d
    rel = t.get("relation") or {}
    anchor, cat = rel.get("anchor"), t.get("category")
    if not isinstance(anchor, dict) or not isinstance(cat, str) or \
            not re.search(rf"\b{re.escape(cat.split()[-1])}s?\s*,?\s+after\b", " ".join(text.lower().split())):
        return d
    then = {k: v for k, v in t.items() if k != "relation"}
    return {"intent": "sequence", "steps": [{"intent": d["intent"], "target": dict(anchor)},
                                            {"intent": d["intent"], "target": then}],
            "utterance": d.get("utterance", text)}


# the whole building is no room to search in ("search the house for my phone": anywhere)
WHOLE = frozenset({"house", "whole house", "flat", "whole flat", "apartment", "building", "whole building", "place",
                   "whole place", "home", "floor", "whole floor", "everywhere", "entire house", "entire building"})
_HALF_MORE = re.compile(r"\b(a|an|one|two|three|four|five|six|seven|eight|nine|ten|\d+) (foot|feet|metres?|meters?|"
                        r"yards?|inch|inches|centimetres?|centimeters?) and a half\b")
_UNIT_M = {"foot": 0.3048, "feet": 0.3048, "yard": 0.9144, "yards": 0.9144, "inch": 0.0254, "inches": 0.0254}
_COUNTS = {"a": 1, "an": 1, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
           "nine": 9, "ten": 10}


def and_a_half(text: str) -> float | None:
    """Metres of 'a foot and a half' (0.457), 'two metres and a half' (2.5); None when not said so."""
    m = _HALF_MORE.search(text.lower())
    if not m:
        return None
    n = float(m.group(1)) if m.group(1).isdigit() else _COUNTS[m.group(1)]
    unit = m.group(2)
    f = _UNIT_M.get(unit, 0.01 if unit.startswith("centi") else 1.0)
    return round((n + 0.5) * f, 4)


_TIMES_ROUND = re.compile(r"\b(?:(twice|two times|2 times)|(thrice|three times|3 times))\b")


def turns_round(text: str, amount: float | None) -> float | None:
    """'spin around twice' is 720 degrees (two whole turns), not one: the count said with a whole turn."""
    low = text.lower()
    m = _TIMES_ROUND.search(low)
    if not m or amount not in (None, 360.0) or not re.search(r"\b(around|round|spin|spins|spinning|circle|circles|"
                                                              r"full turn|whole turn|complete turn|360)\b", low):
        return None
    return 720.0 if m.group(1) else 1080.0
