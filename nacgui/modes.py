"""Page-side policy: Navigation vs Conversation mode, and which backends replies must name.

The page does not parse language: the mode travels in the /nac/user_text envelope
(`"mode": "conversation"`) and the LLMNode enforces it (answers only, never a motion).
"""
from __future__ import annotations

from typing import Any

NAVIGATION = "Navigation"
CONVERSATION = "Conversation"
MODES = (NAVIGATION, CONVERSATION)
# The page's own refusal, only for what is not language (a click on the map sends /goal_pose).
REFUSAL = "I'm in Conversation mode, so I won't move: switch to navigation mode to let me move."


def envelope_mode(mode: str) -> str | None:
    """The envelope's "mode" for a page mode: "conversation", or None (navigation: omitted)."""
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; choose one of: {', '.join(MODES)}")
    return "conversation" if mode == CONVERSATION else None


LLM_LABELS = {"learned": "LLM: nacbot-nlu (learned, on-device)",
              "rules": "LLM: rule-based parser (no language model)",
              "openai": "LLM: OpenAI-compatible API",
              "llamacpp": "LLM: llama.cpp (local model)"}
PERCEPTION_LABELS = {"oracle": "perception: simulator ground truth",
                     "models": "perception: BLIP-2 + CLIP + SAM models"}
NOT_MODELS = {"llm": {"rules"}, "perception": {"oracle"}}


def backend_labels(llm: str, perception: str) -> list[str]:
    """Badge texts for the page header, one per backend."""
    return [LLM_LABELS.get(llm, f"LLM: {llm}"), PERCEPTION_LABELS.get(perception, f"perception: {perception}")]


def provenance_note(llm: str, perception: str) -> str:
    """What to append to replies: which language model read the words (when it is our own or none) and
    which perception is not a real model ('' when all are external models)."""
    parts = []
    if llm in NOT_MODELS["llm"]:
        parts.append("LLM: rule-based parser")
    elif llm == "learned":
        parts.append(LLM_LABELS["learned"])
    if perception in NOT_MODELS["perception"]:
        parts.append(PERCEPTION_LABELS["oracle"])
    return " · ".join(parts)


def system_backends(system: Any) -> tuple[str, str]:
    """(llm, perception) backend names from an agent.launcher.System (defaults when absent)."""
    cfg = getattr(system, "cfg", None)
    return str(getattr(cfg, "llm", "learned")), str(getattr(cfg, "perception", "oracle"))
