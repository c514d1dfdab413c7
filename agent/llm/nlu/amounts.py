"""Exact rules for the words the tagger marks as an amount, a unit or a direction.

The model finds the words; what they mean ("two and a half metres" = 2.5 m,
"a quarter turn" = 90 deg) is arithmetic, so it stays a rule.
"""
from __future__ import annotations

import math
import re

_NUM = {"zero": 0, "a": 1, "an": 1, "one": 1, "single": 1, "once": 1, "two": 2, "twice": 2, "three": 3,
        "thrice": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10,
        "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14, "fifteen": 15, "sixteen": 16,
        "seventeen": 17, "eighteen": 18, "nineteen": 19, "twenty": 20, "thirty": 30, "forty": 40,
        "fourty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80, "ninety": 90,
        "hundred": 100, "couple": 2, "few": 3}
_FRACTION = {"half": 0.5, "quarter": 0.25, "third": 1 / 3, "quarters": 0.25}
# unit word -> (DESIGN unit, factor)
UNITS = {"m": ("m", 1.0), "meter": ("m", 1.0), "meters": ("m", 1.0), "metre": ("m", 1.0), "metres": ("m", 1.0),
         "cm": ("m", 0.01), "cms": ("m", 0.01), "centimeter": ("m", 0.01), "centimeters": ("m", 0.01),
         "centimetre": ("m", 0.01), "centimetres": ("m", 0.01), "mm": ("m", 0.001), "millimeters": ("m", 0.001),
         "millimetres": ("m", 0.001), "foot": ("m", 0.3048), "feet": ("m", 0.3048), "ft": ("m", 0.3048),
         "inch": ("m", 0.0254), "inches": ("m", 0.0254), "yard": ("m", 0.9144), "yards": ("m", 0.9144),
         "step": ("m", 0.3), "steps": ("m", 0.3), "deg": ("deg", 1.0), "degree": ("deg", 1.0),
         "degrees": ("deg", 1.0), "°": ("deg", 1.0), "rad": ("deg", 180 / math.pi),
         "radian": ("deg", 180 / math.pi), "radians": ("deg", 180 / math.pi), "turn": ("deg", 360.0),
         "turns": ("deg", 360.0), "rotation": ("deg", 360.0), "rotations": ("deg", 360.0),
         "circle": ("deg", 360.0), "circles": ("deg", 360.0), "revolution": ("deg", 360.0),
         "revolutions": ("deg", 360.0), "spin": ("deg", 360.0), "spins": ("deg", 360.0),
         "times": ("deg", 360.0), "time": ("deg", 360.0)}


_PI = re.compile(r"(?:(half|a half|\d+(?:\.\d+)?|two|three|four) (?:of )?)?pi(?: ?(?:/|over|divided by) ?(\d+))?")


def number_value(text: str) -> float | None:
    """'two and a half' -> 2.5, 'a quarter' -> 0.25, '45' -> 45, 'a hundred and eighty' -> 180; None if none."""
    t = text.lower().replace("-", " ").replace(",", " ").strip()
    m = _PI.fullmatch(t)
    if m:  # "pi", "pi / 2", "pi over 4", "2 pi", "half pi" (radians said as multiples of pi)
        k = 0.5 if m.group(1) == "half" else number_value(m.group(1)) if m.group(1) else 1.0
        return (k or 1.0) * math.pi / (float(m.group(2)) if m.group(2) else 1.0)
    try:
        v = float(t)
        return v if math.isfinite(v) else None
    except ValueError:
        pass
    ws = [w for w in t.split() if w not in ("of", "full", "whole", "complete", "about", "around", "single")]
    frac = 0.0
    if "half" in ws:
        frac += 0.5
    for q in ("quarter", "quarters", "third", "thirds"):
        if q in ws:
            i = ws.index(q)
            prev = ws[i - 1] if i else ""
            mult = _NUM.get(prev, 1) if prev not in ("a", "an", "") else 1
            if prev in _NUM and prev not in ("a", "an"):
                ws.pop(i - 1)
            frac += (0.25 if q.startswith("quarter") else 1 / 3) * mult
    rest = [w for w in ws if w not in ("half", "quarter", "quarters", "third", "thirds", "and")]
    if frac and rest and rest[-1] in ("a", "an"):
        rest.pop()  # "three quarters of a (turn)", "half a (metre)"
    fw = next((i for i, w in enumerate(ws) if w in ("half", "quarter", "quarters", "third", "thirds")), None)
    if frac and len(rest) == 1 and rest[0] in ("a", "an", "one") and fw and ws[fw - 1] == rest[0]:
        rest = []  # "a half", "one quarter": the article is not a count
    cur, seen = 0.0, bool(frac)
    for w in rest:
        if re.fullmatch(r"\d+(\.\d+)?", w):
            cur += float(w)
        elif w == "hundred":
            cur = (cur or 1.0) * 100.0
        elif w in ("a", "an"):
            if len(rest) == 1:
                cur += 1.0
            else:
                continue
        elif w in _NUM:
            cur += _NUM[w]
        else:
            continue
        seen = True
    return cur + frac if seen else None


def amount_value(amount: str, unit: str, kind: str) -> tuple[float | None, str]:
    """(value in deg or m, unit) for an amount and unit the tagger found; value None when unreadable."""
    want = "deg" if kind == "rotate" else "m"
    a = amount.lower().strip()
    u = unit.lower().strip().rstrip(".")
    if kind == "rotate" and not u and a in ("twice", "once", "thrice"):
        u = "times"
    if kind == "rotate" and not u and re.search(r"\btimes?\b", a):
        a, u = re.sub(r"\btimes?\b", "", a).strip(), "times"
    n = number_value(a)
    if n is None:
        return None, want
    if not u:
        return (round(n, 3) if kind != "rotate" or n > 4 else round(n * 360.0, 3)), want
    unit_name, factor = UNITS.get(u, (want, 1.0))
    if unit_name != want:
        return None, want
    return round(n * factor, 3), want


def direction_of(word: str) -> str | None:
    """'left'/'counter-clockwise'/'anticlockwise' -> 'left'; 'right'/'clockwise' -> 'right'."""
    w = word.lower().replace(" ", "").replace("-", "")
    if w in ("counterclockwise", "anticlockwise", "ccw", "left", "port", "leftwards", "lefthand"):
        return "left"
    if w in ("clockwise", "cw", "right", "starboard", "rightwards", "righthand"):
        return "right"
    if "left" in w:
        return "left"
    if "right" in w:
        return "right"
    return None
