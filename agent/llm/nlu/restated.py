"""Self-corrected amounts: "two meters, no, one meter", "turn 90 sorry 45 degrees", "back three metres, i mean
two": the amount said last, after the correction, is the one meant. Amounts stated as arithmetic ("pi over
2 metres", "half of ninety degrees", "2 times 45") are not worked out: the robot asks for a plain number and
does not move (a wrong sum moves it by a wrong amount).

Exact bookkeeping over words, like the amount rules (agent.llm.nlu.amounts): the model found that it is a move.
"""
from __future__ import annotations

import re

from agent.llm.nlu.amounts import UNITS, amount_value, direction_of, number_value

_NUMBER_WORDS = {"zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven",
                 "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen",
                 "twenty", "thirty", "forty", "fourty", "fifty", "sixty", "seventy", "eighty", "ninety",
                 "hundred", "half", "quarter", "quarters", "couple"}
_GLUE = {"and", "a", "an", "of"}
# said to take back what came just before: the last amount after one of these is the one meant
_CORRECTION = re.compile(r"\b(no|nope|sorry|i mean|i meant|actually|make (?:it|that)|wait|or rather|rather|"
                         r"correction|scratch that|let'?s say|better)\b")
_N = r"(?=\d|one|two|three|four|five|six|seven|eight|nine|ten|twenty|thirty|forty|fifty|sixty|ninety|hundred)"
# "half of ninety", "twice 45": sums; "a quarter of a turn", "half of the way round": fractions the rules read
_ARITHMETIC = re.compile(rf"\b((?:pi|over|divided|plus|minus|times|multiplied|squared|percent|double|triple)\b|"
                         rf"half of {_N}|third of {_N}|quarter of {_N}|twice {_N})")  # whole words: 'pivot' is no pi
_NUM_TOKEN = re.compile(r"\d+(?:\.\d+)?$")


def _is_number(w: str) -> bool:
    return bool(_NUM_TOKEN.match(w)) or w in _NUMBER_WORDS or "-" in w and all(p in _NUMBER_WORDS for p in w.split("-"))


def amounts(text: str) -> list[tuple[int, int, str, str]]:
    """(start word, end word, number words, unit word) of every amount said, in order."""
    ws = re.findall(r"[a-z0-9]+(?:[.-][a-z0-9]+)*|°", text.lower())
    out: list[tuple[int, int, str, str]] = []
    i = 0
    while i < len(ws):
        if not _is_number(ws[i]):
            i += 1
            continue
        j = i
        while j + 1 < len(ws) and (_is_number(ws[j + 1]) or (ws[j + 1] in _GLUE and j + 2 < len(ws)
                                                                 and _is_number(ws[j + 2]))):
            j += 1 if _is_number(ws[j + 1]) else 2
        unit = ws[j + 1] if j + 1 < len(ws) and ws[j + 1] in UNITS else ""
        out.append((i, j + (2 if unit else 1), " ".join(ws[i:j + 1]), unit))
        i = j + 1
    return out


def arithmetic(text: str) -> str | None:
    """The words of an amount stated as a sum ('pi over 2'), or None."""
    t = text.lower()
    m = _ARITHMETIC.search(t)
    if m is None or not amounts(t) and m.group(1) != "pi":
        return None
    if m.group(1) == "times" and re.search(r"\b(\d+|one|two|three|four|five|a few|several)\s+times\b(?!\s+\d)", t) \
            and not re.search(r"\btimes\s+(\d|one|two|three|four|five|six|seven|eight|nine|ten|twenty|forty|ninety)", t):
        return None  # "spin three times": a count of turns, not a product
    ws = [w.strip(",.!?") for w in t.split()]
    at = len(t[:m.start()].split())
    part = lambda w: _is_number(w) or w in UNITS or w in _GLUE or bool(_ARITHMETIC.fullmatch(w)) or w == "by"
    lo, hi = at, at + len(m.group(0).split())
    while lo > 0 and part(ws[lo - 1]) and ws[lo - 1] not in UNITS:
        lo -= 1
    while hi < len(ws) and part(ws[hi]):
        hi += 1
    return " ".join(ws[lo:hi])  # 'pi over 2 metres', 'half of ninety degrees'


def corrected(text: str, motion: dict) -> dict | None:
    """The motion with the amount (and direction) said after the last correction; None when nothing was
    taken back. The unit said with the corrected amount wins; without one, the first amount's unit stands."""
    t = text.lower()
    marks = [m for m in _CORRECTION.finditer(t)]
    said = amounts(t)
    if marks and motion.get("kind") == "rotate":  # "turn left, no, right": the side said last
        sides = [(m.start(), direction_of(m.group(0))) for m in re.finditer(r"\b(left|right|clockwise|"
                                                                             r"counter-?clockwise|anti-?clockwise)\b", t)]
        late = [d for at, d in sides if at > marks[-1].start()]
        if late and any(at < marks[-1].start() for at, _ in sides) and late[-1] != motion.get("direction") and \
                len(said) < 2:
            return {**motion, "direction": late[-1]}
    if not marks or len(said) < 2:
        return None
    words_before = len(re.findall(r"[a-z0-9]+(?:[.-][a-z0-9]+)*|°", t[:marks[-1].start()]))
    after = [a for a in said if a[0] >= words_before]
    before = [a for a in said if a[0] < words_before]
    if not after or not before:
        return None
    _, _, num, unit = after[-1]
    kind = str(motion.get("kind") or "forward")
    value, _ = amount_value(num, unit or before[-1][3], kind)
    if value is None or number_value(num) is None:
        return None
    out = {**motion, "amount": value}
    tail = t[marks[-1].end():]
    d = next((direction_of(w) for w in re.findall(r"[a-z-]+", tail) if direction_of(w)), None)
    if kind == "rotate" and d:
        out["direction"] = d
    return out
