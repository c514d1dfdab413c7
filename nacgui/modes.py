"""Page-side policy: Navigation vs Conversation mode, and which backends replies must name."""
from __future__ import annotations

import logging
import re
from typing import Any

log = logging.getLogger("nacbot.nacgui")

NAVIGATION = "Navigation"
CONVERSATION = "Conversation"
MODES = (NAVIGATION, CONVERSATION)
MOTION_INTENTS = {"navigate", "find", "move", "route", "sequence"}
REFUSAL = "I'm in Conversation mode, so I won't move: switch to navigation mode to let me move."

# Only used when agent.llm cannot be imported (it is the real parser's job to decide).
_FALLBACK_MOTION = re.compile(
    r"^\s*(please\s+)?(go|drive|move|navigate|head|walk|come|turn|rotate|spin|find|search|look\s+for|"
    r"follow|back\s+up|take\s+me|bring\s+me|approach|explore)\b", re.I)
_FALLBACK_DESCRIBE = re.compile(r"\bwhat (do|can) you see\b|\bdescribe\b", re.I)

LLM_LABELS = {"rules": "LLM: rule-based parser (no language model)",
              "openai": "LLM: OpenAI-compatible API",
              "llamacpp": "LLM: llama.cpp (local model)"}
PERCEPTION_LABELS = {"oracle": "perception: simulator ground truth",
                     "models": "perception: BLIP-2 + CLIP + SAM models"}
NOT_MODELS = {"llm": {"rules"}, "perception": {"oracle"}}


def _fallback_intent(text: str) -> str:
    """Keyword guess, used only when agent.llm cannot be imported or fails on this text."""
    if _FALLBACK_DESCRIBE.search(text):
        return "describe"
    return "move" if _FALLBACK_MOTION.search(text) else "chat"


def intent_of(text: str) -> str:
    """The directive intent of an utterance (agent.llm.parse, rules backend: pure, no I/O)."""
    try:
        from agent.llm import parse
    except ImportError as e:
        log.warning("agent.llm unavailable (%s); using the page's keyword fallback", e)
        return _fallback_intent(text)
    try:
        d = parse(text)
    except Exception:  # a parser bug must not take the page down, nor let motion through
        log.exception("parse failed for %r; using the page's keyword fallback", text)
        return _fallback_intent(text)
    intent = d.get("intent") if isinstance(d, dict) else getattr(d, "intent", None)
    return str(intent) if intent else _fallback_intent(text)


def is_motion(text: str) -> bool:
    """True when the utterance asks the robot to move (refused in Conversation mode)."""
    return intent_of(text) in MOTION_INTENTS


def backend_labels(llm: str, perception: str) -> list[str]:
    """Badge texts for the page header, one per backend."""
    return [LLM_LABELS.get(llm, f"LLM: {llm}"), PERCEPTION_LABELS.get(perception, f"perception: {perception}")]


def provenance_note(llm: str, perception: str) -> str:
    """What to append to replies: the backends that are not real models ('' when all are)."""
    parts = []
    if llm in NOT_MODELS["llm"]:
        parts.append("LLM: rule-based parser")
    if perception in NOT_MODELS["perception"]:
        parts.append(PERCEPTION_LABELS["oracle"])
    return " · ".join(parts)


def system_backends(system: Any) -> tuple[str, str]:
    """(llm, perception) backend names from an agent.launcher.System (defaults when absent)."""
    cfg = getattr(system, "cfg", None)
    return str(getattr(cfg, "llm", "rules")), str(getattr(cfg, "perception", "oracle"))
