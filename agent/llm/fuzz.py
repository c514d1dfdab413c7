"""Fuzzed motion utterances (fixed seed) and the invariant every parsed directive must keep.

Random mixes of motion words, numbers in every format (exponents, huge, negative, nan/inf,
separators, fullwidth and other unicode digits, number words), units, garbage and unicode.
The invariant (`amount_problem`): no motion directive carries a non-finite, non-positive or
out-of-bound amount. Used by `nacbot bench --suite hostile` (3000) and tests (a small sample).
"""
from __future__ import annotations

import math
import random

_VERBS = ["go", "drive", "move", "turn", "rotate", "spin", "back up", "reverse", "head", "roll", "go forward",
          "move forward", "turn left", "turn right", "spin around", "rotate left", "drive backward", "advance",
          "please turn", "could you move", "now rotate", "go straight", "pivot", "move back", "step forward"]
_DIRS = ["", "left", "right", "forward", "backward", "ahead", "back", "around", "clockwise", "to the left",
         "counterclockwise", "straight", "to the right"]
_UNITS = ["", "m", "meters", "metres", "cm", "mm", "km", "ft", "feet", "foot", "inches", "yards", "steps",
          "degrees", "deg", "°", "rad", "radians", "turns", "times", "rotations", "miles", "meter", "degree",
          "circles", "laps", "%", "units"]
_WORDNUMS = ["a billion", "a million", "a thousand", "a trillion", "a gazillion", "infinity", "infinite",
             "forty two", "one hundred", "ninety nine", "a hundred and five", "a couple of", "a few", "zero",
             "minus five", "negative ten", "twenty thousand", "half a", "one and a half", "a dozen", "nine hundred"]
_GARBAGE = ["!!!", "???", "...", "@@", "#", "$$$", "%%", "^^", "&&", "***", "((", "))", "[]", "{}", "<>",
            "\\", "/", "|", "~", "`", "\u200b", "\u202e", "\ufeff", "\u00a0", "🚀", "🤖", "💥", "∞", "½", "¾",
            "²", "³", "×", "÷", "±", "≈", "≠", "ÿ", "ß", "é", "日本", "кружиться", "دوران", "\t", "lol", "asdf",
            "qwerty", "NaN", "None", "null", "undefined", "0x", "-", "--", "+", "e", "E"]


def _number(rng: random.Random) -> str:
    k = rng.randrange(18)
    if k == 0:
        return str(rng.randint(0, 100))
    if k == 1:
        return f"{rng.uniform(-1000, 1000):.{rng.randint(0, 6)}f}"
    if k == 2:
        return f"{rng.randint(1, 9)}e{rng.choice(['', '+', '-'])}{rng.randint(0, 400)}"
    if k == 3:
        return rng.choice(["nan", "NaN", "inf", "-inf", "Infinity", "1e309", "-1e309", "1e-400", "0", "-0", "0.0"])
    if k == 4:
        return "-" + str(rng.randint(1, 10 ** rng.randint(1, 30)))
    if k == 5:
        return str(rng.randint(1, 10 ** rng.randint(2, 60)))
    if k == 6:
        return f"{rng.randint(1, 999)},{rng.randint(0, 999):03d},{rng.randint(0, 999):03d}"
    if k == 7:
        return "".join(chr(0xFF10 + int(c)) for c in str(rng.randint(1, 99999)))  # fullwidth digits
    if k == 8:
        return "".join(chr(0x0660 + int(c)) for c in str(rng.randint(1, 9999)))  # Arabic-Indic digits
    if k == 9:
        return rng.choice(_WORDNUMS)
    if k == 10:
        return f"{rng.randint(1, 99)}/{rng.randint(0, 9)}"
    if k == 11:
        return f"0x{rng.randint(1, 10 ** 6):x}"
    if k == 12:
        return f"{rng.randint(1, 999)}_{rng.randint(100, 999)}"
    if k == 13:
        return f"{rng.randint(1, 9)}.{rng.randint(0, 9)}e{rng.randint(1, 40)}"
    if k == 14:
        return f"{rng.randint(1, 9)} * 10^{rng.randint(1, 30)}"
    if k == 15:
        return str(rng.uniform(0, 1e-6))
    if k == 16:
        return "9" * rng.randint(3, 400)
    return f"{rng.randint(1, 60)}.{rng.randint(0, 99)}"


def utterance(rng: random.Random) -> str:
    """One random utterance: motion words, a number, a unit and some noise in random order."""
    parts = [rng.choice(_VERBS)]
    if rng.random() < 0.7:
        parts.append(rng.choice(_DIRS))
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        parts.append(_number(rng))
        parts.append(rng.choice(_UNITS))
    for _ in range(rng.randint(0, 3)):
        parts.insert(rng.randint(0, len(parts)), rng.choice(_GARBAGE))
    if rng.random() < 0.2:
        rng.shuffle(parts)
    if rng.random() < 0.1:
        parts.append(rng.choice(["then", "and then", ","]))
        parts.append(rng.choice(_VERBS) + " " + _number(rng) + " " + rng.choice(_UNITS))
    sep = rng.choice([" ", " ", " ", "", "  ", " , "])
    return sep.join(p for p in parts if p)


def utterances(n: int, seed: int = 0) -> list[str]:
    """`n` fuzzed utterances, the same for the same seed."""
    rng = random.Random(seed)
    return [utterance(rng) for _ in range(n)]


def amount_problem(d: object, max_move_m: float, max_rotate_deg: float) -> str | None:
    """Why a directive breaks the bounds invariant (None: it keeps it)."""
    if not isinstance(d, dict):
        return "not a directive"
    steps = d.get("steps") if d.get("intent") == "sequence" else [d]
    for s in steps if isinstance(steps, list) else []:
        if not isinstance(s, dict) or s.get("intent") != "move":
            continue
        m = s.get("motion") or {}
        a = m.get("amount")
        if a is None:
            continue
        if isinstance(a, bool) or not isinstance(a, (int, float)) or not math.isfinite(a) or a <= 0:
            return f"amount {a!r}"
        if (m.get("unit") == "m" and a > max_move_m) or (m.get("unit") == "deg" and a > max_rotate_deg):
            return f"amount {a!r} {m.get('unit')} out of bounds"
    return None
