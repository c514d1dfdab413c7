"""The LLMNode's motion task: its steps sent to the TEN one at a time, the TEN's results, the task replies.

A long errand goes on past a failed step (reported as progress) unless the next step needs it
(agent.llm.step_deps); its result says what was done and what failed, with status failed.

A collaborator of the node (issue O) with declared state: ``task`` (the one task that runs or ran last)
and the last search progress said. Its inputs are explicit: the world view, the reply and directive
functions, the clock, the step resolver (a directive -> a sendable one) and the describe call.
"""
from __future__ import annotations

from typing import Any, Callable

from agent.llm.answers import perception_suffix
from agent.llm.config import LlmConfig
from agent.llm.inputs import WorldView
from agent.llm.step_deps import depends_on
from agent.llm.tasks import Task, ack_text, done_text, fail_text, outcome_text, skipped_text, step_failed_text
from agent.llm.turns import ReplyFn

LOST_TEN = "I lost my task execution: stopped."


Resolve = Callable[[dict], tuple[str, Any]]  # step -> ('ok', directive) | (status, Grounding)
Describe = Callable[[str, bool, Callable[[bool, str], None]], None]  # (task id, final, then(ok, why))


class Errands:
    """Runs one motion task at a time: a later request preempts it; each step starts on the last's result."""

    def __init__(self, cfg: LlmConfig, world: WorldView, reply: ReplyFn, send: Callable[[dict], None],
                 now: Callable[[], float], resolve: Resolve, describe: Describe):
        self.cfg = cfg
        self.world = world
        self.reply = reply
        self.send = send
        self.now = now
        self.resolve = resolve
        self.describe = describe
        self.task: Task | None = None  # the task running now, or the last one (done)
        self.last_progress: tuple[str, float] = ("", -1e9)  # last search progress said, bus time

    # ------------------------------------------------------------ reading
    def busy(self) -> bool:
        return self.task is not None and not self.task.done

    def asker(self, task_id: str) -> str | int | None:
        """The request id the running task answers to, when ``task_id`` is that task."""
        return self.task.asker if self.task is not None and self.task.task_id == task_id else None

    def step(self) -> dict:
        """The current step's directive ({} when none)."""
        t = self.task
        return t.steps[t.index] if t is not None and t.index < len(t.steps) else {}

    # ------------------------------------------------------------ running
    def start(self, task: Task, ack: str | None = None) -> None:
        """Begin ``task`` (its asker already set), stopping the one that runs."""
        if self.busy():
            self.finish(self.task, f"I stopped {self.task.describe()} because of your new request.", preempted=True)
        self.task = task
        self._run_step(ack=ack)

    def _run_step(self, ack: str | None = None) -> None:
        t = self.task
        s = t.steps[t.index]
        if s["intent"] in ("describe", "locate", "state"):
            if s["intent"] == "describe":
                self.describe(t.task_id, False, self._step_done)
            else:
                self._step_done(True, "")
            return
        status, g = self.resolve(s) if "target_id" not in s else ("ok", s)
        if status != "ok":
            why = g.reason if hasattr(g, "reason") else str(g)
            if status == "ambiguous":
                why = f"{why}; I'm not sure which one"
            return self._step_done(False, why)
        s = dict(g, id=t.step_id())
        if t.is_sequence:
            s["task_id"] = t.task_id
            s["step"] = [t.index + 1, len(t.steps)]
        t.steps[t.index] = s
        t.active_id = s["id"]
        t.state = "sent"
        t.sent_at = self.now()
        self.send(s)
        self.reply(ack or ack_text(t, s), "ack" if t.index == 0 else "progress", t.task_id)

    def _step_done(self, ok: bool, why: str, stop: bool = False) -> None:
        """The current step ended. A failed step of an errand is reported and the errand goes on (issue N);
        ``stop`` (the TEN canceled the step: an e-stop, another goal) ends it, as does any failure of a
        one-step task."""
        t = self.task
        if t is None or t.done:
            return
        if ok:
            t.history.append(t.names[t.index])
        elif not t.is_sequence or stop:
            return self.finish(t, fail_text(t, why) + (" " + outcome_text(t) if t.failed else ""))
        else:
            t.failed[t.index] = why
            if t.index + 1 < len(t.steps):
                self.reply(step_failed_text(t, why), "progress", t.task_id, reason=why)
        self._next_step()

    def _next_step(self) -> None:
        """Run the next step that does not need a failed (or skipped) one; the result when none is left."""
        t = self.task
        while t.index + 1 < len(t.steps):
            t.index += 1
            needed = depends_on(t.steps, t.index)
            if needed is None or (needed not in t.failed and needed not in t.skipped):
                return self._run_step()
            t.skipped[t.index] = needed
            if t.index + 1 < len(t.steps):
                self.reply(skipped_text(t, needed), "progress", t.task_id)
        if t.failed or t.skipped:
            return self.finish(t, outcome_text(t), status="failed")
        self.finish(t, done_text(t))

    def finish(self, t: Task, text: str, preempted: bool = False, status: str | None = None,
               say_perception: bool = True, **extra: Any) -> None:
        """The task's result reply; it is done."""
        t.done = True
        if say_perception and any(st.get("intent") in ("navigate", "find") for st in t.steps) \
                and self.world.perception != "unknown":
            text += perception_suffix(self.world.perception, text)  # the goal came from perception: say which
        self.reply(text, "result", t.task_id, status="canceled" if preempted else status, **extra)

    def stop(self) -> None:
        """'Stopped: going to the red box.' for the running task (the caller sent the stop)."""
        if self.busy():
            self.finish(self.task, f"Stopped: {self.task.describe()}.", preempted=True)

    def lose_ten(self, why: str) -> None:
        """The TEN went silent mid-step: stop it (in case it is alive) and fail the task."""
        t = self.task
        self.send({"intent": "stop", "id": f"{t.task_id}.lost", "utterance": "stop"})
        t.active_id = None
        self.finish(t, LOST_TEN, status="failed", say_perception=False, reason=f"task execution lost: {why}")

    # ------------------------------------------------------------ the TEN's reports
    def active(self) -> Task | None:
        """The task whose step the TEN is working on, or None."""
        t = self.task
        return t if t is not None and not t.done and t.active_id is not None else None

    def say_blind(self, det_heard: float | None, now: float) -> None:
        """During a search, say once when perception has sent no frame for ``perception_silence_s``."""
        t = self.active()
        if t is None or self.step().get("intent") != "find":
            return
        seen = max(det_heard if det_heard is not None else -1e18, t.sent_at)
        if now - seen > self.cfg.perception_silence_s and not t.blind_said:
            t.blind_said = True
            self.reply(f"I have had no camera frames from perception for {now - seen:.0f} s, so I can't "
                       "see what I'm looking for; it may be hard to find until perception is back.",
                       "progress", t.task_id, reason="perception silent")

    def on_status(self, st: dict, now: float) -> None:
        """A /ten/status about the active step: search progress, step done, step failed."""
        t = self.task
        goal = st.get("goal") or {}
        gid, state = goal.get("id"), st.get("state")
        if t is None or t.done or gid is None or gid != t.active_id:
            return
        t.state, t.progress, t.message = str(state), st.get("progress"), str(st.get("message") or "")
        if state == "searching" and t.message and (t.message != self.last_progress[0]
                                                   and now - self.last_progress[1] >= 10.0):
            self.last_progress = (t.message, now)
            self.reply(t.message, "progress", t.task_id)  # what the search is doing, not final
        if state == "succeeded":
            t.active_id = None
            if t.is_sequence and t.index + 1 < len(t.steps):
                self.reply(f"Step {t.index + 1} of {len(t.steps)} done ({t.names[t.index]}).", "progress", t.task_id)
            self._step_done(True, "")
        elif state in ("failed", "canceled"):
            t.active_id = None
            self._step_done(False, t.message or state, stop=state == "canceled")
