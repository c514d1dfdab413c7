"""Enumerated steps: "Waypoint one: the sofa. Waypoint two: the door", "first the oven, second the sink",
"1) the table 2) the bin": each numbered item is one step, whatever the tagger made of the whole.

Exact bookkeeping, like the route grammar: a list is enumerated only when its markers count up from one
(1, 2, ... or a, b, ... or first, second, ...), so "the second door" or "1.5 metres" never splits.
"""
from __future__ import annotations

import re

_NUM_WORDS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
              "first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6,
              "firstly": 1, "secondly": 2, "thirdly": 3, "fourthly": 4, "fifthly": 5}
_LETTERS = {c: i + 1 for i, c in enumerate("abcdef")}
_LABEL = (r"(?:waypoints?|way points?|stops?|steps?|points?|goals?|destinations?|legs?|stages?|parts?|items?|"
          r"places?|locations?|spots?|targets?|tasks?|errands?|numbers?|no\.?)")
_COUNT = r"(one|two|three|four|five|six|seven|eight|[1-8]|[a-f])"
_ORD = r"(first(?:ly)?|second(?:ly)?|third(?:ly)?|fourth(?:ly)?|fifth(?:ly)?|sixth)"
# "waypoint one:", "stop #2 -", "step b)"; "first stop:", "second destination,"; "1)", "(2)", "3.", "b)"; and
# a bare ordinal opening a clause ("first the oven, second the sink"), never after a determiner
_MARKERS = [
    re.compile(rf"\b{_LABEL}\s*#?\s*{_COUNT}\s*(?:[:.)\-–—,]|$)"),
    re.compile(rf"\b{_ORD}\s+{_LABEL}\s*[:.)\-–—,]?"),
    re.compile(r"(?:^|(?<=[\s,;:.!?]))\(?([1-8]|[a-f])\s*\)|(?:^|(?<=[\s,;:!?]))([1-8])\.(?=\s)"),
    re.compile(rf"(?:^|(?<=[,;:.!?])\s*|(?<=\band\s)|(?<=\bthen\s))\s*{_ORD}\b(?!\s+(?:of|one|time|floor|door|"
               rf"room)\b)\s*[,:\-–—]?"),
]
_LAST = re.compile(r"(?:^|(?<=[,;:.!?])\s*|(?<=\band\s))\s*(and\s+)?(last(?:ly)?|finally|at last)\b\s*[,:\-–—]?")


def _value(m: re.Match) -> int | None:
    g = next((x for x in m.groups() if x), None)
    if g is None:
        return None
    g = g.lower()
    if g.isdigit():
        return int(g)
    return _NUM_WORDS.get(g) or _LETTERS.get(g)


def markers(text: str) -> list[tuple[int, int, int]]:
    """(start, end, number) of the enumeration markers of one family, in order, counting up from 1."""
    t = text.lower()
    best: list[tuple[int, int, int]] = []
    for pat in _MARKERS:
        found = [(m.start(), m.end(), v) for m in pat.finditer(t) if (v := _value(m)) is not None]
        run: list[tuple[int, int, int]] = []
        for s, e, v in found:  # the longest run 1, 2, 3, ... (other numbers are amounts or names)
            if v == len(run) + 1:
                run.append((s, e, v))
        if len(run) >= 2 and len(run) > len(best):
            best = run
    if best:
        last = [m for m in _LAST.finditer(t) if m.start() > best[-1][1]]
        if last:  # "first ..., second ..., and finally ..."
            best.append((last[0].start(), last[0].end(), len(best) + 1))
    return best


def split(text: str) -> list[str] | None:
    """The items of an enumerated request in order (the words before the first marker as a first item when
    they say something), or None when the text enumerates nothing."""
    ms = markers(text)
    if len(ms) < 2:
        return None
    out: list[str] = []
    head = text[:ms[0][0]].strip(" ,;:.-–—")
    if re.search(r"[a-z]{3}", head.lower()):
        out.append(head)
    for k, (_, e, _) in enumerate(ms):
        end = ms[k + 1][0] if k + 1 < len(ms) else len(text)
        piece = text[e:end].strip(" ,;:.-–—!?")
        piece = re.sub(r"^(and|then|and then)\s+", "", piece, flags=re.I).strip(" ,;:.")
        piece = re.sub(r"\s+(and|then|and then)$", "", piece, flags=re.I).strip(" ,;:.")
        if piece:
            out.append(piece)
    return out if len(out) >= 2 else None


def only_labels_say_stop(text: str) -> bool:
    """Every 'stop' of the text is an enumeration label ('stop one:', 'first stop:'), not a halt."""
    t = text.lower()
    stops = [m.start() for m in re.finditer(r"\bstops?\b", t)]
    spans = [(s, e) for s, e, _ in markers(text)]
    return all(any(s <= p < e for s, e in spans) for p in stops)
