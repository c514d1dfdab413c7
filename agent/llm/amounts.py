"""Motion bounds in the parser: no directive may carry a non-finite, negative or insane amount.

Two checks, both in the parse path of every backend (agent/llm/backends.py):
- `text_problem`: the utterance states an amount the grammar cannot read faithfully
  (exponents such as 1e20, nan / inf / "forever", scale words such as "a billion",
  negative numbers, thousands separators, digit strings beyond the bounds). The
  grammar would otherwise read only part of the number ("1e20 degrees" -> 20), so
  the request is refused with the reason instead of moving by a different amount.
- `directive_problem`: every motion amount of the final directive (rules or model
  output) is finite, positive and within the parser's hard bounds.
The LLMNode applies its own, tighter per-move limits after this (LlmConfig.max_move_m).
"""
from __future__ import annotations

import math
import re
import unicodedata

_SUFFIX = " I did not move."
_UNBOUNDED = re.compile(r"\b(nan|inf|infinity|infinite|infinitely|forever|endless|endlessly|indefinitely|"
                        r"nonstop|non stop|eternally|for ever|without end|never stop|unlimited|limitless)\b")
_SCALE = re.compile(r"\b(thousands?|millions?|billions?|trillions?|quadrillions?|zillions?|gazillions?|"
                    r"bazillions?|jillions?|googol|googolplex|kilometers?|kilometres?|km|miles?|light ?years?|"
                    r"parsecs?|lightyears?)\b")
_EXP = re.compile(r"(?<![a-z])\d+(?:[.,]\d+)?\s*(?:e|E|\*\s*10\s*\^|x\s*10\s*\^|×\s*10\s*\^|\^)\s*[+-]?\s*\d+")
_NEG = re.compile(r"(?:^|[\s(\[,:=])(?:-|−|–|minus\s+|negative\s+)\s*(?:\d|one|two|three|four|five|six|seven|eight|nine|ten|"
                  r"twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety|hundred|a\s+hundred)\b")
_SEP = re.compile(r"\d{1,3}(?:[,_' ]\d{3})+(?!\d)")
_DIGITS = re.compile(r"\d+(?:\.\d+)?")


def _motion_steps(d: dict) -> list[dict]:
    if not isinstance(d, dict):
        return []
    if d.get("intent") == "move":
        return [d]
    if d.get("intent") == "sequence" and isinstance(d.get("steps"), list):
        return [s for s in d["steps"] if isinstance(s, dict) and s.get("intent") == "move"]
    return []


def text_problem(text: str, d: dict, max_move_m: float, max_rotate_deg: float) -> str | None:
    """A refusal sentence when a move in `d` came from an amount the text cannot state safely."""
    moves = _motion_steps(d)
    if not moves or not isinstance(text, str):
        return None
    s = unicodedata.normalize("NFKC", text).lower()
    m = _UNBOUNDED.search(s)
    if m:
        return f"I only move by a finite amount, and '{m.group(0)}' is not one." + _SUFFIX
    m = _EXP.search(s)
    if m:
        return (f"I can't use '{m.group(0).strip()}' as an amount; say it in plain digits "
                f"(at most {max_move_m:g} m or {max_rotate_deg:g} degrees).") + _SUFFIX
    m = _SCALE.search(s)
    if m:
        return (f"'{m.group(0)}' is far more than I move at once (at most {max_move_m:g} m or "
                f"{max_rotate_deg:g} degrees).") + _SUFFIX
    m = _NEG.search(s)
    if m:
        return ("A negative amount is not something I can move by; say 'back up' or 'turn left' "
                "instead.") + _SUFFIX
    m = _SEP.search(s)
    if m and float(re.sub(r"\D", "", m.group(0))) > min(max_move_m, max_rotate_deg):
        return f"'{m.group(0)}' is far more than I move at once." + _SUFFIX
    for m in _DIGITS.finditer(s):
        try:
            v = float(m.group(0))
        except ValueError:  # unusual digit characters: the grammar cannot read them either
            return f"I can't read '{m.group(0)}' as an amount; say it in plain digits." + _SUFFIX
        if not math.isfinite(v) or v > 1e6:
            return f"'{m.group(0)[:24]}' is far more than I move at once." + _SUFFIX
    return None


def directive_problem(d: dict, max_move_m: float, max_rotate_deg: float) -> str | None:
    """A refusal sentence when a move amount in `d` is not finite, not positive or out of bounds."""
    for st in _motion_steps(d):
        mo = st.get("motion")
        if not isinstance(mo, dict):
            continue
        a = mo.get("amount")
        if a is None:
            continue
        if isinstance(a, bool) or not isinstance(a, (int, float)) or not math.isfinite(a):
            return "That amount is not a number I can move by." + _SUFFIX
        if a <= 0:
            return "I need a positive amount to move by." + _SUFFIX
        if mo.get("unit") == "m" and a > max_move_m:
            return f"{a:g} m is far more than I move at once (at most {max_move_m:g} m)." + _SUFFIX
        if mo.get("unit") == "deg" and a > max_rotate_deg:
            return f"{a:g} degrees is far more than I turn at once (at most {max_rotate_deg:g}, ten turns)." + _SUFFIX
    return None


def bound(d: dict, text: object, max_move_m: float, max_rotate_deg: float) -> dict:
    """The directive, or an `unknown` refusal naming the bad amount."""
    why = directive_problem(d, max_move_m, max_rotate_deg) or \
        (text_problem(text, d, max_move_m, max_rotate_deg) if isinstance(text, str) else None)
    if why is None and isinstance(d, dict) and d.get("intent") == "unknown" and "reason" in d \
            and isinstance(text, str) and re.search(r"\b(turn|rotate|spin|go|drive|move|back|reverse|forward)\b", text.lower()):
        why = text_problem(text, {"intent": "move"}, max_move_m, max_rotate_deg)  # say why, not "did not understand"
    if why is None:
        return d
    return {"intent": "unknown", "utterance": d.get("utterance", text if isinstance(text, str) else ""),
            "refused": why, "bound": True}
