"""Bounds the TEN enforces on every directive, whoever sent it (issue K).

Anyone can publish on ``/llm/directive``, so the TEN does not rely on the LLMNode's own limits: a directive
with a non-finite number, a move longer than ``TenConfig.max_move_m``, a rotation larger than
``max_rotate_deg``, a duration outside (0, ``max_duration_s``], an unknown unit, a goal point that is not a
finite [x, y] inside the map, or a sequence longer than ``max_sequence_steps`` is refused with a reason and
never moves the robot. :func:`directive_violation` returns that reason (``None`` = within bounds).
"""
from __future__ import annotations

import math
from typing import Any, Callable

from ten.config import TenConfig

DURATION_KEYS = ("duration", "timeout", "time_limit")  # seconds, wherever they appear in a directive
MAX_DEPTH = 4  # nested sequences deeper than this are refused
ROTATE_UNITS = {None: 1.0, "deg": 1.0, "rad": 180.0 / math.pi}  # -> degrees
DRIVE_UNITS = {None: 1.0, "m": 1.0, "cm": 0.01}  # -> metres


def _non_finite(x: Any, path: str) -> str | None:
    """The path of the first NaN/inf number anywhere in a JSON value (json.loads accepts NaN, Infinity)."""
    if isinstance(x, float) and not math.isfinite(x):
        return path
    if isinstance(x, dict):
        for k, v in x.items():
            p = _non_finite(v, f"{path}.{k}")
            if p:
                return p
    elif isinstance(x, list):
        for i, v in enumerate(x):
            p = _non_finite(v, f"{path}[{i}]")
            if p:
                return p
    return None


def _number(v: Any) -> float | None:
    """v as a float when it is a real JSON number (not a bool), else None."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    try:
        return float(v)
    except OverflowError:  # an int too large for a float (JSON allows 1e400 written out): beyond any bound
        return math.inf


def _motion_violation(m: Any, cfg: TenConfig) -> str | None:
    if not isinstance(m, dict):
        return None  # from_motion gives the reason ("move directive has no 'motion' object")
    kind, amount, unit = m.get("kind"), m.get("amount"), m.get("unit")
    if amount is None:
        a = None
    else:
        a = _number(amount)
        if a is None:
            return f"motion amount must be a number, got {amount!r}"
        if a < 0:
            return f"motion amount must be positive, got {a:g}"
    if kind == "rotate":
        if unit not in ROTATE_UNITS:
            return f"unknown rotation unit {unit!r}; known: deg, rad"
        deg = (cfg.default_rotate_deg if a is None else a * ROTATE_UNITS[unit])
        if deg > cfg.max_rotate_deg:
            return f"a rotation of {deg:g} degrees is more than my limit of {cfg.max_rotate_deg:g} degrees"
    elif kind in ("forward", "backward"):
        if unit not in DRIVE_UNITS:
            return f"unknown distance unit {unit!r}; known: m, cm"
        dist = cfg.default_drive_m if a is None else a * DRIVE_UNITS[unit]
        if dist > cfg.max_move_m:
            return f"a move of {dist:g} m is more than my limit of {cfg.max_move_m:g} m"
    return None


def _durations(d: dict, cfg: TenConfig) -> str | None:
    for key in DURATION_KEYS:
        for where in (d, d.get("motion") if isinstance(d.get("motion"), dict) else {}):
            if key in where and where[key] is not None:
                v = _number(where[key])
                if v is None or not 0 < v <= cfg.max_duration_s:
                    return f"'{key}' must be a number of seconds in (0, {cfg.max_duration_s:g}], got {where[key]!r}"
    return None


def count_steps(d: Any, depth: int = 0) -> int:
    """Leaf steps of a (possibly nested) sequence directive; raises ValueError when nested too deep."""
    if depth > MAX_DEPTH:
        raise ValueError(f"sequence nested deeper than {MAX_DEPTH} levels")
    if isinstance(d, dict) and d.get("intent") == "sequence":
        steps = d.get("steps") if isinstance(d.get("steps"), list) else []
        return sum(count_steps(s, depth + 1) for s in steps)
    return 1


def directive_violation(d: dict, cfg: TenConfig, outside_map: Callable[[float, float], str | None],
                        depth: int = 0) -> str | None:
    """Why directive ``d`` is out of bounds (a sentence for the user), or None when it may run.

    ``outside_map(x, y)`` gives the reason a point lies outside the map (None inside)."""
    if depth == 0:
        bad = _non_finite(d, "directive")
        if bad:
            return f"{bad} is not a finite number"
        try:
            n = count_steps(d)
        except ValueError as e:
            return str(e)
        if n > cfg.max_sequence_steps:
            return f"a sequence of {n} steps is more than my limit of {cfg.max_sequence_steps}"
    intent = d.get("intent")
    if intent == "sequence":
        steps = d.get("steps")
        if steps is not None and not isinstance(steps, list):
            return f"a sequence needs 'steps': a list of directives, got {steps!r}"[:200]
        for s in steps or []:
            if isinstance(s, dict):
                why = directive_violation(s, cfg, outside_map, depth + 1)
                if why:
                    return why
        return None
    why = _durations(d, cfg)
    if why:
        return why
    if intent == "move":
        return _motion_violation(d.get("motion"), cfg)
    if d.get("target") is not None and not isinstance(d["target"], dict):
        return f"'target' must be an object, got {d['target']!r}"
    tid = d.get("target_id")
    if tid is not None and not (isinstance(tid, str) and 0 < len(tid) <= 200):
        return f"'target_id' must be an object id (a string), got {tid!r}"
    for key in ("target_point", "goal", "point"):
        if key not in d or d[key] is None:
            continue
        p = d[key]
        if isinstance(p, dict):
            p = p.get("pose") or p.get("point")
        xy = [_number(v) for v in p[:2]] if isinstance(p, (list, tuple)) and len(p) >= 2 else None
        if xy is None or None in xy:
            return f"'{key}' must be [x, y] in metres, got {d[key]!r}"
        why = outside_map(xy[0], xy[1])
        if why:
            return why
    return None
