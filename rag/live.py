"""Live ingestion for the Answerer: observations, finished tasks and conversation turns.

A mixin of rag.answer.Answerer (it uses the answerer's store, config and bookkeeping);
repeats are filtered here, before anything is embedded.
"""
from __future__ import annotations

import json
import logging
import math
import os
import time
from pathlib import Path

from rag.ingest import observation_text, task_meta, task_text, task_words, when_text
from rag.recall import TERMINAL, relation_words

log = logging.getLogger("nacbot.rag")

TASK_JOURNAL = "task_journal.jsonl"  # in the store dir: tasks opened and not (yet) closed
INTERRUPTED_MESSAGE = "I was shut down or restarted before I could finish it"


class LiveLog:
    """log_observation / log_task / log_conversation / log_task_start / close_open_tasks (the LLMNode's
    KnowledgeLog calls these).

    With `cfg.wall_clock` every time stored is Unix time (`stamp`): bus time restarts at 0 after a restart,
    so a persistent memory would otherwise say "just now" of things from the last run. With a store dir, a
    task journal records each task when the TEN starts it and closes it at its end; entries still open at
    the next start (the process was killed mid-task) become "interrupted" task records (`interrupted`).
    """

    # ----------------------------------------------------------------- clock
    def stamp(self, t) -> float:
        """The stored time for the caller's bus time `t`: `t` itself, or with `cfg.wall_clock` the Unix
        time now (callers pass their current time; bus time may run faster than wall time, as in
        `nacbot chat`, so no fixed offset is used)."""
        t = float(t)
        if not getattr(self.cfg, "wall_clock", False) or not math.isfinite(t):
            return t
        return time.time()

    # ----------------------------------------------------------------- task journal
    def _journal_path(self) -> Path | None:
        d = getattr(self.cfg, "store_dir", None)
        return Path(d) / TASK_JOURNAL if d else None

    def _journal_append(self, entry: dict) -> None:
        path = self._journal_path()
        if path is None:
            return
        try:
            with open(path, "ab") as f:
                f.write((json.dumps(entry, separators=(",", ":"), default=str) + "\n").encode("utf-8"))
                f.flush()
                if getattr(self.cfg, "fsync", True):
                    os.fsync(f.fileno())
        except OSError as e:
            log.warning("rag: task journal %s not written: %s", path, e)

    def recover_interrupted(self) -> list[dict]:
        """At start: tasks the journal left open (killed mid-task) become "interrupted" task records;
        the journal is then emptied. Returns their metas (also kept in `self.interrupted`)."""
        self.interrupted: list[dict] = []
        self._open_tasks: dict[str, dict] = {}
        path = self._journal_path()
        if path is None or not path.exists():
            return self.interrupted
        open_: dict[str, dict] = {}
        for n, line in enumerate(path.read_bytes().splitlines()):
            try:
                e = json.loads(line)
                tid = str(e["task_id"])
            except (ValueError, KeyError, TypeError):
                log.warning("rag: task journal line %d unreadable, skipped", n + 1)  # a torn last line
                continue
            if e.get("event") == "open":
                open_[tid] = e
            elif e.get("event") == "close":
                open_.pop(tid, None)
        for tid, e in open_.items():
            meta = {k: v for k, v in e.items() if k != "event"}
            meta.update(state="interrupted", message=INTERRUPTED_MESSAGE)
            t = float(meta.get("t", 0.0))
            try:
                text = f"{when_text(t)} task {tid} ({task_words(meta)}) was interrupted: {INTERRUPTED_MESSAGE}"
                if meta.get("utterance"):
                    text += f". The request was \"{meta['utterance']}\""
                self.store.add("tasks", text + ".", meta, doc=f"task-{tid}")
            except Exception as ex:  # the robot still starts without the record
                log.warning("rag: interrupted task %s not recorded: %s", tid, ex)
            self.interrupted.append(meta)
            self._tick(t)
        tmp = path.with_suffix(".tmp")
        tmp.write_bytes(b"")
        os.replace(tmp, path)
        if self.interrupted:
            log.warning("rag: %d task(s) were interrupted by the last shutdown: %s", len(self.interrupted),
                        ", ".join(str(m.get("utterance") or m.get("task_id")) for m in self.interrupted))
        return self.interrupted

    def log_task_start(self, status: dict, t: float) -> None:
        """Journal a task the TEN is working on (a non-terminal /ten/status with a goal id), once per id;
        any other open task is closed (the new one superseded it)."""
        if not isinstance(status, dict) or status.get("state") in TERMINAL or status.get("state") == "idle":
            return
        try:
            meta = task_meta(status, self.stamp(t))
        except (TypeError, ValueError):
            return
        tid = str(meta["task_id"])
        if meta["task_id"] in (None, "?", "None") or tid in self._open_tasks:
            return
        self.close_open_tasks(t, "superseded")
        self._open_tasks[tid] = meta
        self._journal_append({"event": "open", **meta})

    def close_open_tasks(self, t: float, why: str = "idle") -> None:
        """Close every journaled task (the TEN is idle: nothing is in progress)."""
        for tid in list(self._open_tasks):
            self._open_tasks.pop(tid)
            self._journal_append({"event": "close", "task_id": tid, "state": why, "t": self.stamp(t)})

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
            t = self.stamp(t)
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
            t = self.stamp(t)
            meta = task_meta(status, t)
        except (TypeError, ValueError) as e:
            log.warning("rag: ignoring task status %r (%s)", status, e)
            return None
        self._tick(t)
        key = (str(meta["task_id"]), meta["state"])
        if meta["state"] not in TERMINAL or key in self._tasks_logged:
            return None
        self._tasks_logged.add(key)
        rid = self.store.add("tasks", task_text(status, t), meta, doc=f"task-{meta['task_id']}")
        if key[0] in self._open_tasks:
            self._open_tasks.pop(key[0])
            self._journal_append({"event": "close", "task_id": key[0], "state": meta["state"], "t": t})
        return rid

    def log_conversation(self, user: str, reply: str, t: float) -> str | None:
        """Log one exchange so later questions can refer to it. Returns the id."""
        if not isinstance(user, str) or not user.strip():
            return None
        try:
            t = self.stamp(t)
        except (TypeError, ValueError):
            return None
        self._tick(t)
        n = self.cfg.conversation_keep_chars
        text = f"{when_text(t)} you said: \"{user.strip()[:n]}\" and I replied: \"{str(reply or '').strip()[:n]}\""
        return self.store.add("conversation", text, {"t": t, "user": user[:n], "reply": str(reply or "")[:n]},
                              doc="conversation")
