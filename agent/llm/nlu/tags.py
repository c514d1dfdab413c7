"""The learned parser's label space: intents, word slots (BIO), and the word tokenizer both sides share."""
from __future__ import annotations

import re
import unicodedata

# Utterance-level classes; the decoder maps them onto DESIGN §3 intents.
INTENTS = ("navigate", "find", "rotate", "forward", "backward", "route", "sequence", "stop", "describe",
           "where", "count", "property", "placement", "exists", "state", "capabilities", "unsupported",
           "chat", "non_request")

# Word slots. TGT: the target's name; ATTR: its attributes; REL: a relation phrase; ANC/AATTR: the
# (first) anchor and its attributes; ANC2/A2ATTR: the second anchor of "between"; ORD: an ordinal;
# ORDF: the side an ordinal counts from; ROOM: a room name; SUP: a superlative; DIR: a turn direction;
# AMT/UNIT: a motion amount and its unit; SEP: a step boundary; PROP: the asked property; ACT: an
# action the robot cannot do.
SLOTS = ("TGT", "ATTR", "REL", "ANC", "AATTR", "ANC2", "A2ATTR", "ORD", "ORDF", "ROOM", "SUP", "DIR",
         "AMT", "UNIT", "SEP", "PROP", "ACT")
TAGS = ("O",) + tuple(f"{p}-{s}" for s in SLOTS for p in ("B", "I"))
TAG_ID = {t: i for i, t in enumerate(TAGS)}
INTENT_ID = {t: i for i, t in enumerate(INTENTS)}

_SPLIT = re.compile(r"[a-z0-9]+(?:['’][a-z]+)*(?:\.[0-9]+)?|°|[^\sa-z0-9]")


_JOINED = re.compile(r"(?<=[^\W_])_+(?=[^\W_])")


def words(text: str) -> list[str]:
    """Lower-case words and punctuation marks: the unit the tagger labels ('what's' stays one word)."""
    t = unicodedata.normalize("NFKC", text).lower().replace("’", "'")
    t = _JOINED.sub(" ", t)  # "trash_can" is two words, as the rules and the scenes' names read it
    return _SPLIT.findall(t)


def spans(ws: list[str], tags: list[str]) -> list[tuple[str, str, int]]:
    """(slot, text, first word index) of every B-/I- run, in order."""
    out: list[tuple[str, list[str], int]] = []
    for i, (w, t) in enumerate(zip(ws, tags)):
        if t == "O":
            continue
        p, s = t.split("-", 1)
        if p == "I" and out and out[-1][0] == s and out[-1][2] + len(out[-1][1]) == i:
            out[-1][1].append(w)
        else:
            out.append((s, [w], i))
    return [(s, re.sub(r" ?([-'/]) ?", r"\1", " ".join(w)), i) for s, w, i in out]
