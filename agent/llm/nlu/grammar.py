"""Training grammar: random clauses of every intent with their word slots and directive.

Each generator returns a Clause: segments of text with a slot (or None), the
utterance class and the DESIGN §3 directive. Many verb frames per intent,
indirect and polite forms, an open vocabulary (vocab.py); noise.py adds the
disfluencies, typos and wrappers. Labels for numbers come from the decoder's
exact amount rules (amounts_of), so the two can never disagree.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass, field

from agent.llm.nlu import frames as F
from agent.llm.nlu import talk_frames as TF
from agent.llm.nlu import vocab as V
from agent.llm.nlu.amounts import amount_value, direction_of

Seg = tuple[str, "str | None"]


@dataclass
class Clause:
    segs: list[Seg]
    intent: str
    directive: dict = field(default_factory=dict)
    dressed: bool = False  # already said the way a person says it (speaker.py): no second wrapping by noise.py


def pick(rng: random.Random, xs):
    return xs[rng.randrange(len(xs))]


def frame(text: str, fill: dict[str, list[Seg]]) -> list[Seg]:
    """'go over to {T} please' -> segments, with {NAME} replaced by fill[NAME]."""
    out: list[Seg] = []
    for part in re.split(r"(\{[A-Z0-9]+\})", text):
        if not part:
            continue
        if part.startswith("{"):
            out.extend(fill[part[1:-1]])
        elif part.strip():
            out.append((part.strip(), None))
    return out


# ------------------------------------------------------------------ noun phrases
def _attrs(rng: random.Random) -> list[str]:
    r = rng.random()
    n = 0 if r < 0.58 else 1 if r < 0.9 else 2
    pools = [V.COLOURS, V.MATERIALS, V.SIZES, V.OTHER_ATTRS]
    weights = [0.45, 0.25, 0.18, 0.12]
    out: list[str] = []
    for _ in range(n):
        pool = rng.choices(pools, weights)[0]
        a = pick(rng, pool)
        if a not in out:
            out.append(a)
    return out


def _det(rng: random.Random, name: str, indefinite: bool = False) -> str:
    if indefinite:
        return pick(rng, ["a", "a", "any", "some", "an" if name[:1] in "aeiou" else "a"])
    return rng.choices(["the", "", "my", "your", "that", "this", "our", "a"],
                       [0.62, 0.1, 0.07, 0.03, 0.07, 0.05, 0.03, 0.03])[0]


def category_of(name: str, plural: bool) -> str:
    """The label of a name as said: a plural that is also a plurale tantum ("glasses") stays as said."""
    if not plural:
        return name
    from agent.llm.nlu.decode import singular_noun
    head, _, last = V.plural(name).rpartition(" ")
    return f"{head} {singular_noun(last)}".strip()


def object_name(rng: random.Random, structure: bool = False) -> str:
    if structure and rng.random() < 0.35:
        return pick(rng, V.STRUCTURE)
    return pick(rng, V.OBJECT_NAMES)


def room_name(rng: random.Random) -> tuple[str, str]:
    """(as said, normalised) room name: 'Office C' -> 'office c', 'storage room two' -> 'storage room 2'."""
    t = pick(rng, V.ROOM_TYPES)
    r = rng.random()
    if r < 0.55:
        return t, t
    if r < 0.75:
        letter = pick(rng, V.ROOM_SUFFIX_LETTERS)
        return f"{t} {letter}", f"{t} {letter}"
    n = rng.randint(1, 12) if rng.random() < 0.8 else rng.randint(100, 450)
    if n <= 10 and rng.random() < 0.35:
        words = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
        said = words[n]
    else:
        said = str(n)
    if rng.random() < 0.2:
        return f"room {said}", f"room {n}"
    sep = pick(rng, [" ", " ", " number "])
    return f"{t}{sep}{said}", f"{t} {n}"


def simple_np(rng: random.Random, role: str, structure: bool = True, plural: bool = False,
              indefinite: bool = False) -> tuple[list[Seg], dict]:
    """det + attributes + name, tagged as anchor (ANC/ANC2) or target (TGT)."""
    name = object_name(rng, structure)
    attrs = _attrs(rng) if rng.random() < 0.7 else []
    aslot = {"TGT": "ATTR", "ANC": "AATTR", "ANC2": "A2ATTR"}[role]
    said = V.plural(name) if plural else name
    segs: list[Seg] = []
    det = _det(rng, name, indefinite) if not plural else rng.choices(["the", "", "any", "all the"], [0.6, 0.25, 0.1, 0.05])[0]
    if det:
        segs.append((det, None))
    for a in attrs:
        segs.append((a, aslot))
    segs.append((said, role))
    d = {"category": category_of(name, plural)}
    if attrs:
        d["attributes"] = attrs
    return segs, d


def relation_phrase(rng: random.Random, allow_between: bool = True) -> tuple[str, str]:
    types = [t for t in V.RELATIONS if allow_between or t != "between"]
    t = pick(rng, types)
    return t, pick(rng, V.RELATIONS[t])


def relation_segs(rng: random.Random, allow_between: bool = True) -> tuple[list[Seg], dict]:
    """'next to the red door' / 'between the sofa and the lamp' and the relation dict."""
    t, ph = relation_phrase(rng, allow_between)
    segs: list[Seg] = [(ph, "REL")]
    a_segs, a = simple_np(rng, "ANC")
    segs += a_segs
    rel = {"type": t, "anchor": a}
    if t == "between":
        b_segs, b = simple_np(rng, "ANC2")
        segs += [(pick(rng, ["and", "and", "&"]), None)] + b_segs
        rel = {"type": "between", "anchors": [a, b]}
    return segs, rel


def room_segs(rng: random.Random, lead: bool = True) -> tuple[list[Seg], str]:
    said, norm = room_name(rng)
    segs: list[Seg] = []
    if lead:
        segs.append((pick(rng, ["in the", "in the", "in", "inside the", "from the", "of the", "in the", "at the"]), None))
    segs.append((said, "ROOM"))
    return segs, norm


def target_np(rng: random.Random, plural: bool = False, indefinite: bool = False, rich: float = 0.55,
              structure: bool = False, room: bool = True) -> tuple[list[Seg], dict]:
    """A target noun phrase with optional ordinal, superlative, relation and room."""
    name = object_name(rng, structure)
    d: dict = {"category": category_of(name, plural)}
    segs: list[Seg] = []
    pre: list[Seg] = []
    r = rng.random() if rng.random() < rich else 1.0
    ordinal = sup_pre = None
    if r < 0.12 and not plural:
        w = pick(rng, list(V.ORDINALS))
        ordinal = V.ORDINALS[w]
        pre.append((w, "ORD"))
    elif r < 0.22 and not plural:
        w = pick(rng, list(V.SUPERLATIVES))
        sup_pre = V.SUPERLATIVES[w]
        pre.append((w, "SUP"))
    attrs = _attrs(rng)
    det = _det(rng, name, indefinite)
    if ordinal is not None or sup_pre:
        det = "the"
    if plural:
        det = rng.choices(["the", "", "any", "all the", "those"], [0.55, 0.25, 0.1, 0.05, 0.05])[0]
    if det:
        segs.append((det, None))
    segs += pre
    for a in attrs:
        segs.append((a, "ATTR"))
    segs.append((V.plural(name) if plural else name, "TGT"))
    if attrs:
        d["attributes"] = attrs
    if ordinal is not None:
        d["ordinal"] = ordinal
        if rng.random() < 0.5:
            side = pick(rng, ["left", "right"])
            segs += [(pick(rng, ["from the", "from the", "on the", "counting from the"]), None), (side, "ORDF")]
            d["ordinal_from"] = side
    post = rng.random() if rng.random() < rich else 1.0
    if sup_pre and sup_pre in ("closest", "farthest") and rng.random() < 0.5:
        a_segs, a = simple_np(rng, "ANC")
        segs += [(pick(rng, ["to", "to", "from"]), None)] + a_segs
        d["superlative"] = {"kind": sup_pre, "anchor": a}
        post = 1.0  # one anchor per phrase: no relation after an anchored superlative
    elif sup_pre:
        d["superlative"] = {"kind": sup_pre, "anchor": None}
    elif post < 0.12 and not plural:
        w = pick(rng, ["closest", "nearest", "farthest", "furthest"])
        a_segs, a = simple_np(rng, "ANC")
        lead = pick(rng, ["", "", "that is", "which is", "that's"])
        segs += ([(lead, None)] if lead else []) + [(w, "SUP"), (pick(rng, ["to", "to", "from", ""]) or "to", None)] + a_segs
        d["superlative"] = {"kind": V.SUPERLATIVES[w], "anchor": a}
        post = 1.0
    if post < 0.55:
        lead = rng.choices(["", "that is", "which is", "that's", "sitting", "standing", "located"],
                           [0.6, 0.12, 0.08, 0.08, 0.04, 0.04, 0.04])[0]
        r_segs, rel = relation_segs(rng)
        segs += ([(lead, None)] if lead else []) + r_segs
        d["relation"] = rel
    if room and ((0.55 <= post < 0.8) or (post < 0.2 and rng.random() < 0.3)):
        rs, room = room_segs(rng)
        segs += rs
        d["room"] = room
    return segs, d


# ------------------------------------------------------------------ intents

def navigate(rng: random.Random) -> Clause:
    r = rng.random()
    if r < 0.18:
        rs, room = room_segs(rng, lead=False)
        det = [("the", None)] if rng.random() < 0.6 and not rs[0][0].startswith("room") else []
        return Clause(frame(pick(rng, F.ROOM_NAV), {"R": det + rs}), "navigate",
                      {"intent": "navigate", "target": {"category": "room", "room": room}})
    if r < 0.26:
        segs, rel = relation_segs(rng)
        if rel["type"] in ("near", "next_to"):  # a spot by one thing is going to that thing (the labels' rule)
            segs = [(t, {"ANC": "TGT", "AATTR": "ATTR"}.get(k or "")) for t, k in segs]
            return Clause(frame(pick(rng, F.SPOT_NAV), {"REL": segs}), "navigate", {"intent": "navigate", "target": rel["anchor"]})
        return Clause(frame(pick(rng, F.SPOT_NAV), {"REL": segs}), "navigate",
                      {"intent": "navigate", "target": {"category": None, "relation": rel}})
    segs, t = target_np(rng, structure=rng.random() < 0.15)
    return Clause(frame(pick(rng, F.NAV), {"T": segs}), "navigate", {"intent": "navigate", "target": t})


def find(rng: random.Random) -> Clause:
    f = pick(rng, F.FIND)
    segs, t = target_np(rng, indefinite=rng.random() < 0.3, room="{R}" not in f and "{RL}" not in f)
    fill = {"T": segs}
    if "{R}" in f or "{RL}" in f:
        rs, room = room_segs(rng, lead="{RL}" in f)
        if "{R}" in f and rng.random() < 0.6 and not rs[0][0].startswith("room"):
            rs = [("the", None)] + rs
        fill["R"] = fill["RL"] = rs
        t = dict(t, room=room)
        if "{T}" not in f:  # "search the kitchen": a room to search, no object
            return Clause(frame(f, fill), "find", {"intent": "find", "target": {"category": "room", "room": room}})
    return Clause(frame(f, fill), "find", {"intent": "find", "target": t})


def _amount_segs(rng: random.Random, kind: str) -> tuple[list[Seg], float | None, str]:
    """A spoken amount ('two metres', '45°', 'a quarter turn') with the value the rules give it."""
    if kind == "rotate":
        choices = [
            lambda: (str(rng.choice([10, 15, 20, 30, 45, 60, 90, 120, 135, 180, 270, 360, 5, 25, 75])),
                     pick(rng, ["degrees", "degrees", "deg", "°", "degree"])),
            lambda: (pick(rng, ["ninety", "forty five", "thirty", "fifteen", "a hundred and eighty", "sixty",
                                "twenty", "ten", "one hundred twenty", "three hundred sixty", "forty-five"]),
                     pick(rng, ["degrees", "degrees", "deg"])),
            lambda: (pick(rng, ["a quarter", "a half", "half a", "a full", "one full", "a", "two", "three quarters of a"]),
                     pick(rng, ["turn", "turn", "rotation", "circle", "revolution", "spin"])),
            lambda: (pick(rng, ["twice", "two times", "three times", "once", "2 times", "one time"]), ""),
            lambda: (pick(rng, ["1.57", "3.14", "0.5", "1", "2", "pi", "pi/2", "pi over 2", "half pi", "2 pi", "pi/4"]),
                     pick(rng, ["radians", "rad", "radian"])),
        ]
    else:
        choices = [
            lambda: (pick(rng, ["1", "2", "3", "0.5", "1.5", "2.5", "4", "0.3", "0.75", "1.2", "5", "0.25"]),
                     pick(rng, ["meters", "metres", "m", "meter", "metre"])),
            lambda: (pick(rng, ["one", "two", "three", "four", "half a", "a", "one and a half", "two and a half",
                                "a couple of", "a few", "five", "a single"]),
                     pick(rng, ["meters", "metres", "meter", "metre"])),
            lambda: (pick(rng, ["10", "20", "30", "50", "25", "40", "fifty", "thirty", "twenty", "80"]),
                     pick(rng, ["centimeters", "centimetres", "cm", "cms"])),
            lambda: (pick(rng, ["1", "2", "3", "5", "one", "two", "three", "six", "ten", "a"]),
                     pick(rng, ["feet", "foot", "ft", "yards", "yard", "inches", "steps", "step"])),
        ]
    amt, unit = pick(rng, choices)()
    value, u = amount_value(amt, unit, kind)
    segs: list[Seg] = [(amt, "AMT")]
    if unit:
        segs.append((unit, "UNIT"))
    return segs, value, u


def _dir_word(rng: random.Random) -> tuple[str, str]:
    w = rng.choices(["left", "right", "clockwise", "counterclockwise", "anticlockwise", "counter-clockwise"],
                    [0.42, 0.42, 0.05, 0.04, 0.03, 0.04])[0]
    return w, direction_of(w)


def rotate(rng: random.Random) -> Clause:
    if rng.random() < 0.15:
        text, amt, d = pick(rng, F.ROT_FIXED)
        m = {"kind": "rotate", "direction": d, "amount": amt, "unit": "deg"}
        return Clause([(text, None)], "rotate", {"intent": "move", "motion": m})
    f = pick(rng, F.ROTATE)
    dw, d = _dir_word(rng)
    fill: dict[str, list[Seg]] = {"D": [(dw, "DIR")]}
    amount = None
    if "{A}" in f:
        a_segs, amount, _ = _amount_segs(rng, "rotate")
        fill["A"] = a_segs
    has_dir = "{D}" in f
    m = {"kind": "rotate", "direction": d if has_dir else None, "amount": amount, "unit": "deg"}
    if "{D}" in f and dw in ("clockwise", "counterclockwise", "anticlockwise", "counter-clockwise") and "the {D}" in f:
        f = f.replace("the {D}", "{D}").replace("to {D}", "{D}")
    return Clause(frame(f, fill), "rotate", {"intent": "move", "motion": m})


def _linear(rng: random.Random, frames: list[str], kind: str) -> Clause:
    f = pick(rng, frames)
    fill: dict[str, list[Seg]] = {}
    amount = None
    if "{A}" in f:
        if rng.random() < 0.82:
            a_segs, amount, _ = _amount_segs(rng, kind)
            fill["A"] = a_segs
        else:
            fill["A"] = [(pick(rng, F.VAGUE), None)]
    return Clause(frame(f, fill), kind, {"intent": "move", "motion": {"kind": kind, "direction": None,
                                                                        "amount": amount, "unit": "m"}})


def forward(rng: random.Random) -> Clause:
    return _linear(rng, F.FORWARD, "forward")


def backward(rng: random.Random) -> Clause:
    return _linear(rng, F.BACKWARD, "backward")


def fixed(rng: random.Random, phrases: list[str], intent: str, directive: dict) -> Clause:
    return Clause([(pick(rng, phrases), None)], intent, dict(directive))


def stop(rng):
    return fixed(rng, F.STOP, "stop", {"intent": "stop"})


def describe(rng):
    return fixed(rng, F.DESCRIBE, "describe", {"intent": "describe"})


def state(rng):
    return fixed(rng, F.STATE, "state", {"intent": "state"})


def capabilities(rng):
    return fixed(rng, TF.CAPABILITIES, "capabilities", {"intent": "chat", "topic": "capabilities"})


def chat(rng):
    return fixed(rng, TF.CHAT, "chat", {"intent": "chat"})


def unsupported(rng: random.Random) -> Clause:
    if rng.random() < 0.4:
        text, kind = pick(rng, F.UNSUP_FIXED)
        act = next(k for k in sorted(V.UNSUPPORTED, key=len, reverse=True)
                   if V.UNSUPPORTED[k] == kind and re.search(rf"\b{k}\b", text))
        text = re.sub(rf"\b{act}\b", "{ACT}", text, count=1)
        fill: dict[str, list[Seg]] = {"ACT": [(act, "ACT")]}
        if "{X}" in text:
            if rng.random() < 0.5:
                rs, _ = room_segs(rng, lead=False)
                fill["X"] = [("the", None)] + rs
            else:
                fill["X"], _ = simple_np(rng, "TGT")
        return Clause(frame(text, fill), "unsupported", {"intent": "unknown", "unsupported": kind})
    verb = pick(rng, list(V.UNSUPPORTED))
    f = pick(rng, F.UNSUP)
    segs, _ = simple_np(rng, "TGT", structure=False)
    r_segs, _ = relation_segs(rng, allow_between=False)
    a0, _ = simple_np(rng, "ANC")
    f = f.replace("{ACT} up", "{ACT}") if " " in verb else f
    return Clause(frame(f, {"ACT": [(verb, "ACT")], "T": segs, "REL": r_segs, "ANC0": a0}), "unsupported",
                  {"intent": "unknown", "unsupported": V.UNSUPPORTED[verb]})


def _motion_clause(rng: random.Random) -> Clause:
    return pick(rng, [navigate, navigate, rotate, forward, backward, find])(rng)


def non_request(rng: random.Random) -> Clause:
    c = _motion_clause(rng)
    pool = rng.choices([TF.NEG, TF.HYPO, TF.REPORTED], [0.45, 0.3, 0.25])[0]
    kind = {id(TF.NEG): "negation", id(TF.HYPO): "hypothetical", id(TF.REPORTED): "reported"}[id(pool)]
    f = pick(rng, pool)
    if "'" in f or "what does" in f or "explain" in f:
        kind = "question_about" if pool is TF.HYPO else kind
    inner = [(t, s) for t, s in c.segs]
    return Clause(frame(f, {"C": inner}), "non_request", {"intent": "unknown", "non_request": True})
