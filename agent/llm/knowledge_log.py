"""Live ingestion into the knowledge store: what was seen, what was done, what was said.

Filters repeats before the store embeds anything (objects arrive with every frame),
and never lets a store failure reach the LLMNode's callbacks.
"""
from __future__ import annotations

import logging
import math
from typing import Any

from agent.core.payloads import TERMINAL_STATES

log = logging.getLogger("nacbot.llm.knowledge")

TERMINAL = TERMINAL_STATES


class KnowledgeLog:
    """Feeds an Answerer-like object (``log_observation``/``log_task``/``log_conversation``)."""

    def __init__(self, knowledge: Any, move_eps: float = 0.5, refresh_s: float = 120.0):
        self.k = knowledge
        self.move_eps = move_eps  # m; an object that moved this much is logged again
        self.refresh_s = refresh_s  # s; re-log a sighting this often (keeps "last seen" fresh)
        self._objects: dict[str, tuple[float, float, float]] = {}  # id -> (x, y, t logged)
        self._tasks: set[tuple[str, str]] = set()
        self._open: str | None = None  # goal id journaled as in progress

    def _call(self, name: str, *args: Any) -> None:
        fn = getattr(self.k, name, None)
        if fn is None:
            return
        try:
            fn(*args)
        except Exception as e:  # the robot keeps working without its memory
            log.warning("%s failed: %s", name, e)

    def on_objects(self, objects: list[dict], t: float) -> None:
        for o in objects:
            oid, pos = o.get("id"), o.get("position")
            if not oid or not isinstance(pos, list) or len(pos) < 2 or o.get("uncertain"):
                continue
            prev = self._objects.get(oid)
            if prev and math.hypot(pos[0] - prev[0], pos[1] - prev[1]) < self.move_eps and t - prev[2] < self.refresh_s:
                continue
            self._objects[oid] = (float(pos[0]), float(pos[1]), t)
            self._call("log_observation", o, t)

    def on_status(self, status: dict, t: float, utterance: str = "", intent: str = "") -> None:
        """Log finished tasks; journal the one in progress (the store marks it interrupted if the process
        dies before it ends) and close the journal when the TEN is idle."""
        state = status.get("state")
        gid = str((status.get("goal") or {}).get("id"))
        if state == "idle":
            if self._open:
                self._open = None
                self._call("close_open_tasks", t, "idle")
            return
        if state not in TERMINAL:
            if (status.get("goal") or {}).get("id") is not None and gid != self._open:
                self._open = gid
                self._call("log_task_start", dict(status, utterance=utterance, intent=intent), t)
            return
        if gid == self._open:
            self._open = None
        if (gid, state) in self._tasks:
            return
        self._tasks.add((gid, state))
        self._call("log_task", dict(status, utterance=utterance, intent=intent), t)

    def on_turn(self, user: str, reply: str, t: float) -> None:
        if user.strip() and reply.strip():
            self._call("log_conversation", user[:500], reply[:1000], t)
