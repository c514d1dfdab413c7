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


# One spelling per attribute word, for the words people use and those detectors and scene files give: a
# reading "the door of wood" (attribute "wood") must match a door listed "wooden", "the big box" the larger
# box, "the metallic cabinet" a "metal" one. Shared by the LLMNode's grounding and the TEN's verification.
MATERIALS = {"wooden": "wooden", "wood": "wooden", "metal": "metal", "metallic": "metal",
             "steel": "metal", "plastic": "plastic", "glass": "glass", "leather": "leather",
             "fabric": "fabric", "cardboard": "cardboard", "paper": "cardboard", "ceramic": "ceramic",
             "stone": "stone", "marble": "stone"}
SIZES = {"big": "large", "large": "large", "huge": "large", "giant": "large", "bigger": "large",
         "biggest": "large", "larger": "large", "largest": "large", "small": "small",
         "little": "small", "tiny": "small", "smaller": "small", "smallest": "small",
         "tall": "tall", "taller": "tall", "tallest": "tall", "short": "short", "low": "short"}
RELATIVE_SIZES = frozenset(SIZES.values())  # "large", "small", ...: said against others, not listed on one


def attribute_word(a: object) -> str:
    """The one spelling of an attribute word ("gray" -> "grey", "wood" -> "wooden", "big" -> "large")."""
    w = str(a).strip().lower()
    return MATERIALS.get(w) or SIZES.get(w) or ("grey" if w == "gray" else w)
