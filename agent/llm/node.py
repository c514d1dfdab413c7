"""LLMNode: user text -> directive, grounding in the object memory, replies, multi-step tasks.

Every reply to an utterance that came in an envelope with an ``id`` carries ``"in_reply_to"``: that
id (DESIGN §2), on the answer and on every later ack/progress/result of the task it started,
including the "I stopped ... because of your new request" result that goes to the original asker.
The node also watches the TEN: a task whose TEN goes silent is stopped and reported.
"""
from __future__ import annotations

import itertools
import json
import math
from typing import Any

from agent.llm import routes
from agent.llm.answers import CAPABILITIES
from agent.llm.answering import AnsweringMixin
from agent.llm.backends import LABELS, make_backend
from agent.llm.clarify import ClarifyMixin
from agent.llm.config import LlmConfig
from agent.llm.dialogue import Pending
from agent.llm.grounding import Grounder, phrase, question, searchable
from agent.llm.inputs import WorldView, decode_request
from agent.llm.knowledge_log import KnowledgeLog
from agent.llm.room_goals import RoomsMixin
from agent.llm.tasks import Task, step_name
from agent.core.msgs import String, json_msg
from agent.core.node import Node

MOTION = ("navigate", "find", "move", "route", "sequence")
LOST_TEN = "I lost my task execution: stopped."
MAX_ASKERS = 256  # task id -> request id entries kept (a running task keeps its own in Task.asker)

INTEND_CHOICES = [{"id": "yes", "text": "yes"}, {"id": "no", "text": "no"}]  # "do you want me to ...?"


class LLMNode(ClarifyMixin, RoomsMixin, AnsweringMixin, Node):
    """Understands /nac/user_text (the only source of motion), grounds, asks back, runs tasks."""

    def __init__(self, bus, cfg: LlmConfig | None = None, knowledge=None):
        self.cfg = cfg or LlmConfig()
        super().__init__(self.cfg.node_name, bus)
        self.knowledge = knowledge
        self.memory_log = KnowledgeLog(knowledge) if knowledge is not None else None
        self._utterances: dict[str, str] = {}  # task id -> what the user said (bounded)
        self.backend = make_backend(self.cfg.backend, self.cfg)
        emb = getattr(self.backend, "embedder", None) or getattr(getattr(self.backend, "rules", None), "embedder", None)
        self.grounder = Grounder(self.cfg, emb)
        self.world = WorldView(self.log, self.memory_log.on_objects if self.memory_log is not None else None)
        self._init_rooms()
        self.pub_directive = self.create_topic_publisher("/llm/directive")
        self.pub_reply = self.create_topic_publisher("/nac/reply")
        self.create_topic_subscription("/nac/user_text", self._on_text)
        self.create_subscription(String, "/vlm/objects", lambda m: self.world.on_objects(m, self.now()))
        self.create_subscription(String, "/vlm/detections", self._on_detections)
        self.create_topic_subscription("/ten/status", self._on_status)
        self.create_topic_subscription("/odom", self._on_odom)
        self.task: Task | None = None
        self.pending: Pending | None = None
        self.ten_state: dict = {}
        self._ids = itertools.count(1)
        self._parsed: dict[str, dict] = {}  # task id -> the utterance's directive (bounded)
        self._sources: dict[str, str] = {}  # task id -> the backend whose reading it was (bounded)
        self._last_progress: tuple[str, float] = ("", -1e9)  # last search progress message, bus time
        self._askers: dict[str, str | int] = {}  # task id -> request id of its utterance (bounded)
        self._conversation = False  # the utterance being handled asked to answer only (mode "conversation")
        self._ten_heard: float | None = None  # s bus time of the last /ten/status
        self._ten_heartbeat = False  # the TEN stamps its status (a heartbeat: silence when idle means lost)
        self._ten_lost: str | None = None  # why motion is refused until the TEN is heard again

    def _on_text(self, msg: Any) -> None:
        """/nac/user_text: plain text or an envelope; anything else gets an error reply, never silence."""
        tid = f"t{next(self._ids)}"
        try:
            req = decode_request(msg, self.cfg.max_chars)
            if req.id is not None:
                self._askers[tid] = req.id
                while len(self._askers) > MAX_ASKERS:
                    self._askers.pop(next(iter(self._askers)))
            if req.error:
                self._utterances[tid] = req.text
                return self.reply(f"Sorry, I can't use that: {req.error}.", "error", tid)
            self._watch()
            self._conversation = req.mode == "conversation"
            if req.choice is not None:
                self._choose(req.choice, tid)
            else:
                self.handle(req.text, tid)
        except Exception as e:  # a bug must cost one reply, never the node
            self.log.exception("failed on user text")
            self.reply(f"Sorry, something went wrong understanding that ({type(e).__name__}).", "error", tid)
        finally:
            self._conversation = False

    # ------------------------------------------------------------ outputs
    def reply(self, text: str, kind: str, task_id: str, **extra: Any) -> None:
        final = kind in ("clarify", "answer", "error", "result")
        extra = {k: v for k, v in extra.items() if v is not None}
        rid = self._askers.get(task_id)
        if rid is None and self.task is not None and self.task.task_id == task_id:
            rid = self.task.asker
        if rid is not None:
            extra["in_reply_to"] = rid
        if final and task_id in self._parsed:  # the utterance's directive, for clients and `nacbot chat`
            extra.setdefault("directive", self._parsed[task_id])
            src = self._sources.get(task_id) or self.cfg.backend  # which reading it was (learned or its rules)
            extra.setdefault("llm", f"LLM: {LABELS.get(src, src)}")
        if final and self.memory_log is not None:
            self.memory_log.on_turn(self._utterances.get(task_id, ""), text, self.now())
        self.pub_reply.publish(json_msg({"text": text, "kind": kind, "task_id": task_id, "final": final, **extra}))

    def _send(self, d: dict) -> None:
        self.pub_directive.publish(json_msg(d))

    # ------------------------------------------------------------ dispatch
    def handle(self, text: str, tid: str) -> None:
        d, source = self.backend.parse_with_source(text)
        self._sources[tid] = source
        if not self.cfg.decompose and d.get("intent") == "sequence" and d.get("steps"):
            # ablation (Hi-Nav Table 5, no SD): the instruction is one goal, the last one it names
            d = {**d["steps"][-1], "utterance": d.get("utterance", text)}
        self._parsed[tid] = d
        self._utterances[tid] = text
        while len(self._utterances) > 64:
            self._utterances.pop(next(iter(self._utterances)))
        while len(self._parsed) > 64:
            self._parsed.pop(next(iter(self._parsed)))
        while len(self._sources) > 64:
            self._sources.pop(next(iter(self._sources)))
        if "error" in d:
            self.reply(f"Sorry, I can't use that: {d['error']}.", "error", tid)
            return
        if d["intent"] == "stop" or d.get("halt"):  # "halt": a stop the backend was not sure of
            return self._stop(tid, unsure=d["intent"] != "stop")
        if self.pending is not None and self._answer_pending(d, tid):
            return
        if self._conversation and d["intent"] in MOTION:  # answer only: no grounding, no question to follow
            return self._talk_only(d.get("steps") or [d], tid)
        if d.get("ask") and d["intent"] in MOTION:  # the backend's readings disagree: ask before moving
            self.pending = Pending("intend", {k: v for k, v in d.items() if k != "ask"}, tid)
            return self.reply(str(d["ask"]), "clarify", tid, choices=INTEND_CHOICES)
        self._dispatch(d, tid)

    def _talk_only(self, steps: list[dict], tid: str) -> None:
        """The reply to a motion request in conversation mode: what it would have done, no motion."""
        self.reply("You asked in conversation mode, so I only answer and did not move "
                   f"(that would have been: {'; '.join(step_name(s) for s in steps)}).", "answer", tid)

    def _dispatch(self, d: dict, tid: str) -> None:
        it = d["intent"]
        if it in ("navigate", "find"):
            self._target_task(d, tid)
        elif it == "move":
            self._move(d, tid)
        elif it == "route":
            self._route(d["plan"], d, tid, turns=0)
        elif it == "sequence":
            self._sequence(d, tid)
        elif it == "describe":
            self._describe(tid)
        elif it == "locate":
            self._locate(d, tid)
        elif it == "state":
            self._state(d, tid)
        elif it == "chat" and d.get("topic") == "capabilities":
            self.reply(CAPABILITIES, "answer", tid)
        elif it == "chat":
            self._chat(d.get("text") or d.get("utterance", ""), tid)
        else:
            why = d.get("refused") or d.get("reason") or "I did not understand that."
            self.reply(f"{why} {CAPABILITIES}" if "refused" not in d else why, "error", tid)

    # ------------------------------------------------------------ motion tasks
    def _ground(self, d: dict) -> tuple[str, dict | str]:
        """('ok', directive with target_id) | ('clarify'|'none'|'uncertain', reason)."""
        if d["intent"] not in ("navigate", "find"):
            return "ok", d
        room_goal = self._room_goal(d) or self._side_goal(d)
        if room_goal is not None and room_goal[0] == "noroom" and self.plan and self._as_object(d) is not None:
            d = self._as_object(d)  # "go to the toilet": no room of that name, so the thing called that
        elif room_goal is not None:
            return room_goal
        g = self.grounder.ground(d.get("target"), self.world.objects, self.world.pose)
        if g.status == "found":
            out = self._with_room(dict(d))
            if g.object is not None:
                out["target_id"] = g.object["id"]
            if g.point is not None:  # a place ("between"): arrive heading the way the robot came
                yaw = math.atan2(g.point[1] - self.world.pose[1], g.point[0] - self.world.pose[0]) if self.world.pose else 0.0
                out["target_point"] = [*g.point[:2], round(yaw, 4)]
            return "ok", out
        if g.status == "none" and d["intent"] == "find":
            return "ok", self._with_room(dict(d))  # the TEN searches for it (in the named room first)
        return g.status, g

    def _target_task(self, d: dict, tid: str) -> None:
        why = self._unknown_room(d)
        if why:  # "the lamp in the garage" in a building without one: say so, neither search nor move
            return self.reply(f"{why}. I did not move.", "error", tid)
        status, g = self._ground(d)
        cat = (d.get("target") or {}).get("category") or "place"
        if status == "ok":
            return self._start(Task(tid, d.get("utterance", ""), [g], [step_name(g)]), tid)
        if status in ("noroom", "whichroom"):  # a room goal that names no room, or several
            text = f"{g.reason[0].upper()}{g.reason[1:]}"
            return self.reply(text + ("?" if status == "whichroom" else ". I did not move."),
                              "clarify" if status == "whichroom" else "error", tid)
        if status == "ambiguous":
            self.pending = Pending("choose", d, tid, g.candidates, g.choices)
            return self.reply(question(cat, g.choices), "clarify", tid, choices=g.choices)
        if status == "uncertain":
            o = g.object
            self.pending = Pending("confirm", dict(d, target_id=o["id"]), tid, [o])
            ch = [{"id": o["id"], "text": f"the {o.get('label')}", "position": o.get("position")}]
            return self.reply(f"I think I see a {o.get('label')} there, but I'm not sure. Should I go to it?",
                              "clarify", tid, choices=ch)
        if d["intent"] == "navigate" and self.cfg.search_unseen and searchable(d):
            # not in memory yet, but a thing a building has: search for it, then go (issue H)
            f = self._with_room(dict(d, intent="find"))
            return self._start(Task(tid, d.get("utterance", ""), [f], [step_name(f)]), tid,
                               ack=f"I haven't seen {phrase(d)} yet ({g.reason}); searching for it.")
        self.pending = Pending("search", d, tid)
        self.reply(f"I don't see a {cat} ({g.reason}). Should I search for it?", "answer", tid)

    def _move(self, d: dict, tid: str) -> None:
        err = self._limit_error(d)
        if err:
            return self.reply(err, "error", tid)
        self._start(Task(tid, d.get("utterance", ""), [d], [step_name(d)]), tid)

    def _limit_error(self, d: dict) -> str | None:
        m = d.get("motion") or {}
        a = m.get("amount")
        if a is None:
            return None
        if m.get("unit") == "m" and a > self.cfg.max_move_m:
            return f"That is further than I move in one go (at most {self.cfg.max_move_m:g} m); I did not move."
        if m.get("unit") == "deg" and a > self.cfg.max_rotate_deg:
            return f"That is more turning than I do at once (at most {self.cfg.max_rotate_deg:g} degrees)."
        return None

    def _route(self, plan: list[str], d: dict, tid: str, turns: int) -> None:
        if "?" not in plan:
            rd = {"intent": "route", "plan": plan, "utterance": d.get("utterance", "")}
            return self._start(Task(tid, rd["utterance"], [rd], ["follow your directions"]), tid, ack=routes.THANKS)
        if turns >= self.cfg.max_no_progress_turns:
            usable = routes.usable_prefix(plan)
            if usable:
                rd = {"intent": "route", "plan": usable, "utterance": d.get("utterance", ""), "partial": True}
                return self._start(Task(tid, rd["utterance"], [rd], ["follow your directions"]), tid,
                                   ack=f"I'll follow the directions I have: {routes.describe(usable)}.")
            return self.reply("I could not get usable directions, so I'm staying here.", "error", tid)
        self.pending = Pending("route", d, tid, plan=plan, turns=turns)
        self.reply(routes.follow_up(plan), "clarify", tid, plan=plan)

    def _sequence(self, d: dict, tid: str) -> None:
        steps = d["steps"]
        for i, s in enumerate(steps):
            err = self._limit_error(s) if s["intent"] == "move" else None
            if err:
                return self.reply(f"Step {i + 1} ({step_name(s)}): {err}", "error", tid)
        self._start(Task(tid, d.get("utterance", ""), steps, [step_name(s) for s in steps]), tid)

    def _start(self, task: Task, tid: str, ack: str | None = None) -> None:
        """The one place a motion task begins: refused in conversation mode and while the TEN is lost."""
        if self._conversation:
            return self._talk_only(task.steps, tid)
        self._check_ten_idle()
        if self._ten_lost:
            return self.reply(f"I can't move now: I lost my task execution ({self._ten_lost}). "
                              "I'll take motion requests again once it reports back.", "error", tid)
        task.asker = self._askers.get(tid)
        if self.task is not None and not self.task.done:
            self._finish(self.task, f"I stopped {self.task.describe()} because of your new request.", preempted=True)
        self.task = task
        self._run_step(ack=ack)

    def _run_step(self, ack: str | None = None) -> None:
        t = self.task
        s = t.steps[t.index]
        if s["intent"] in ("describe", "locate", "state"):
            self._describe(t.task_id, final=False, then=self._step_done) if s["intent"] == "describe" else self._step_done(True, "")
            return
        status, g = self._ground(s) if "target_id" not in s else ("ok", s)
        if (status == "none" and s["intent"] == "navigate" and self.cfg.search_unseen
                and searchable(s)):  # a later step's object may not be seen yet: search for it
            status, g = "ok", self._with_room(dict(s, intent="find"))  # keeps "in the R" for the search
        if status != "ok":
            why = g.reason if hasattr(g, "reason") else str(g)
            if status == "ambiguous":
                why = f"{why}; I'm not sure which one"
            return self._finish(t, self._fail_text(t, why))
        s = dict(g, id=t.step_id())
        if t.is_sequence:
            s["task_id"] = t.task_id
            s["step"] = [t.index + 1, len(t.steps)]
        t.steps[t.index] = s
        t.active_id = s["id"]
        t.state = "sent"
        t.sent_at = self.now()
        self._send(s)
        self.reply(ack or self._ack_text(t, s), "ack" if t.index == 0 else "progress", t.task_id)

    def _ack_text(self, t: Task, s: dict) -> str:
        name = t.names[t.index]
        head = {"navigate": "Going to", "find": "Looking for"}.get(s["intent"])
        if head:
            name = name.split(" ", 2)[-1] if name.startswith(("go to", "find ")) else name
            name = name.replace("to ", "", 1) if name.startswith("to ") else name
            txt = f"{head} {name}."
        else:
            txt = f"Okay, I'll {name}."
        if t.is_sequence:
            txt = f"Step {t.index + 1} of {len(t.steps)}: {txt}"
        return txt

    def _fail_text(self, t: Task, why: str) -> str:
        step = t.steps[t.index] if t.index < len(t.steps) else {}
        whole = why.strip().endswith((".", "?", "!")) and len(why.split()) > 4
        if step.get("intent") in ("find", "route") and whole and not t.is_sequence:
            return why.strip()  # the TEN's own sentence ("I searched the whole floor ...") says it best
        if t.is_sequence:
            return f"Step {t.index + 1} of {len(t.steps)} ({t.names[t.index]}) failed: {why}. I stopped the sequence."
        return f"I could not {t.names[t.index]}: {why}."

    def _step_done(self, ok: bool, why: str) -> None:
        t = self.task
        if t is None or t.done:
            return
        if not ok:
            return self._finish(t, self._fail_text(t, why))
        t.history.append(t.names[t.index])
        if t.index + 1 < len(t.steps):
            t.index += 1
            return self._run_step()
        self._finish(t, self._done_text(t))

    def _done_text(self, t: Task) -> str:
        if not t.is_sequence:
            s = t.steps[0]
            if s["intent"] == "navigate" and (s.get("target") or {}).get("side"):
                return f"Done: I am {step_name(s)[3:]}."
            if s["intent"] in ("navigate", "find"):
                return f"I reached {step_name(s).split(' ', 2)[-1] if s['intent'] == 'navigate' else step_name(s)[5:]}."
            return f"Done: I {'followed your directions' if s['intent'] == 'route' else t.names[0].replace('back up', 'backed up').replace('turn', 'turned').replace('move', 'moved')}."
        return f"All {len(t.steps)} steps done: " + "; ".join(t.history) + "."

    def _finish(self, t: Task, text: str, preempted: bool = False, status: str | None = None,
                say_perception: bool = True, **extra: Any) -> None:
        t.done = True
        if say_perception and any(st.get("intent") in ("navigate", "find") for st in t.steps) \
                and self.world.perception != "unknown":
            text += self._suffix(text=text)  # the goal came from perception: say which
        self.reply(text, "result", t.task_id, status="canceled" if preempted else status, **extra)

    # ------------------------------------------------------------ watching the TEN and perception
    def _watch(self) -> None:
        """Stop a task whose TEN went silent; say when perception is silent during a search.

        Runs on every /odom, /vlm/detections and user text (the node keeps no timer of its own, so
        it adds nothing to the bus's schedule); silence is measured in bus time from the later of
        the last /ten/status and the moment the active step was sent.
        """
        t = self.task
        if t is None or t.done or t.active_id is None:
            return
        now = self.now()
        heard = max(self._ten_heard if self._ten_heard is not None else -1e18, t.sent_at)
        if now - heard > self.cfg.ten_silence_s:
            return self._lose_ten(t, f"no status from it for {now - heard:.1f} s")
        step = t.steps[t.index] if t.index < len(t.steps) else {}
        if step.get("intent") == "find":
            seen = max(self.world.det_heard if self.world.det_heard is not None else -1e18, t.sent_at)
            if now - seen > self.cfg.perception_silence_s and not t.blind_said:
                t.blind_said = True
                self.reply(f"I have had no camera frames from perception for {now - seen:.0f} s, so I can't "
                           "see what I'm looking for; it may be hard to find until perception is back.",
                           "progress", t.task_id, reason="perception silent")

    def _check_ten_idle(self) -> None:
        """With a TEN that sends heartbeats, silence at a motion request means it is gone."""
        if self._ten_heartbeat and self._ten_heard is not None and self._ten_lost is None:
            quiet = self.now() - self._ten_heard
            if quiet > self.cfg.ten_silence_s:
                self._ten_lost = f"no status from it for {quiet:.1f} s"
                self.log.warning("TEN silent for %.1f s: refusing motion", quiet)

    def _lose_ten(self, t: Task, why: str) -> None:
        self.log.warning("TEN lost during %s: %s", t.task_id, why)
        self._ten_lost = why
        self._send({"intent": "stop", "id": f"{t.task_id}.lost", "utterance": "stop"})
        t.active_id = None
        self._finish(t, LOST_TEN, status="failed", say_perception=False, reason=f"task execution lost: {why}")

    def _on_detections(self, msg: String) -> None:
        self.world.on_detections(msg, self.now())
        self._watch()

    def _on_odom(self, msg: Any) -> None:
        self.world.on_odom(msg)
        self._watch()  # odometry is the steady beat the TEN watch runs on

    def _on_status(self, msg: String) -> None:
        try:
            st = json.loads(msg.data)
            goal = st.get("goal") or {}
            gid, state = goal.get("id"), st.get("state")
        except (ValueError, TypeError, AttributeError, RecursionError):
            self.log.warning("ignoring malformed /ten/status")
            return
        self._ten_heard = self.now()
        self._ten_heartbeat = self._ten_heartbeat or "stamp" in st or "heartbeat" in st
        if self._ten_lost is not None:
            self.log.info("TEN heard again; motion requests are accepted again")
            self._ten_lost = None
        self.ten_state = st
        t = self.task
        if self.memory_log is not None and t is not None:
            step = t.steps[t.index] if t.index < len(t.steps) else {}
            self.memory_log.on_status(st, self.now(), utterance=t.utterance, intent=str(step.get("intent", "")))
        if t is None or t.done or gid is None or gid != t.active_id:
            return
        t.state, t.progress, t.message = str(state), st.get("progress"), str(st.get("message") or "")
        if state == "searching" and t.message and (t.message != self._last_progress[0]
                                                   and self.now() - self._last_progress[1] >= 10.0):
            self._last_progress = (t.message, self.now())
            self.reply(t.message, "progress", t.task_id)  # what the search is doing, not final
        if state == "succeeded":
            t.active_id = None
            if t.is_sequence and t.index + 1 < len(t.steps):
                self.reply(f"Step {t.index + 1} of {len(t.steps)} done ({t.names[t.index]}).", "progress", t.task_id)
            self._step_done(True, "")
        elif state in ("failed", "canceled"):
            t.active_id = None
            self._step_done(False, t.message or state)

    def _stop(self, tid: str, unsure: bool = False) -> None:
        """Halt now. An `unsure` stop (the model read a stop the rules did not) halts all the same, but when
        nothing was running it is answered as not understood rather than "Stopped."."""
        self._send({"intent": "stop", "id": tid, "utterance": "stop"})
        busy = self.task is not None and not self.task.done
        if unsure and not busy:
            return self.reply(f"I did not understand that, so I stay where I am. {CAPABILITIES}", "error", tid)
        self.pending = None
        if busy:
            self._finish(self.task, f"Stopped: {self.task.describe()}.", preempted=True)
        self.reply("Stopped." if not unsure else "I stopped, to be safe: I was not sure what you meant.", "result", tid)
