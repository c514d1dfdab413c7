"""Tagged spans -> the DESIGN §3 target of one clause: a name's category (singular, spelling fixed, the
addressee cut off), its attributes, relation and anchors, room, superlative and ordinal.

Split from decode.py (which turns a whole utterance's class and tags into a directive) so reading a name is
one module; exact bookkeeping only: the learned part decided which words are which.
"""
from __future__ import annotations

import difflib
import re
from functools import lru_cache

from agent.llm.checker import NOT_A_NAME  # the one list, shared with every backend
from agent.llm.lexicon import ASR_ALWAYS, ENGLISH_WORDS  # the rules' context-free ASR fixes: 'blew' -> 'blue'
from agent.llm.nlu import vocab as V
from agent.llm.nlu.amounts import direction_of
from agent.llm.nlu.phrase_repair import QUALIFIER_OF, ROOM_HEADS, is_room_name, qualified
from agent.llm.nlu.real_words import is_real_word
from agent.llm.normalize import singular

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
NAMES = set(V.OBJECT_NAMES) | set(V.STRUCTURE)  # the vocabulary's names of things, whole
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
    return bool(ws) and (" ".join(ws) in NAMES or " ".join(ws[:-1] + [singular_noun(ws[-1])]) in NAMES)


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
    if len(ws) == 3 and ws[1] in ("of", "for") and " ".join(ws) not in NAMES:  # "box of tissues" -> "tissue box"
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
    if is_room_name(names[-1].lower()) and names[-1].lower() not in NAMES:
        quals, rest = [], names[-1].lower().split()  # "the east wing" is a room's whole name
    cat = name_of(" ".join(rest))
    if cat is None:
        return None
    quals = [QUALIFIER_OF.get(q, q) for q in quals]
    lead: list[str] = []
    while " " in cat and cat not in NAMES and cat.split()[0] in _ATTR_WORDS and cat.split(" ", 1)[1] in NAMES:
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
    if rel.get("type") == "in" and acat not in NAMES and is_room_name(acat) and not d.get("room"):
        d.pop("relation")  # "the lamp in the east wing": a room's name, said as a place
        d["room"] = room_of(" ".join([*(rel["anchor"].get("attributes") or []), acat]))
    cat = d.get("category")
    if cat and cat != "room" and cat not in NAMES and is_room_name(cat) and not set(d) - {"category", "attributes"}:
        d = {"category": "room", "room": room_of(" ".join([*(d.get("attributes") or []), cat]))}  # "the north wing"
    return d
