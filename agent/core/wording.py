"""Small wordings every package says the same way (one copy: the LLMNode's answers and the RAG
store's memory answers must agree)."""
from __future__ import annotations

import math


def ago(dt: float | None) -> str:
    """Elapsed time in words: 'just now', 'a minute ago', '5 minutes ago', 'an hour ago' (a negative or
    unknown span, e.g. across a restart's clock, is 'some time ago': never a false 'just now')."""
    if dt is None or not math.isfinite(dt) or dt < 0:
        return "some time ago"
    if dt < 20:
        return "just now"
    if dt < 90:
        return "a minute ago"
    if dt < 3300:
        return f"{round(dt / 60)} minutes ago"
    if dt < 5400:
        return "an hour ago"
    return f"{round(dt / 3600)} hours ago"
