"""The LLMNode's record of each turn: what was said, the directive read from it, by which backend, for whom.

Keyed by task id (one per utterance) and bounded, so a long session keeps only its recent turns; the
replies read it for ``in_reply_to``, ``directive`` and ``llm`` (DESIGN §2) and the knowledge log for the
conversation.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

MAX_ASKERS = 256  # task id -> request id entries kept (a running task keeps its own in Task.asker)
MAX_TURNS = 64  # utterances, directives and sources kept


class ReplyFn(Protocol):
    """The node's reply: one /nac/reply for the turn (or task) ``task_id``."""
    def __call__(self, text: str, kind: str, task_id: str, **extra: Any) -> None: ...


def _trim(d: dict, n: int) -> None:
    """Drop the oldest entries of ``d`` until it holds at most ``n``."""
    while len(d) > n:
        d.pop(next(iter(d)))


@dataclass
class TurnLog:
    """Per task id: the utterance, its directive, the backend that read it and the asker's request id."""
    utterances: dict[str, str] = field(default_factory=dict)
    parsed: dict[str, dict] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)
    askers: dict[str, str | int] = field(default_factory=dict)

    def asked(self, tid: str, rid: str | int) -> None:
        """The utterance of ``tid`` came with request id ``rid`` (echoed as in_reply_to)."""
        self.askers[tid] = rid
        _trim(self.askers, MAX_ASKERS)

    def said(self, tid: str, text: str) -> None:
        """What the user said (or which choice they pressed) for ``tid``."""
        self.utterances[tid] = text

    def read(self, tid: str, text: str, directive: dict, source: str) -> None:
        """The utterance of ``tid``, the directive the backend ``source`` read from it; keeps the last turns."""
        self.sources[tid] = source
        self.parsed[tid] = directive
        self.utterances[tid] = text
        for d in (self.utterances, self.parsed, self.sources):
            _trim(d, MAX_TURNS)

    def reread(self, tid: str, directive: dict) -> None:
        """The directive ``tid`` stands for after a clarification choice."""
        self.parsed[tid] = directive

    def asker(self, tid: str) -> str | int | None:
        return self.askers.get(tid)
