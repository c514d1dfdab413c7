"""Exact repairs of one step's word tags before decoding: the relation word the tagger left out, an anchor with
no relation that is really the thing to go to, and position qualifiers ("the east window", "the left-hand door",
"the far wall") that are said of a thing and never are its name.
"""
from __future__ import annotations

from agent.llm.nlu import vocab as V
from agent.llm.qualifiers import QUALIFIER_OF, QUALIFIERS  # noqa: F401  (QUALIFIER_OF: re-exported)

_REL_PHRASES = sorted({p for ps in V.RELATIONS.values() for p in ps}, key=lambda p: -len(p.split()))
_DETS = ("the", "a", "an", "that", "this", "those", "these", "my", "your")
# a qualifier word with a name of its own ("front door", "back door", "side table") stays in that name
_NAMES = frozenset(V.OBJECT_NAMES) | frozenset(V.STRUCTURE)
_SAID_NAMES = _NAMES | frozenset(V.plural(n) for n in _NAMES)  # "side tables" names side tables, as "side table" does


def _anchor_starts(tags: list[str]) -> int | None:
    return next((i for i, t in enumerate(tags) if t in ("B-ANC", "B-AATTR", "I-ANC")), None)


def _relation_before(ws: list[str], tags: list[str], a: int) -> bool:
    """Untagged words right before index `a` (past its determiners) are a relation phrase, after a thing."""
    j = a
    while j > 0 and ws[j - 1] in _DETS and tags[j - 1] == "O":
        j -= 1
    return any(j - len(p.split()) >= 1 and " ".join(ws[j - len(p.split()):j]) == p and
               all(t == "O" for t in tags[j - len(p.split()):j]) for p in _REL_PHRASES)


def relation_words(ws: list[str], tags: list[str], things_only: bool = False) -> list[str]:
    """'the white mug|TGT on|O the black counter|ANC': the untagged relation phrase right before an anchor is
    its relation; an anchor with no relation phrase at all and no thing tagged ("then the door|ANC2") is the
    thing itself (not in a question: `things_only`). Tags with a relation already are returned as they are."""
    if any(t.endswith("-REL") for t in tags):
        return tags
    out = list(tags)
    a = _anchor_starts(out)
    if a is None:  # "the lamp|TGT by|O the armchair|TGT": a second thing after a relation word is its anchor
        starts = [i for i, t in enumerate(out) if t == "B-TGT"]
        k = starts[-1] if len(starts) >= 2 else None
        while k is not None and k > 0 and out[k - 1].endswith("-ATTR"):
            k -= 1
        if k is not None and _relation_before(ws, out, k):
            for i in range(k, len(out)):
                if out[i][2:] in ("TGT", "ATTR"):
                    out[i] = out[i][:2] + ("ANC" if out[i][2:] == "TGT" else "AATTR")
                elif out[i] != "O":
                    break
            a = k
    if a is not None:
        j = a
        while j > 0 and ws[j - 1] in _DETS and out[j - 1] == "O":
            j -= 1
        for p in _REL_PHRASES:
            n = len(p.split())
            if j - n >= 1 and " ".join(ws[j - n:j]) == p and all(t == "O" for t in out[j - n:j]):
                out[j - n] = "B-REL"
                for k in range(j - n + 1, j):
                    out[k] = "I-REL"
                return out
    if things_only or any(t.endswith("-TGT") for t in out):
        return out
    if not any(t.endswith(("-ANC", "-ANC2")) for t in out):
        return out
    # no relation, no thing: the named anchor is what to go to (its attributes its own)
    first = "ANC" if any(t.endswith("-ANC") for t in out) else "ANC2"
    swap = {"ANC": "TGT", "AATTR": "ATTR"} if first == "ANC" else {"ANC2": "TGT", "A2ATTR": "ATTR"}
    return [t[:2] + swap[t[2:]] if t != "O" and t[2:] in swap else t for t in out]


ROOM_HEADS = {r.split()[-1] for r in V.ROOM_TYPES} | {"room", "hall", "area", "wing", "suite", "floor", "space",
                                                      "garden", "balcony", "terrace", "patio", "yard", "loft",
                                                      "landing", "veranda", "conservatory", "annex", "bay"}


def is_room_name(name: str) -> bool:
    """A room's name ends in a room word once its number or letter is set aside ('office c', 'lab 4b',
    'storage room 2', 'room 12'); 'cupboard' or 'entrance' alone name things."""
    ws = [w for w in name.split() if not (w.isdigit() or len(w) == 1 or any(c.isdigit() for c in w))]
    return bool(ws) and ws[-1] in ROOM_HEADS


def room_words(ws: list[str], tags: list[str]) -> list[str]:
    """'the east|ANC wing|ANC' is one name (a room's), and 'go to the east wing' with no word tagged at all
    goes to the room its last words name ("east wing": qualifiers or nouns up to a room word)."""
    out = list(tags)
    for i in range(1, len(ws)):
        if out[i].startswith("B-") and out[i - 1] != "O" and out[i - 1][2:] == out[i][2:] and \
                out[i][2:] in ("TGT", "ANC", "ROOM") and ws[i] in ROOM_HEADS:
            out[i] = "I-" + out[i][2:]
        elif out[i] == "B-ROOM" and out[i - 1] not in ("O", "I-ROOM", "B-ROOM") and ws[i - 1] in ROOM_HEADS and \
                (len(ws[i]) == 1 or any(c.isdigit() for c in ws[i])):
            k = i - 1  # "the desk in office|ANC b|ROOM": the letter's room word is the room's name with it
            while k > 0 and out[k].startswith("I-"):
                k -= 1
            out[k:i + 1] = ["B-ROOM"] + ["I-ROOM"] * (i - k)
    if any(t != "O" for t in out):
        return out
    head = max((i for i, w in enumerate(ws) if w in ROOM_HEADS), default=None)
    if head is None:
        return out
    start = head
    while start > 0 and ws[start - 1] not in _DETS and (ws[start - 1] in QUALIFIERS or
                                                         ws[start - 1] in ("upstairs", "downstairs", "main")):
        start -= 1
    if start == 0 or ws[start - 1] not in _DETS + ("to", "into", "in", "towards"):
        return out
    out[start:head + 1] = ["B-ROOM"] + ["I-ROOM"] * (head - start)
    return out


_NOT_IN = {p: t for t, ps in V.RELATIONS.items() if t != "in" for p in ps}


def thing_tagged_room(ws: list[str], tags: list[str]) -> list[str]:
    """'the couch by the telly|ROOM': a span tagged as a room that names no room, right after an untagged
    relation phrase other than "in" ("by", "next to", "on"), is that relation's anchor (else it was read as
    "in the telly"). Rooms ('by the kitchen' = near it) and "in the cupboard" are left as they are."""
    out = list(tags)
    for i, t in enumerate(tags):
        if t != "B-ROOM":
            continue
        e = i + 1
        while e < len(tags) and tags[e] == "I-ROOM":
            e += 1
        if is_room_name(" ".join(ws[i:e])) or any(w in ROOM_HEADS for w in ws[i:e]):  # "room number five"
            continue
        j = i
        while j > 0 and ws[j - 1] in _DETS and out[j - 1] == "O":
            j -= 1
        if any(j - len(p.split()) >= 1 and " ".join(ws[j - len(p.split()):j]) == p and
               all(x == "O" for x in out[j - len(p.split()):j]) for p in _NOT_IN):
            out[i:e] = ["B-ANC"] + ["I-ANC"] * (e - i - 1)
    return out


_SLOT_ATTR = {"TGT": "ATTR", "ANC": "AATTR", "ANC2": "A2ATTR"}


def hand_words(ws: list[str], tags: list[str]) -> list[str]:
    """'the left - hand door', 'the right hand shelf': 'left-hand' is said of the name after it (its
    attribute), never a superlative, a direction or part of the name."""
    out = list(tags)
    for i in range(len(ws) - 1):  # "eastern|TGT window|TGT": the qualifier is said of the window
        if out[i].startswith("B-") and out[i + 1] == out[i] and out[i][2:] in _SLOT_ATTR and \
                (ws[i] in QUALIFIERS or ws[i] in QUALIFIER_OF):
            out[i] = "B-" + _SLOT_ATTR[out[i][2:]]
    for i in range(len(ws) - 2):
        if ws[i] not in ("left", "right"):
            continue
        j = i + 2 if ws[i + 1] == "-" else i + 1
        if j + 1 >= len(ws) or ws[j] not in ("hand", "side") or out[j + 1] == "O":
            continue
        slot = out[j + 1][2:]
        if slot not in _SLOT_ATTR:
            slot = out[j][2:] if out[j] != "O" and out[j][2:] in _SLOT_ATTR else ""
        if not slot:
            continue
        out[i:j + 1] = ["B-" + _SLOT_ATTR[slot]] + ["I-" + _SLOT_ATTR[slot]] * (j - i)
        out[j + 1] = "B-" + slot
    return out


def qualified(ws: list[str]) -> tuple[list[str], list[str]]:
    """(qualifiers, name words) of a name said with position words before it: 'east window' -> (['east'],
    ['window']); 'left - hand door' -> (['left'], ['door']); a name of the vocabulary ('front door') stays."""
    ws = list(ws)
    if " ".join(ws) in _SAID_NAMES or len(ws) < 2:
        return [], ws
    quals: list[str] = []
    while len(ws) >= 2:
        w = ws[0]
        if len(ws) >= 4 and ws[1] == "-" and ws[2] in ("hand", "side", "most"):  # 'left - hand door'
            quals.append(w)
            ws = ws[3:]
            continue
        if ws[1] == "-" and len(ws) >= 3 and f"{w}-{ws[2]}" in QUALIFIERS:
            quals.append(f"{w}-{ws[2]}")
            ws = ws[3:]
            continue
        if w in QUALIFIERS and " ".join(ws) not in _SAID_NAMES and ws[1] != "-":
            quals.append(w)
            ws = ws[1:]
            continue
        break
    return (quals, ws) if ws else ([], list(quals))
