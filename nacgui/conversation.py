"""The shared conversation's records (lines and turns) and how a reply is read: final or not, its
choices, the request it answers."""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np


def is_final(reply: dict) -> bool:
    """A reply ends its turn unless it is an ack/progress (explicit "final" wins)."""
    if "final" in reply:
        return bool(reply["final"])
    return reply.get("kind") not in ("ack", "progress")


def parse_choices(choices: Any) -> list[tuple[str, str]]:
    """(choice id, button label) for a clarify reply's choices (dicts with id/label/text, or strings).

    The id is what a button sends back ("choice" in the envelope), so the LLMNode resolves exactly
    that candidate and never re-parses a label (labels may come from scene attributes).
    A bare string choice is its own id.
    """
    if not isinstance(choices, list):
        return []
    out = []
    for c in choices:
        if isinstance(c, dict):
            label = c.get("label") or c.get("text") or c.get("id")
            cid = c.get("id") if c.get("id") is not None else label
        else:
            label = cid = c
        if label is not None and str(label).strip() and cid is not None and str(cid).strip():
            out.append((str(cid).strip(), str(label).strip()))
    return out


def choice_labels(choices: Any) -> list[str]:
    """Button labels for a clarify reply's choices (strings, or dicts with label/text/id)."""
    return [label for _, label in parse_choices(choices)]


@dataclass
class Entry:
    """One line of the shared conversation."""
    role: str                         # "user" | "assistant"
    text: str
    kind: str = "user"                # user | ack | progress | result | answer | clarify | error | note
    task_id: Any = None
    image_b64: str | None = None      # thumbnail as sent by the LLMNode
    image: np.ndarray | None = None   # decoded / captured thumbnail (RGB)
    sources: list = field(default_factory=list)
    choices: list = field(default_factory=list)
    wall: float = field(default_factory=time.time)
    turn_id: str | None = None        # request id of the turn it belongs to (user line: its own id)
    session: str | None = None        # browser session that asked (None: another client or the page)


@dataclass
class Turn:
    """One utterance (request id `id`, asked by `session`) and the replies whose in_reply_to is that id."""
    text: str
    id: str = ""
    session: str | None = None
    task_id: Any = None
    replies: list[dict] = field(default_factory=list)
    final: dict | None = None
    snapshot: np.ndarray | None = None    # camera frame captured at query time
    started: float = field(default_factory=time.monotonic)
    waiters: list = field(default_factory=list, repr=False)   # called once (bus thread) when it ends

    @property
    def done(self) -> bool:
        return self.final is not None


def rid_of(reply: dict) -> str | None:
    """The reply's in_reply_to as a string (None when absent or not a scalar)."""
    rid = reply.get("in_reply_to")
    return str(rid) if isinstance(rid, (str, int)) and not isinstance(rid, bool) else None


def intent_of(reply: dict) -> str | None:
    """The intent of the directive a final reply carries (LLMNode adds it), if any."""
    d = reply.get("directive")
    return str(d.get("intent")) if isinstance(d, dict) and d.get("intent") else None
