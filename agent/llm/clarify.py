"""How the LLMNode reads an answer to its open question (which one, yes/no, route directions) and a
clarification choice sent by id: the answer never re-runs as a new command unless it is one."""
from __future__ import annotations

import re
from typing import Callable

from agent.llm import routes
from agent.llm.asking import question
from agent.llm.config import LlmConfig
from agent.llm.dialogue import Pending, choice_target, yes_no
from agent.llm.grounding import Grounder
from agent.llm.inputs import WorldView
from agent.llm.normalize import clean
from agent.llm.tasks import Task, step_name
from agent.llm.turns import ReplyFn, TurnLog


class Clarifier:
    """The one open question to the user (``pending``) and how the next utterance or choice answers it.

    A collaborator of the LLMNode (issue O): its inputs are the grounder and world view (to read "the one
    by the door"), the turn log (a choice is recorded as the turn's words), the reply function and the
    node's ways to act on an answer: ``dispatch`` a directive, continue a ``route`` dialogue, ``start`` a task.
    """

    def __init__(self, cfg: LlmConfig, grounder: Grounder, world: WorldView, turns: TurnLog, reply: ReplyFn,
                 dispatch: Callable[[dict, str], None], route: Callable[[list[str], dict, str, int], None],
                 start: Callable[[Task, str], None]):
        self.cfg = cfg
        self.grounder = grounder
        self.world = world
        self.turns = turns
        self.reply = reply
        self.dispatch = dispatch
        self.route = route
        self.start = start
        self.pending: Pending | None = None  # the open question, if any

    def ask(self, p: Pending) -> None:
        """Open a question (the caller sends it); replaces any question still open."""
        self.pending = p

    def clear(self) -> None:
        self.pending = None

    def answer(self, d: dict, tid: str) -> bool:
        """Use the utterance as the answer to the open question; False if none is open or it is a new command."""
        p = self.pending
        if p is None:
            return False
        text = d.get("utterance", "")
        yn = yes_no(text)
        if p.kind == "route":
            if d["intent"] in ("navigate", "find", "describe", "locate", "state", "sequence") or (d["intent"] == "move" and d["motion"].get("amount")):
                self.pending = None
                return False
            frag = routes.plan_fragment(clean(text).text) if text.strip() else []
            plan = routes.merge(p.plan, frag)
            turns = p.turns + 1 if plan == p.plan else 0
            self.pending = None
            self.route(plan, p.directive, tid, turns)
            return True
        if p.kind == "intend":  # "do you want me to ...?": yes runs the request, anything else is new
            self.pending = None
            if yn is None:
                return False
            if yn:
                self.dispatch(p.directive, tid)
            else:
                self.reply("Okay, I won't move.", "answer", tid)
            return True
        if p.kind in ("confirm", "search"):
            if yn is None:
                self.pending = None
                return False
            self.pending = None
            if not yn:
                self.reply("Okay, I won't go there." if p.kind == "confirm" else "Okay, I won't search.", "answer", tid)
            elif p.kind == "confirm":
                self.start(Task(tid, p.directive.get("utterance", ""), [p.directive], [step_name(p.directive)]), tid)
            else:
                fd = dict(p.directive, intent="find")
                fd.pop("target_id", None)
                self.start(Task(tid, fd.get("utterance", ""), [fd], [step_name(fd)]), tid)
            return True
        # choose among candidates
        if yn is False:
            self.pending = None
            self.reply("Okay, none of them. I'll stay here.", "answer", tid)
            return True
        cat = (p.directive.get("target") or {}).get("category") or "one"
        looks_like_answer = bool(re.search(r"\b(one|ones|first|second|third|last|left|right|by|near|next|closest|nearest)\b", text.lower())) \
            or d["intent"] in ("unknown", "chat") or (d["intent"] in ("navigate", "find") and (d.get("target") or {}).get("category") in (cat, None))
        if not looks_like_answer:
            self.pending = None
            return False
        t = choice_target(text, cat)
        g = self.grounder.ground(t, self.world.objects, self.world.pose, among=p.candidates) if t else None
        if t and t.get("ordinal") is not None and not t.get("ordinal_from"):
            n = t["ordinal"]
            g = None
            if 0 < abs(n) <= len(p.candidates):
                obj = p.candidates[n - 1 if n > 0 else n]
                return self._chosen(p, obj, tid)
        if g is not None and g.status in ("found", "uncertain"):
            return self._chosen(p, g.object, tid)
        p.turns += 1
        if p.turns >= self.cfg.max_no_progress_turns:
            self.pending = None
            self.reply(f"Sorry, I still can't tell which {cat} you mean, so I'm not moving.", "error", tid)
            return True
        self.reply("Sorry, which one? " + question(cat, p.choices), "clarify", tid, choices=p.choices)
        return True

    def choose(self, choice: str, tid: str) -> None:
        """A clarification choice by id (a page button): exactly that candidate, never re-parsed text."""
        p = self.pending
        self.turns.said(tid, f"(choice {choice[:60]})")
        if p is not None and p.kind == "intend" and choice in ("yes", "no"):
            self.pending = None
            if choice == "yes":
                return self.dispatch(p.directive, tid)
            return self.reply("Okay, I won't move.", "answer", tid)
        if p is None or p.kind not in ("choose", "confirm"):
            return self.reply("That choice is no longer open (the question was answered or replaced), "
                              "so I did not move.", "error", tid)
        obj = next((o for o in p.candidates if str(o.get("id")) == choice), None)
        if obj is None:
            return self.reply("That is not one of the choices I offered, so I did not move.", "error", tid)
        self.turns.reread(tid, {k: v for k, v in p.directive.items() if k != "target_id"})
        self._chosen(p, obj, tid)

    def _chosen(self, p: Pending, obj: dict, tid: str) -> bool:
        self.pending = None
        d = dict(p.directive, target_id=obj["id"])
        self.start(Task(tid, d.get("utterance", ""), [d], [step_name(d)]), tid)
        return True
