"""Live ingestion for the Answerer: observations, finished tasks and conversation turns.

A mixin of rag.answer.Answerer (it uses the answerer's store, config and bookkeeping);
repeats are filtered here, before anything is embedded.
"""
from __future__ import annotations

import logging
import math

from rag.ingest import observation_text, task_meta, task_text
from rag.recall import TERMINAL, relation_words

log = logging.getLogger("nacbot.rag")


class LiveLog:
    """log_observation / log_task / log_conversation (the LLMNode calls these)."""

    # ----------------------------------------------------------------- live logs
    def _tick(self, t) -> None:
        try:
            t = float(t)
        except (TypeError, ValueError):
            return
        if math.isfinite(t) and (self._now is None or t > self._now):
            self._now = t

    def log_observation(self, obj: dict, t: float) -> str | None:
        """Remember an object from /vlm/objects; logs it when new, moved or not logged for a while. Returns the id."""
        if not isinstance(obj, dict) or not (obj.get("id") or obj.get("label")):
            log.warning("rag: ignoring malformed observation %r", obj)
            return None
        try:
            t = float(t)
            pos = tuple(float(p) for p in (obj.get("position") or ())[:3])
        except (TypeError, ValueError):
            log.warning("rag: ignoring observation with bad time/position %r", obj)
            return None
        self._tick(t)
        oid = str(obj.get("id") or obj.get("label"))
        keep = {k: obj[k] for k in ("id", "label", "attributes", "position", "room", "size", "confidence", "stale")
                if k in obj}
        keep["id"] = oid
        prev = self._logged.get(oid)
        moved = prev is None or len(prev[0]) != len(pos) or (
            pos and math.dist(prev[0][:2], pos[:2]) > self.cfg.obs_min_move)
        if not (moved or prev[2] != keep.get("label") or t - prev[1] >= self.cfg.obs_min_interval):
            old = self._objects.get(oid)
            self._objects[oid] = (keep, t, old[2] if old else "")
            return None
        others = [o for o, _, _ in self._objects.values()]
        near = relation_words(keep, others)
        text = observation_text(keep, t, near)
        rid = self.store.add_deferred("observations", text, {"t": t, "object": keep, "near": near}, doc=oid)
        self._logged[oid] = (pos, t, keep.get("label"))
        self._objects[oid] = (keep, t, rid)
        return rid

    def log_task(self, status: dict, t: float) -> str | None:
        """Log a finished task from /ten/status (terminal states, once per task id and state). Returns the id."""
        if not isinstance(status, dict):
            log.warning("rag: ignoring malformed task status %r", status)
            return None
        try:
            meta = task_meta(status, t)
        except (TypeError, ValueError) as e:
            log.warning("rag: ignoring task status %r (%s)", status, e)
            return None
        self._tick(t)
        key = (str(meta["task_id"]), meta["state"])
        if meta["state"] not in TERMINAL or key in self._tasks_logged:
            return None
        self._tasks_logged.add(key)
        return self.store.add("tasks", task_text(status, t), meta, doc=f"task-{meta['task_id']}")

    def log_conversation(self, user: str, reply: str, t: float) -> str | None:
        """Log one exchange so later questions can refer to it. Returns the id."""
        if not isinstance(user, str) or not user.strip():
            return None
        try:
            t = float(t)
        except (TypeError, ValueError):
            return None
        self._tick(t)
        n = self.cfg.conversation_keep_chars
        text = f"At t={t:.0f} s you said: \"{user.strip()[:n]}\" and I replied: \"{str(reply or '').strip()[:n]}\""
        return self.store.add("conversation", text, {"t": t, "user": user[:n], "reply": str(reply or "")[:n]},
                              doc="conversation")
