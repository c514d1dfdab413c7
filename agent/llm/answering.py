"""The LLMNode's answers: what it sees, where things are, where it is, knowledge questions.

A mixin of agent.llm.node.LLMNode (it uses the node's reply, world view, grounder,
knowledge and config); kept apart so that the node module holds the dialogue and tasks.
"""
from __future__ import annotations

import re

from agent.llm.answers import CAPABILITIES, ago_words, locate_text, many_text, pose_text
from agent.llm.dialogue import Pending


class AnsweringMixin:
    """describe / locate / state / chat replies (answers never move the robot)."""

    def _suffix(self, perception: str | None = None, text: str = "") -> str:
        tag = f"(perception: {perception or self.world.perception})"
        return "" if tag in text else f" {tag}"

    def _describe(self, tid: str, final: bool = True, then=None) -> None:
        fut = self.call_async("/vlm/describe", {})
        answered = [False]

        def timed_out() -> None:  # one-shot: the perception service never answered
            timer.cancel()
            if not answered[0]:
                answered[0] = True
                self.reply("I can't see right now: the perception service did not answer in time.",
                           "error" if final else "progress", tid)
                if then:
                    then(False, "perception did not answer")

        timer = self.create_timer(self.cfg.describe_timeout, timed_out)

        def done(f) -> None:
            def publish() -> None:
                if answered[0]:
                    return
                answered[0] = True
                timer.cancel()
                try:
                    r = f.result()
                    text = self._stale_prefix(r) + str(r.get("text") or "I don't see anything I recognise.")
                    extra = {"image": r["image_png_b64"]} if r.get("image_png_b64") else {}
                    self.reply(text + self._suffix(r.get("perception"), text), "answer" if final else "progress", tid, **extra)
                    if then:
                        then(True, "")
                except Exception as e:
                    self.reply(f"I can't see right now: the perception service did not answer ({e}).",
                               "error" if final else "progress", tid)
                    if then:
                        then(False, "perception is not available")
            self.bus.call_soon(publish)
        fut.add_done_callback(done)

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

    def _locate(self, d: dict, tid: str) -> None:
        if self._question(d, tid):  # count, property, placement, exists (agent.llm.questions)
            return
        t = d.get("target") or {}
        cat = t.get("category") or "thing"
        g = self.grounder.ground(t, self.world.objects, self.world.pose)
        if g.status in ("found", "uncertain") and g.object is not None:
            return self.reply(locate_text(g.object, self.world.objects, self.world.pose) + self._suffix(), "answer", tid)
        if g.status == "ambiguous":
            return self.reply(many_text(cat, g.candidates, self.world.objects, self.world.pose) + self._suffix(), "answer", tid,
                              choices=g.choices)
        if self.knowledge is not None:
            try:
                a = self.knowledge.answer(d.get("utterance") or f"where is the {cat}", now=self.now())
                if a.get("known"):
                    return self.reply(str(a.get("text")), "answer", tid, sources=a.get("sources") or [])
            except Exception as e:
                self.log.warning("knowledge.answer failed: %s", e)
        self.pending = Pending("search", {"intent": "find", "target": t, "utterance": d.get("utterance", "")}, tid)
        self.reply(f"I haven't seen a {cat} ({g.reason}). Should I search for it?" + self._suffix(), "answer", tid)

    def _state(self, d: dict, tid: str) -> None:
        u = (d.get("utterance") or "").lower()
        if re.search(r"\b(can you do|able to|capabilit|help|skills|commands)\b", u):
            return self.reply(CAPABILITIES, "answer", tid)
        where = pose_text(self.world.pose, self.world.objects)
        t = self.task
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

    def _chat(self, text: str, tid: str) -> None:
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

