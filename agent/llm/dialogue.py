"""Clarification state: which object the user meant, yes/no confirmations, route follow-ups."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from agent.llm.phrases import parse_np

_NO = re.compile(r"^(no|nope|neither|none|neither of them|none of them|not those|nah|never mind|nevermind|cancel|forget it|no thanks|wrong)\b")
_YES = re.compile(r"^(yes|yeah|yep|yup|sure|ok|okay|correct|right|that one|go ahead|do it|please do|affirmative|y)\b")


@dataclass
class Pending:
    """An open question to the user."""
    kind: str  # choose | confirm | search | route | intend (did you mean it as a request?)
    directive: dict
    task_id: str
    candidates: list[dict] = field(default_factory=list)
    choices: list[dict] = field(default_factory=list)
    plan: list[str] = field(default_factory=list)
    turns: int = 0  # answers that did not help


def yes_no(text: str) -> bool | None:
    """True / False for a yes / no answer, None otherwise."""
    t = text.strip().lower().strip(".!? ")
    if _NO.match(t):
        return False
    if _YES.match(t):
        return True
    return None


def choice_target(text: str, category: str) -> dict | None:
    """Parse an answer such as 'the one by the door' / 'the first one' / 'the red one' as a target."""
    t = text.lower().strip(" .!?")
    if re.search(r"\b(not|never|no|don'?t|do not|neither|nor)\b", t):
        return None  # "not the first one" names the one NOT meant: ask again rather than go there
    t = re.sub(r"^(i mean|i meant|the one i mean is|go to|i want|how about|um|uh|please)\s+", "", t)
    t = re.sub(r"\bones?\b", category, t)
    if category not in t.split():
        t = f"{t} {category}" if re.fullmatch(r"(the )?(first|second|third|fourth|last|left|right|\w+)", t) else t
    np_ = parse_np(t.split())
    if np_ is None:
        return None
    if np_.get("category") != category:
        np_["category"] = category
    return np_
