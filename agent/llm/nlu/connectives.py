"""Sequence markers end a step: "the mug on the counter, then the fridge", "X near the Y and after that Z",
"X by the Y; next Z", "X followed by Z". Whatever the tagger made of the whole, the words after a marker are
never part of the relation's anchor before it.

Exact bookkeeping, like the enumerated lists: only markers that say "and later" split (then, and then, after
that, afterwards, next, followed by, and after (to), ";"), in the order said. A text that reorders its steps
("but first", "before that") or corrects itself ("no, sorry, ...") is not split here: the model orders those.
"""
from __future__ import annotations

import re

# "next" only where it starts a step ("next the bin", "next, go"), never "next to" / "the next door"
_MARKER = re.compile(
    r"\s*(?:[,;]\s*)?\b(?:and\s+)?(?:then|after\s+that|afterwards|afterward|after\s+this|followed\s+by)\b\s*,?\s*"
    r"|\s*(?:[,;]\s*)?\band\s+after\b(?!\s+(?:that|this)\b)\s*,?\s*"
    r"|\s*(?:[,;]\s*|\band\s+)\bnext\b(?!\s+(?:to|door|room|one|two|left|right|turn|corner|week|time)\b)\s*,?\s*"
    r"|\s*;\s*")
_REORDER = re.compile(r"\b(before|first|beforehand|earlier|previously|prior)\b")
_CORRECTS = re.compile(r"\b(no,? sorry|sorry,? no|no,? wait|no no|i mean|i meant|scratch that|make that|or rather|"
                       r"correction|actually|instead)\b")
_BETWEEN_OPEN = re.compile(r"\bbetween\b(?!.*\band\b)")


def split(text: str) -> list[str] | None:
    """The steps a text's sequence markers separate, in the order said; None when it has no marker or
    reorders or corrects itself (any piece without a word of its own also means no split)."""
    t = re.sub(r"\s+", " ", text.lower()).strip().rstrip(".!?").strip()
    if not t or _REORDER.search(t) or _CORRECTS.search(t):
        return None
    out: list[str] = []
    pos = 0
    for m in _MARKER.finditer(t):
        if m.start() == 0 and not out:
            pos = m.end()  # "then go to the door": a marker opening the text separates nothing
            continue
        piece = t[pos:m.start()].strip(" ,")
        if out and _BETWEEN_OPEN.search(out[-1]):
            return None  # "between the sofa; the table": not a step boundary
        out.append(piece)
        pos = m.end()
    if not out:
        return None
    out.append(t[pos:].strip(" ,"))
    if any(not re.search(r"[a-z0-9]", p) for p in out):
        return None
    return out
