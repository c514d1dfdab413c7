"""Noun-phrase parsing: category, attributes, relation with anchor, ordinal (DESIGN §3 target)."""
from __future__ import annotations

import difflib
import re

from agent.llm import lexicon as L
from agent.llm.normalize import singular

_TRAIL = {"anywhere", "here", "there", "now", "again", "located", "is", "are", "at", "please",
          "around", "somewhere", "over", "for", "me", "please", "first", "too", "also",
          "then", "and", ",", "quickly", "slowly", "instead", "area", "thing", "of", "it", "was",
          "go", "stop", "located", "sitting", "standing", "placed", "kept", "thats", "thing"}
_LEAD = {"to", "towards", "toward", "over", "up", "into", "onto", "back", "near", "by", "for",
         "and", "then", "at", "right", "on", "the", "of", "all", "way", "straight", "directly"}
_ROOM_WORDS = {w for r in L.ROOMS for w in r.split()}
_KNOWN = L.CATEGORIES | {c.split()[-1] for c in L.COMPOUND_CATEGORIES} | _ROOM_WORDS | L.ROUTE_NOUNS | \
    {"forward", "backward", "left", "right", "meter", "meters", "turn", "straight", "ahead", "corner"}
_REL_TOKENS = [(p.split(), t) for p, t in L.RELATIONS]


def fuzzy_word(w: str) -> str:
    """Closest known category/room word for an ASR-garbled one ('tabel' -> 'table')."""
    if w in _KNOWN or len(w) < 4 or not w.isalpha():
        return w
    m = difflib.get_close_matches(w, _KNOWN, n=1, cutoff=0.8)
    return m[0] if m else w


def room_of(tokens: list[str]) -> str | None:
    """The room named by the tokens ('the living room' -> 'living room'), or None."""
    raw = [t for t in tokens if t not in _TRAIL]
    while raw and raw[0] in L.DETERMINERS:
        raw = raw[1:]
    named = 1 <= len(raw) <= 4 and all(t.isalnum() for t in raw) and L.is_room(" ".join(raw))
    if named and len(raw) >= 2 and len(raw[-1]) == 1:  # "office a": the letter names the room, not an article
        return " ".join(raw)
    words = [t for t in tokens if t not in L.DETERMINERS and t not in _TRAIL]
    s = " ".join(words)
    for r in L.ROOMS:
        if s == r or s == r + "s":
            return r
    # named or numbered rooms: "the meeting room", "storage room 2", "lounge 1"
    return " ".join(raw) if named else None


def _match_relation(tokens: list[str], i: int) -> tuple[str, int] | None:
    for ptoks, rtype in _REL_TOKENS:
        if tokens[i:i + len(ptoks)] == ptoks:
            return rtype, len(ptoks)
    return None


def _strip(tokens: list[str]) -> list[str]:
    while tokens and tokens[-1] in _TRAIL:
        tokens = tokens[:-1]
    while tokens and tokens[0] in _LEAD:
        tokens = tokens[1:]
    return tokens


def _anchor(tokens: list[str]) -> dict | None:
    room = room_of(tokens)
    if room:
        return {"category": room}
    t = parse_np(tokens, allow_relation=False)
    if not t or not t.get("category"):
        return None
    a = {"category": t["category"]}
    if t["attributes"]:
        a["attributes"] = t["attributes"]
    return a


def parse_np(tokens: list[str], allow_relation: bool = True) -> dict | None:
    """Parse a referring expression into a DESIGN target; None when it names nothing."""
    tokens = _strip([t for t in tokens if t != ","])
    if not tokens:
        return None
    relation = None
    ordinal, ordinal_from = None, None
    # "from the left", "on the right" (no "of") are orderings, not relations
    for side_pat in (r"(from|on|at) (the|your|my) (left|right)( side)?$", r"(from|on) (the )?(left|right)( side)?$"):
        m = re.search(side_pat, " ".join(tokens))
        if m:
            ordinal_from = m.group(3)
            tokens = " ".join(tokens)[: m.start()].split()
            break
    m = re.search(r"(closest|nearest) to (you|me)$", " ".join(tokens))
    if m:
        ordinal_from = "near"
        tokens = " ".join(tokens)[: m.start()].split()
    if allow_relation:
        for i in range(1, len(tokens)):
            rel = _match_relation(tokens, i)
            if rel is None:
                continue
            rtype, k = rel
            rest = tokens[i + k:]
            if not rest:
                continue
            if rtype == "between":
                parts = " ".join(rest).split(" and ")
                anchors = [a for a in (_anchor(p.split()) for p in parts) if a]
                if len(anchors) == 2:
                    relation = {"type": "between", "anchors": anchors}
                    tokens = tokens[:i]
                    break
                continue
            anchor = _anchor(rest)
            if anchor is None:
                continue
            if rtype == "near" and tokens[i] == "at" and anchor["category"] not in _ROOM_WORDS:
                pass
            relation = {"type": "in" if L.is_room(anchor["category"]) and rtype in ("in", "near", "on") else rtype,
                        "anchor": anchor}
            tokens = tokens[:i]
            break
    words = [t for t in _strip(tokens) if t not in L.DETERMINERS]
    attrs: list[str] = []
    cat_words: list[str] = []
    room_mod = None
    for j, w in enumerate(words):
        if w in L.ORDINALS:
            ordinal = L.ORDINALS[w]
        elif w in L.SUPERLATIVES:
            ordinal, ordinal_from = 1, L.SUPERLATIVES[w]
        elif re.fullmatch(r"\d+(st|nd|rd|th)", w):
            ordinal = int(re.match(r"\d+", w).group())
        elif w in L.COLOURS:
            attrs.append(w)
        elif w in L.MATERIALS and (j < len(words) - 1):
            attrs.append(L.MATERIALS[w])
        elif w in L.SIZES:
            attrs.append(L.SIZES[w])
        elif w in ("color", "coloured", "colored", "one", "ones", "thing", "object", "item", "from"):
            if w in ("one", "ones", "thing", "object", "item"):
                cat_words.append("one")
        else:
            cat_words.append(w)
    # "the kitchen table": a room word before the head is the room relation
    joined = " ".join(cat_words)
    is_compound = any(joined.endswith(c) for c in L.COMPOUND_CATEGORIES)
    for r in ([] if is_compound else L.ROOMS):
        if joined.startswith(r + " ") and len(joined) > len(r) + 1:
            room_mod, cat_words = r, joined[len(r) + 1:].split()
            break
    if room_mod and relation is None:
        relation = {"type": "in", "anchor": {"category": room_mod}}
    category = _head(cat_words)
    if category is None and not attrs and ordinal is None and relation is None:
        return None
    t = {"category": category, "attributes": sorted(set(attrs), key=attrs.index), "relation": relation,
         "ordinal": ordinal}
    if ordinal_from:
        if t["ordinal"] is None:
            t["ordinal"] = 1
        if ordinal_from != "left":  # left-to-right is the DESIGN default: not spelt out
            t["ordinal_from"] = ordinal_from
    return t


def _head(words: list[str]) -> str | None:
    words = [w for w in words if w.isalpha() or w in ("tv",)]
    if not words or words[-1] == "one":
        return None
    last = fuzzy_word(singular(words[-1]))
    if len(words) >= 2:
        comp = f"{words[-2]} {last}"
        if comp in L.COMPOUND_CATEGORIES:
            return comp
    return last
