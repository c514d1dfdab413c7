"""The LLMNode's answers: what it sees, where things are, where it is, knowledge questions.

A collaborator of the LLMNode (issue O) that never moves the robot. Its inputs are explicit: the world
view, the grounder, the floor plan's questions (RoomGoals), the knowledge store, the reply function, the
clock, the open-question hook (``ask``: "Should I search for it?") and the current task (for "what are you
doing"). The node keeps the /vlm/describe call and its timer and words the answer with ``seen_text``.
"""
from __future__ import annotations

import logging
import re
from typing import Any, Callable

from agent.llm.answers import CAPABILITIES, ago_words, locate_text, many_text, perception_suffix, pose_text
from agent.llm.dialogue import Pending
from agent.llm.grounding import Grounder
from agent.llm.inputs import WorldView
from agent.llm.room_goals import RoomGoals
from agent.llm.tasks import Task
from agent.llm.turns import ReplyFn


class Answerer:
    """describe / locate / state / chat replies (answers never move the robot)."""

    def __init__(self, world: WorldView, grounder: Grounder, rooms: RoomGoals, knowledge: Any, reply: ReplyFn,
                 now: Callable[[], float], ask: Callable[[Pending], None], task: Callable[[], Task | None],
                 log: logging.Logger):
        self.world = world
        self.grounder = grounder
        self.rooms = rooms
        self.knowledge = knowledge  # the RAG answerer, or None
        self.reply = reply
        self.now = now
        self.ask = ask
        self.task = task
        self.log = log

    def seen_text(self, r: dict) -> str:
        """The answer to "what do you see" from a /vlm/describe response (an old view said as old)."""
        text = self._stale_prefix(r) + str(r.get("text") or "I don't see anything I recognise.")
        return text + perception_suffix(r.get("perception") or self.world.perception, text)

    def _stale_prefix(self, r: dict) -> str:
        """'My camera/perception has not updated for 12 s; the last thing I saw was: ' when the VLMNode's
        newest frame is older than its `stale_frame_s` (its `stale` flag, or the frame's stamp against this
        node's clock), so an old view is never told as the current one. '' when fresh or unknown."""
        age = r.get("age_s")
        stamp = r.get("stamp")
        try:
            if isinstance(stamp, (int, float)) and not isinstance(stamp, bool):
                age = max(float(age or 0.0), self.now() - float(stamp))
            age = None if age is None else float(age)
        except (TypeError, ValueError):
            age = None
        if not r.get("stale") or stamp is None:
            return ""  # fresh, or no frame at all (the VLMNode's own text says so)
        why = ""
        rejected = r.get("rejected")
        if isinstance(rejected, dict) and rejected:
            top = sorted(rejected.items(), key=lambda kv: -kv[1] if isinstance(kv[1], (int, float)) else 0)[:3]
            why = " (its inputs are being rejected: " + ", ".join(f"{k} ×{v}" for k, v in top) + ")"
        since = f"for {age:.0f} s" if age is not None else "for a while"
        return f"My camera/perception has not updated {since}{why}; the last thing I saw was: "

    def locate(self, d: dict, tid: str) -> None:
        """Where the target is (from memory, then the knowledge store); else offer to search for it."""
        text = self.rooms.question_text(d)  # count, property, placement, exists (agent.llm.questions)
        if text is not None:
            return self.reply(text, "answer", tid)
        t = d.get("target") or {}
        cat = t.get("category") or "thing"
        objects, pose, tag = self.world.objects, self.world.pose, perception_suffix(self.world.perception)
        g = self.grounder.ground(t, objects, pose)
        if g.status in ("found", "uncertain") and g.object is not None:
            return self.reply(locate_text(g.object, objects, pose) + tag, "answer", tid)
        if g.status == "ambiguous":
            return self.reply(many_text(cat, g.candidates, objects, pose) + tag, "answer", tid, choices=g.choices)
        if self.knowledge is not None:
            try:
                a = self.knowledge.answer(d.get("utterance") or f"where is the {cat}", now=self.now())
                if a.get("known"):
                    return self.reply(str(a.get("text")), "answer", tid, sources=a.get("sources") or [])
            except Exception as e:
                self.log.warning("knowledge.answer failed: %s", e)
        self.ask(Pending("search", {"intent": "find", "target": t, "utterance": d.get("utterance", "")}, tid))
        self.reply(f"I haven't seen a {cat} ({g.reason}). Should I search for it?" + tag, "answer", tid)

    def state(self, d: dict, tid: str) -> None:
        """Where the robot is and what it is doing (or was, before a restart)."""
        u = (d.get("utterance") or "").lower()
        if re.search(r"\b(can you do|able to|capabilit|help|skills|commands)\b", u):
            return self.reply(CAPABILITIES, "answer", tid)
        where = pose_text(self.world.pose, self.world.objects)
        t = self.task()
        doing = f"I am {t.describe()}." if t is not None and not t.done else "I'm not doing anything right now."
        if t is not None and t.done:
            doing += f" My last task was: {t.utterance}"
        elif t is None:
            doing += self._interrupted_text()
        self.reply(f"{where} {doing}", "answer", tid)

    def _interrupted_text(self) -> str:
        """' Before my last shutdown I was asked to "go to the sofa" and was interrupted (5 minutes ago).'
        from the knowledge store's task journal (persistent memory), or ''."""
        metas = getattr(self.knowledge, "interrupted", None) or []
        if not metas:
            return ""
        m = metas[-1]
        when = ""
        try:
            now = self.knowledge.stamp(self.now()) if hasattr(self.knowledge, "stamp") else self.now()
            when = f" ({ago_words(now - float(m.get('t')))})"
        except (TypeError, ValueError):
            pass
        what = m.get("utterance") or m.get("intent") or "a task"
        return f" Before my last shutdown I was asked to \"{what}\" and was interrupted{when}."

    def chat(self, text: str, tid: str) -> None:
        """A knowledge question or small talk: the knowledge store's answer, else a polite fallback."""
        if self.knowledge is not None:
            try:
                a = self.knowledge.answer(text, now=self.now())
                return self.reply(str(a.get("text")), "answer", tid, sources=a.get("sources") or [])
            except Exception as e:
                self.log.warning("knowledge.answer failed: %s", e)
        low = text.lower()
        if re.search(r"\b(thank|thanks|cheers|great|nice|good job|well done)\b", low):
            msg = "You're welcome!"
        elif re.search(r"\b(hello|hi|hey|good (morning|evening|afternoon))\b", low):
            msg = "Hello! " + CAPABILITIES
        else:
            msg = "I have no knowledge base connected, so I can't answer that. " + CAPABILITIES
        self.reply(msg, "answer", tid)

