"""LLMNode: user text -> directive, grounding in the object memory, replies, multi-step tasks.

Every reply to an utterance that came in an envelope with an ``id`` carries ``"in_reply_to"``: that
id (DESIGN §2), on the answer and on every later ack/progress/result of the task it started,
including the "I stopped ... because of your new request" result that goes to the original asker.
The node also watches the TEN: a task whose TEN goes silent is stopped and reported.

The node keeps the subscriptions, the one timer (describe's timeout) and the wiring; the work is done by
collaborators it owns, each with declared state and explicit inputs (issue O): ``world`` (WorldView: the
memory, view and pose), ``rooms`` (RoomGoals: the floor plan), ``resolver`` (a directive made sendable),
``clarify`` (Clarifier: the open question), ``answers`` (Answerer), ``errands`` (the motion task),
``ten`` (TenWatch) and ``turns`` (TurnLog: each turn's words, directive, backend and asker).
"""
from __future__ import annotations

import itertools
from typing import Any, Callable

from agent.core.msgs import OccupancyGrid, String, json_msg
from agent.core.node import Node
from agent.core.payloads import FINAL_KINDS, MOTION_INTENTS, PayloadError, Status, decode_dict
from agent.llm import routes
from agent.llm.answering import Answerer
from agent.llm.answers import CAPABILITIES
from agent.llm.asking import question
from agent.llm.backends import LABELS, make_backend
from agent.llm.clarify import Clarifier
from agent.llm.config import LlmConfig
from agent.llm.dialogue import Pending
from agent.llm.errands import LOST_TEN, Errands
from agent.llm.grounding import Grounder, phrase, searchable
from agent.llm.inputs import WorldView, decode_request
from agent.llm.knowledge_log import KnowledgeLog
from agent.llm.resolve import Resolver
from agent.llm.room_goals import RoomGoals
from agent.llm.tasks import Task, step_name
from agent.llm.ten_watch import TenWatch
from agent.llm.turns import MAX_ASKERS, TurnLog

__all__ = ["LLMNode", "LOST_TEN", "MAX_ASKERS"]

MOTION = MOTION_INTENTS
INTEND_CHOICES = [{"id": "yes", "text": "yes"}, {"id": "no", "text": "no"}]  # "do you want me to ...?"


class LLMNode(Node):
    """Understands /nac/user_text (the only source of motion), grounds, asks back, runs tasks."""

    def __init__(self, bus, cfg: LlmConfig | None = None, knowledge=None):
        self.cfg = cfg or LlmConfig()
        super().__init__(self.cfg.node_name, bus)
        self.knowledge = knowledge
        self.memory_log = KnowledgeLog(knowledge) if knowledge is not None else None
        self.backend = make_backend(self.cfg.backend, self.cfg)
        emb = getattr(self.backend, "embedder", None) or getattr(getattr(self.backend, "rules", None), "embedder", None)
        self.grounder = Grounder(self.cfg, emb)
        self.world = WorldView(self.log, self.memory_log.on_objects if self.memory_log is not None else None)
        self.turns = TurnLog()
        self.ten = TenWatch(self.log, self.cfg.ten_silence_s)
        self.rooms = RoomGoals(self.world, self.grounder, self.log)
        self.resolver = Resolver(self.cfg, self.grounder, self.rooms, self.world)
        self.errands = Errands(self.cfg, self.world, self.reply, self._send, self.now, self.resolver.step,
                               self._describe)
        self.clarify = Clarifier(self.cfg, self.grounder, self.world, self.turns, self.reply,
                                 self._dispatch, self._route, self._start)
        self.answers = Answerer(self.world, self.grounder, self.rooms, knowledge, self.reply, self.now,
                                self.clarify.ask, lambda: self.errands.task, self.log)
        self.ten_state: dict = {}  # the last /ten/status, as sent
        self._ids = itertools.count(1)
        self._conversation = False  # the utterance being handled asked to answer only (mode "conversation")
        self.pub_directive = self.create_topic_publisher("/llm/directive")
        self.pub_reply = self.create_topic_publisher("/nac/reply")
        self.create_topic_subscription("/nac/user_text", self._on_text)
        self.create_subscription(String, "/vlm/objects", lambda m: self.world.on_objects(m, self.now()))
        self.create_subscription(String, "/vlm/detections", self._on_detections)
        self.create_topic_subscription("/ten/status", self._on_status)
        self.create_topic_subscription("/odom", self._on_odom)
        self.create_topic_subscription("/map/rooms", lambda m: self.rooms.on_rooms(m.data))
        self.create_topic_subscription("/map", self._on_map)

    # ------------------------------------------------------------ the state tests and tools read
    @property
    def task(self) -> Task | None:
        """The motion task running now, or the last one."""
        return self.errands.task

    @property
    def pending(self) -> Pending | None:
        """The open question to the user, if any."""
        return self.clarify.pending

    def _on_text(self, msg: Any) -> None:
        """/nac/user_text: plain text or an envelope; anything else gets an error reply, never silence."""
        tid = f"t{next(self._ids)}"
        try:
            req = decode_request(msg, self.cfg.max_chars)
            if req.id is not None:
                self.turns.asked(tid, req.id)
            if req.error:
                self.turns.said(tid, req.text)
                return self.reply(f"Sorry, I can't use that: {req.error}.", "error", tid)
            self._watch()
            self._conversation = req.mode == "conversation"
            if req.choice is not None:
                self.clarify.choose(req.choice, tid)
            else:
                self.handle(req.text, tid)
        except Exception as e:  # a bug must cost one reply, never the node
            self.log.exception("failed on user text")
            self.reply(f"Sorry, something went wrong understanding that ({type(e).__name__}).", "error", tid)
        finally:
            self._conversation = False

    # ------------------------------------------------------------ outputs
    def reply(self, text: str, kind: str, task_id: str, **extra: Any) -> None:
        """One /nac/reply: final kinds carry the turn's directive and backend, every one its in_reply_to."""
        final = kind in FINAL_KINDS
        extra = {k: v for k, v in extra.items() if v is not None}
        rid = self.turns.asker(task_id)
        if rid is None:
            rid = self.errands.asker(task_id)
        if rid is not None:
            extra["in_reply_to"] = rid
        if final and task_id in self.turns.parsed:  # the utterance's directive, for clients and `nacbot chat`
            extra.setdefault("directive", self.turns.parsed[task_id])
            src = self.turns.sources.get(task_id) or self.cfg.backend  # which reading it was (learned or its rules)
            extra.setdefault("llm", f"LLM: {LABELS.get(src, src)}")
        if final and self.memory_log is not None:
            self.memory_log.on_turn(self.turns.utterances.get(task_id, ""), text, self.now())
        self.pub_reply.publish(json_msg({"text": text, "kind": kind, "task_id": task_id, "final": final, **extra}))

    def _send(self, d: dict) -> None:
        self.pub_directive.publish(json_msg(d))

    # ------------------------------------------------------------ dispatch
    def handle(self, text: str, tid: str) -> None:
        """Read an utterance and act on it: stop, answer the open question, ask, or dispatch."""
        d, source = self.backend.parse_with_source(text)
        d = self.grounder.known_kinds(d)  # "the telly" is a tv: searched for and grounded as one
        if not self.cfg.decompose and d.get("intent") == "sequence" and d.get("steps"):
            # ablation (Hi-Nav Table 5, no SD): the instruction is one goal, the last one it names
            d = {**d["steps"][-1], "utterance": d.get("utterance", text)}
        self.turns.read(tid, text, d, source)
        if "error" in d:
            self.reply(f"Sorry, I can't use that: {d['error']}.", "error", tid)
            return
        if d["intent"] == "stop" or d.get("halt"):  # "halt": a stop the backend was not sure of
            return self._stop(tid, unsure=d["intent"] != "stop")
        if self.clarify.answer(d, tid):
            return
        if self._conversation and d["intent"] in MOTION:  # answer only: no grounding, no question to follow
            return self._talk_only(d.get("steps") or [d], tid)
        if d.get("ask") and d["intent"] in MOTION:  # the backend's readings disagree: ask before moving
            self.clarify.ask(Pending("intend", {k: v for k, v in d.items() if k != "ask"}, tid))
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
            self.answers.locate(d, tid)
        elif it == "state":
            self.answers.state(d, tid)
        elif it == "chat" and d.get("topic") == "capabilities":
            self.reply(CAPABILITIES, "answer", tid)
        elif it == "chat":
            self.answers.chat(d.get("text") or d.get("utterance", ""), tid)
        else:
            why = d.get("refused") or d.get("reason") or "I did not understand that."
            self.reply(f"{why} {CAPABILITIES}" if "refused" not in d else why, "error", tid)

    # ------------------------------------------------------------ motion requests
    def _target_task(self, d: dict, tid: str) -> None:
        why = self.rooms.unknown_room(d)
        if why:  # "the lamp in the garage" in a building without one: say so, neither search nor move
            return self.reply(f"{why}. I did not move.", "error", tid)
        status, g = self.resolver.ground(d)
        cat = (d.get("target") or {}).get("category") or "place"
        if status == "ok":
            return self._start(Task(tid, d.get("utterance", ""), [g], [step_name(g)]), tid)
        if status in ("noroom", "whichroom"):  # a room goal that names no room, or several
            text = f"{g.reason[0].upper()}{g.reason[1:]}"
            return self.reply(text + ("?" if status == "whichroom" else ". I did not move."),
                              "clarify" if status == "whichroom" else "error", tid)
        if status == "ambiguous":
            self.clarify.ask(Pending("choose", d, tid, g.candidates, g.choices))
            return self.reply(question(cat, g.choices), "clarify", tid, choices=g.choices)
        if status == "uncertain":
            o = g.object
            self.clarify.ask(Pending("confirm", dict(d, target_id=o["id"]), tid, [o]))
            ch = [{"id": o["id"], "text": f"the {o.get('label')}", "position": o.get("position")}]
            return self.reply(f"I think I see a {o.get('label')} there, but I'm not sure. Should I go to it?",
                              "clarify", tid, choices=ch)
        if d["intent"] == "navigate" and self.cfg.search_unseen and searchable(d):
            # not in memory yet, but a thing a building has: search for it, then go (issue H)
            f = self.rooms.with_room(dict(d, intent="find"))
            return self._start(Task(tid, d.get("utterance", ""), [f], [step_name(f)]), tid,
                               ack=f"I haven't seen {phrase(d)} yet ({g.reason}); searching for it.")
        self.clarify.ask(Pending("search", d, tid))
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
        self.clarify.ask(Pending("route", d, tid, plan=plan, turns=turns))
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
        self.ten.check_idle(self.now())
        if self.ten.lost:
            return self.reply(f"I can't move now: I lost my task execution ({self.ten.lost}). "
                              "I'll take motion requests again once it reports back.", "error", tid)
        task.asker = self.turns.asker(tid)
        self.errands.start(task, ack=ack)

    def _stop(self, tid: str, unsure: bool = False) -> None:
        """Halt now. An `unsure` stop (the model read a stop the rules did not) halts all the same, but when
        nothing was running it is answered as not understood rather than "Stopped."."""
        self._send({"intent": "stop", "id": tid, "utterance": "stop"})
        busy = self.errands.busy()
        if unsure and not busy:
            return self.reply(f"I did not understand that, so I stay where I am. {CAPABILITIES}", "error", tid)
        self.clarify.clear()
        self.errands.stop()
        self.reply("Stopped." if not unsure else "I stopped, to be safe: I was not sure what you meant.", "result", tid)

    # ------------------------------------------------------------ what it sees
    def _describe(self, tid: str, final: bool = True, then: Callable[[bool, str], None] | None = None) -> None:
        """Ask /vlm/describe; one reply whatever happens (answer, or an error after describe_timeout)."""
        fut = self.call_async("/vlm/describe", {})
        answered = [False]
        kind_ok, kind_err = ("answer", "error") if final else ("progress", "progress")

        def timed_out() -> None:  # one-shot: the perception service never answered
            timer.cancel()
            if not answered[0]:
                answered[0] = True
                self.reply("I can't see right now: the perception service did not answer in time.", kind_err, tid)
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
                    extra = {"image": r["image_png_b64"]} if r.get("image_png_b64") else {}
                    self.reply(self.answers.seen_text(r), kind_ok, tid, **extra)
                    if then:
                        then(True, "")
                except Exception as e:
                    self.reply(f"I can't see right now: the perception service did not answer ({e}).", kind_err, tid)
                    if then:
                        then(False, "perception is not available")
            self.bus.call_soon(publish)
        fut.add_done_callback(done)

    # ------------------------------------------------------------ watching the TEN and perception
    def _watch(self) -> None:
        """Stop a task whose TEN went silent; say when perception is silent during a search.

        Runs on every /odom, /vlm/detections and user text (the node keeps no timer of its own, so
        it adds nothing to the bus's schedule); silence is measured in bus time from the later of
        the last /ten/status and the moment the active step was sent.
        """
        t = self.errands.active()
        if t is None:
            return
        now = self.now()
        why = self.ten.silent_since(t.sent_at, now)
        if why:
            self.ten.lose(t.task_id, why)
            return self.errands.lose_ten(why)
        self.errands.say_blind(self.world.det_heard, now)

    def _on_detections(self, msg: String) -> None:
        self.world.on_detections(msg, self.now())
        self._watch()

    def _on_odom(self, msg: Any) -> None:
        self.world.on_odom(msg)
        self._watch()  # odometry is the steady beat the TEN watch runs on

    def _on_map(self, msg: OccupancyGrid) -> None:
        self.rooms.on_map(msg)

    def _on_status(self, msg: String) -> None:
        """/ten/status (the contract's Status): the TEN is alive; the running task hears its step's state."""
        try:
            st = decode_dict(Status, msg.data)
        except PayloadError as e:
            self.log.warning("ignoring malformed /ten/status: %s", e)
            return
        now = self.now()
        self.ten.on_status(st, now)
        self.ten_state = st
        t = self.errands.task
        if self.memory_log is not None and t is not None:
            step = self.errands.step()
            self.memory_log.on_status(st, now, utterance=t.utterance, intent=str(step.get("intent", "")))
        self.errands.on_status(st, now)
