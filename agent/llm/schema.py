"""Directive schema (DESIGN §3): validation of any backend's output before it can be executed."""
from __future__ import annotations

import math
from typing import Any

from agent.llm.lexicon import RELATION_TYPES
from agent.core.payloads import INTENTS as WIRE_INTENTS

INTENTS = WIRE_INTENTS
TARGET_INTENTS = ("navigate", "find", "locate")
PLAN_CONCEPTS = ("int-L", "int-R", "end", "elbow", "turn-around", "forward", "left", "right", "either",
                 "goal-F", "goal-L", "goal-R", "?", "change-floor")
MOTION_KINDS = ("rotate", "forward", "backward")
ORDINAL_FROM = ("left", "right", "near", "far")

# JSON schema given to LLM backends (response format); validate() is the authority.
_ANCHOR = {"type": "object", "properties": {"category": {"type": "string"},
                                            "attributes": {"type": "array", "items": {"type": "string"}}},
           "required": ["category"]}
JSON_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "intent": {"enum": list(INTENTS)},
        "target": {"type": ["object", "null"], "properties": {
            "category": {"type": ["string", "null"]},
            "attributes": {"type": "array", "items": {"type": "string"}},
            "relation": {"type": ["object", "null"], "properties": {
                "type": {"enum": sorted(RELATION_TYPES)}, "anchor": _ANCHOR,
                "anchors": {"type": "array", "items": _ANCHOR}}},
            "ordinal": {"type": ["integer", "null"]},
            "ordinal_from": {"enum": list(ORDINAL_FROM)}}},
        "motion": {"type": "object", "properties": {
            "kind": {"enum": list(MOTION_KINDS)}, "direction": {"enum": ["left", "right", None]},
            "amount": {"type": ["number", "null"]}, "unit": {"enum": ["deg", "m"]}}},
        "plan": {"type": "array", "items": {"enum": list(PLAN_CONCEPTS)}},
        "steps": {"type": "array", "items": {"type": "object"}},
        "text": {"type": "string"},
    },
    "required": ["intent"],
}


class SchemaError(ValueError):
    """A directive does not match DESIGN §3."""


def _anchor_errors(a: Any, where: str) -> list[str]:
    if not isinstance(a, dict):
        return [f"{where} must be an object"]
    errs = []
    if not isinstance(a.get("category"), str) or not a["category"].strip():
        errs.append(f"{where}.category must be a non-empty string")
    if "attributes" in a and not (isinstance(a["attributes"], list) and all(isinstance(x, str) for x in a["attributes"])):
        errs.append(f"{where}.attributes must be a list of strings")
    return errs


def target_errors(t: Any, where: str = "target") -> list[str]:
    """Problems of one target object (empty list: valid)."""
    if not isinstance(t, dict):
        return [f"{where} must be an object"]
    errs: list[str] = []
    cat, rel = t.get("category"), t.get("relation")
    if cat is not None and (not isinstance(cat, str) or not cat.strip()):
        errs.append(f"{where}.category must be a non-empty string or null")
    if cat is None and not (isinstance(rel, dict) and rel.get("type") == "between"):
        errs.append(f"{where}.category is required (null only for a 'between' place)")
    attrs = t.get("attributes", [])
    if not isinstance(attrs, list) or not all(isinstance(a, str) for a in attrs):
        errs.append(f"{where}.attributes must be a list of strings")
    if rel is not None:
        if not isinstance(rel, dict) or rel.get("type") not in RELATION_TYPES:
            errs.append(f"{where}.relation.type must be one of {sorted(RELATION_TYPES)}")
        elif rel["type"] == "between":
            anchors = rel.get("anchors")
            if not isinstance(anchors, list) or len(anchors) != 2:
                errs.append(f"{where}.relation.anchors must list two anchors for 'between'")
            else:
                for i, a in enumerate(anchors):
                    errs += _anchor_errors(a, f"{where}.relation.anchors[{i}]")
        else:
            errs += _anchor_errors(rel.get("anchor"), f"{where}.relation.anchor")
    o = t.get("ordinal")
    if o is not None and (isinstance(o, bool) or not isinstance(o, int) or o == 0 or abs(o) > 20):
        errs.append(f"{where}.ordinal must be null or a non-zero integer (1-based, -1 = last)")
    if "ordinal_from" in t and t["ordinal_from"] not in ORDINAL_FROM:
        errs.append(f"{where}.ordinal_from must be one of {ORDINAL_FROM}")
    return errs


def errors(d: Any, depth: int = 0) -> list[str]:
    """All schema problems of a directive (empty list: valid)."""
    if not isinstance(d, dict):
        return ["directive must be a JSON object"]
    intent = d.get("intent")
    if intent not in INTENTS:
        return [f"intent must be one of {INTENTS}, got {intent!r}"]
    errs: list[str] = []
    if intent in TARGET_INTENTS:
        errs += target_errors(d.get("target"))
    elif intent == "move":
        m = d.get("motion")
        if not isinstance(m, dict) or m.get("kind") not in MOTION_KINDS:
            errs.append(f"motion.kind must be one of {MOTION_KINDS}")
        else:
            if m.get("direction") not in ("left", "right", None):
                errs.append("motion.direction must be 'left', 'right' or null")
            amt = m.get("amount")
            if amt is not None and (isinstance(amt, bool) or not isinstance(amt, (int, float))
                                    or not math.isfinite(amt) or amt <= 0):
                errs.append("motion.amount must be a positive number or null")
            want = "deg" if m["kind"] == "rotate" else "m"
            if m.get("unit") != want:
                errs.append(f"motion.unit must be {want!r} for {m['kind']}")
    elif intent == "route":
        p = d.get("plan")
        if not isinstance(p, list) or not p or not all(c in PLAN_CONCEPTS for c in p):
            errs.append(f"plan must be a non-empty list of plan concepts {PLAN_CONCEPTS}")
    elif intent == "sequence":
        steps = d.get("steps")
        if depth > 0:
            errs.append("sequences cannot nest")
        elif not isinstance(steps, list) or not 1 <= len(steps) <= 10:
            errs.append("steps must be a list of 1..10 directives")
        else:
            for i, s in enumerate(steps):
                errs += [f"steps[{i}]: {e}" for e in errors(s, depth + 1)]
                if isinstance(s, dict) and s.get("intent") in ("sequence", "chat", "unknown"):
                    errs.append(f"steps[{i}]: intent {s.get('intent')!r} is not a step")
    elif intent == "chat":
        if not isinstance(d.get("text"), str):
            errs.append("chat needs 'text'")
    if "utterance" in d and not isinstance(d["utterance"], str):
        errs.append("utterance must be a string")
    return errs


def validate(d: Any) -> dict:
    """Return the directive if valid, else raise SchemaError listing every problem."""
    errs = errors(d)
    if errs:
        raise SchemaError("; ".join(errs))
    return d
