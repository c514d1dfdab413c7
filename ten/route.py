"""Follow route directions (plan concepts, 000 Tables I and V) through hallways on the live map.

The plan becomes steps: ``turn`` (pass N openings on a side, then turn at the next:
``int-R, forward, int-R, right`` = "the second right"), ``end`` / ``elbow`` (drive
until the hallway ends, then turn), ``back`` (turn around), and a final ``goal``
(goal-F: drive to the end; goal-L/R: stop at the next opening, door or branch,
on that side). The robot drives down the hallway centre in short sub-goals,
classifies the place every cycle (:mod:`ten.places`) and decides only on a
majority of the last ``route_votes`` classifications. When the world does not
match (the hallway ends before the commanded turn) it stops and says so.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from ten.behaviour import Action, View
from ten.config import TenConfig
from ten.goals import GoalPose
from ten.places import Place, classify, dominant_axis, snap_heading
from agent.core.geometry import wrap

ORD = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}
ASK = "where should I go now?"


@dataclass
class Step:
    """One executable piece of a plan."""
    kind: str                 # turn | end | back | goal | stop | unsupported
    side: str | None = None   # left | right | either (turn / end), or the goal side: forward | left | right
    passes: int = 0           # openings on ``side`` still to drive past first
    total: int = 0            # openings to pass as planned (for messages)
    text: str = ""            # the plan words, for messages


class PlanError(ValueError):
    """A plan that cannot be executed at all (bad concepts)."""


CONCEPTS = {"forward", "turn-around", "left", "right", "either", "int-L", "int-R", "end", "elbow",
            "goal-F", "goal-L", "goal-R", "change-floor", "?"}


def plan_steps(plan: list[str]) -> list[Step]:
    """Steps of a plan; raises PlanError naming an unknown concept."""
    bad = [c for c in plan if c not in CONCEPTS]
    if bad:
        raise PlanError(f"unknown plan concept {bad[0]!r}; known: {', '.join(sorted(CONCEPTS))}")
    steps: list[Step] = []
    passes = {"left": 0, "right": 0}
    i = 0
    while i < len(plan):
        c = plan[i]
        nxt = plan[i + 1] if i + 1 < len(plan) else None
        if c in ("int-L", "int-R"):
            side = "left" if c == "int-L" else "right"
            if nxt == "forward":
                passes[side] += 1
                i += 2
                continue
            turn = nxt if nxt in ("left", "right") else side
            steps.append(Step("turn", turn, passes[turn], passes[turn], f"{c},{nxt}"))
            passes = {"left": 0, "right": 0}
            i += 2 if nxt in ("left", "right") else 1
            if nxt not in ("left", "right"):  # reach the intersection and stop there
                steps.append(Step("stop", text=c))
            continue
        if c in ("end", "elbow"):
            d = nxt if nxt in ("left", "right", "either") else None
            steps.append(Step("end", d, 0, 0, f"{c},{nxt}"))
            i += 2 if d else 1
            continue
        if c in ("left", "right", "either"):
            steps.append(Step("turn", c, passes.get(c, 0), passes.get(c, 0), c))
            passes = {"left": 0, "right": 0}
        elif c == "turn-around":
            steps.append(Step("back", text=c))
        elif c.startswith("goal-"):
            steps.append(Step("goal", {"F": "forward", "L": "left", "R": "right"}[c[-1]], text=c))
            break
        elif c == "change-floor":
            steps.append(Step("unsupported", text=c))
            break
        elif c == "?":
            break
        i += 1
    return steps


class RouteBehaviour:
    """Executes :func:`plan_steps` of a plan; see the module docstring."""

    state_name = "navigating"
    recovery_tries_field = "subgoal_recovery_tries"  # TenConfig field: recoveries per route sub-goal

    def __init__(self, plan: list[str], cfg: TenConfig):
        self.cfg = cfg
        self.plan = list(plan)
        self.steps = plan_steps(self.plan)
        if not self.steps:
            raise PlanError("the plan has no step I can drive (it needs a direction, an intersection or a goal)")
        self.n_steps = len(self.steps)
        self.heading: float | None = None
        self.votes: deque = deque(maxlen=cfg.route_votes)
        self.end_votes: deque = deque(maxlen=cfg.route_votes)
        self.passed: list[tuple[float, float]] = []   # world points of openings already driven past
        self.phase = "cruise"          # cruise | to_turn | turning | advance | facing
        self.pending: list[Action] = []
        self.leg_start: tuple[float, float] | None = None
        self.last_place: Place | None = None
        self.progress = 0.0
        self.message = "following your directions"
        self.fails = 0
        self.turns_made = 0
        self.moved_at: tuple[float, float, float] | None = None  # (t, x, y) of the last 0.3 m of motion

    # ------------------------------------------------------------ helpers
    def _pt(self, v: View, s: float, lat: float = 0.0) -> tuple[float, float]:
        h = self.heading
        return (v.pose[0] + s * math.cos(h) - lat * math.sin(h), v.pose[1] + s * math.sin(h) + lat * math.cos(h))

    def _vote(self, key) -> object | None:
        """Record one classification; return the value a majority of the last votes agree on (or None)."""
        self.votes.append(key)
        vals = [k for k in self.votes if k is not None]
        for cand in vals:
            if isinstance(cand, tuple):
                agree = [k for k in vals if isinstance(k, tuple) and math.hypot(k[0] - cand[0], k[1] - cand[1]) < 0.5]
            else:
                agree = [k for k in vals if k == cand]
            if len(agree) >= self.cfg.route_majority:
                return cand
        return None

    def _goto(self, x: float, y: float, yaw: float, msg: str = "") -> Action:
        return Action("goto", goal=GoalPose(x, y, yaw, kind="pose"), message=msg or self.message)

    def _fail(self, text: str) -> Action:
        return Action("fail", message=f"{text}; {ASK}")

    def _next_step(self) -> None:
        self.steps.pop(0)
        self.votes.clear()
        self.end_votes.clear()
        self.phase = "cruise"
        self.progress = 1.0 - len(self.steps) / max(self.n_steps, 1)

    # ------------------------------------------------------------ protocol
    def status_extra(self) -> dict:
        p = self.last_place
        return {"route": {"plan": self.plan, "step": self.steps[0].text if self.steps else None,
                          "place": list(p.types(self.cfg)) if p else None,
                          "heading": None if self.heading is None else round(self.heading, 3)}}

    def on_sub_done(self, v: View, kind: str, ok: bool, why: str = "") -> None:
        if not ok:
            self.fails += 1
            self.pending.clear()
            self.phase = "cruise"
            return
        self.fails = 0

    def tick(self, v: View) -> Action | None:
        c = self.cfg
        free = v.free()
        if self.heading is None:
            axis = dominant_axis(v.map.occupied(), v.map.resolution, v.map.origin, v.pose[0], v.pose[1])
            self.heading = snap_heading(v.pose[2], axis)
            self.leg_start = (v.pose[0], v.pose[1])
        if self.fails >= 3:
            return self._fail("I could not drive on along the hallway")
        if self.moved_at is None or math.hypot(v.pose[0] - self.moved_at[1], v.pose[1] - self.moved_at[2]) > 0.3:
            self.moved_at = (v.now, v.pose[0], v.pose[1])
        elif v.now - self.moved_at[0] > self.cfg.route_stuck_time:
            return self._fail(f"I have not been able to move for {self.cfg.route_stuck_time:.0f} s")
        if v.busy == "primitive":
            return None
        if self.pending:
            if v.busy is None:
                return self.pending.pop(0)
            return None
        if self.phase in ("to_turn", "advance", "facing", "faced"):
            if v.busy is not None:
                return None
            if self.phase == "facing":  # beside the goal: turn to face it
                self.phase = "faced"
                return Action("rotate", amount=wrap(self.face - v.pose[2]), message=self.message)
            if self.phase == "faced":
                self._next_step()
                return Action("succeed", message=self.message)
            if self.phase == "advance":
                self._next_step()
            else:  # arrived at the turn point: turn there
                return self._turn_now(v, self.turn_to)
        if not self.steps:
            return Action("succeed", message="I followed the directions I had")
        step = self.steps[0]
        place = classify(free, v.map.resolution, v.map.origin, v.pose[0], v.pose[1], self.heading, c)
        self.last_place = place
        if step.kind == "back":
            self.heading = wrap(self.heading + math.pi)
            self.steps.pop(0)
            self.votes.clear()
            self.end_votes.clear()
            self.leg_start = (v.pose[0], v.pose[1])
            return Action("rotate", amount=wrap(self.heading - v.pose[2]) or math.pi, message="turning around")
        if step.kind == "unsupported":
            return Action("fail", message="I can't change floors (I have no way to use an elevator or stairs); "
                                          "I stopped where the directions ask for it")
        if step.kind == "stop":
            self._next_step()
            return Action("succeed", message="I reached the intersection you described")
        leg = math.hypot(v.pose[0] - self.leg_start[0], v.pose[1] - self.leg_start[1])
        self.end_votes.append(place.forward < c.route_forward_min)
        at_end = sum(self.end_votes) >= c.route_majority
        end_vote = True if at_end else None
        if place.forward < c.route_forward_min and not at_end:
            return Action("wait")  # looks like the end: collect votes standing still
        if step.kind == "turn":
            return self._turn_step(v, place, step, at_end, leg)
        if step.kind == "end":
            if end_vote is None:
                return self._cruise(v, place, leg, "the end of the hallway")
            return self._at_end(v, place, step)
        # goal
        if step.side == "forward":
            if end_vote is not None:
                self._next_step()
                return Action("succeed", message="I followed your directions; it should be straight ahead")
            return self._cruise(v, place, leg, "the goal ahead")
        return self._goal_side(v, place, step, at_end, leg)

    # ------------------------------------------------------------ steps
    def _cruise(self, v: View, place: Place, leg: float, looking_for: str) -> Action | None:
        c = self.cfg
        if leg > c.route_goal_max:
            return self._fail(f"I drove {leg:.0f} m without finding {looking_for}")
        self.message = f"following your directions: driving down the hallway looking for {looking_for}"
        if v.busy == "goto" and self._carrot_ok(v):
            return None
        ahead = max(0.0, min(c.route_step, place.forward - 0.5))
        if ahead < 0.15:
            return Action("wait")
        x, y = self._pt(v, ahead, 0.5 * place.lateral)
        self.carrot = (x, y)
        return self._goto(x, y, self.heading)

    def _carrot_ok(self, v: View) -> bool:
        cx, cy = getattr(self, "carrot", (v.pose[0], v.pose[1]))
        return math.hypot(cx - v.pose[0], cy - v.pose[1]) > 0.6

    def _new_opening(self, v: View, place: Place, side: str, min_width: float, min_s: float = -0.3):
        """(world x, y, along-track s) of the nearest opening on ``side`` not yet passed, or None."""
        for s0, s1 in sorted(place.openings(side, min_width)):
            sc = (s0 + s1) / 2.0
            if sc < min_s:
                continue
            x, y = self._pt(v, sc, place.lateral)
            if any(math.hypot(x - px, y - py) < 1.0 for px, py in self.passed):
                continue
            return (x, y, sc)
        return None

    def _turn_step(self, v: View, place: Place, step: Step, at_end: bool, leg: float) -> Action | None:
        c = self.cfg
        sides = ["left", "right"] if step.side == "either" else [step.side]
        found = None
        for sd in sides:
            o = self._new_opening(v, place, sd, c.route_branch_width)
            if o is not None and (found is None or o[2] < found[0][2]):
                found = (o, sd)
        maj = self._vote((found[0][0], found[0][1]) if found else None)
        if maj is not None and found is not None:
            (x, y, sc), sd = found
            if math.hypot(x - maj[0], y - maj[1]) < 0.5:
                self.votes.clear()
                if step.passes > 0:
                    step.passes -= 1
                    self.passed.append((x, y))
                    return None
                self.passed.append((x, y))
                self.turn_to = sd
                self.phase = "to_turn"
                self.message = f"following your directions: turning {sd} here"
                return self._goto(x, y, self.heading)
        if at_end and found is None:
            word = f"{ORD.get(step.total + 1, str(step.total + 1))} {step.side}" if step.total else step.side
            if step.side == "either":
                return self._fail("The hallway ended and there was no turn")
            return self._fail(f"There was no {word} turn before the hallway ended")
        return self._cruise(v, place, leg, f"the {step.side} turn")

    def _at_end(self, v: View, place: Place, step: Step) -> Action | None:
        if step.side is None:
            self._next_step()
            return None
        sides = ["left", "right"] if step.side == "either" else [step.side]
        for sd in sides:
            if place.side_here(sd, self.cfg, reach=1.0) is not None:
                return self._turn_now(v, sd)
        if step.side == "either":
            return self._fail("At the end of the hallway there was no way to turn")
        return self._fail(f"At the end of the hallway there was no {step.side} turn")

    def _turn_now(self, v: View, side: str) -> Action:
        self.heading = wrap(self.heading + (math.pi / 2 if side == "left" else -math.pi / 2))
        self.turns_made += 1
        self.votes.clear()
        self.end_votes.clear()
        self.phase = "advance"
        self.leg_start = (v.pose[0], v.pose[1])
        x, y = self._pt(v, self.cfg.route_turn_advance)
        self.pending = [self._goto(x, y, self.heading, f"following your directions: turned {side}")]
        return Action("rotate", amount=wrap(self.heading - v.pose[2]), message=f"turning {side}")

    def _goal_side(self, v: View, place: Place, step: Step, at_end: bool, leg: float) -> Action | None:
        o = self._new_opening(v, place, step.side, 0.5, min_s=-1.0)
        maj = self._vote((o[0], o[1]) if o else None)
        if maj is not None and o is not None and math.hypot(o[0] - maj[0], o[1] - maj[1]) < 0.5:
            x, y, _ = o
            face = wrap(self.heading + (math.pi / 2 if step.side == "left" else -math.pi / 2))
            self.phase = "facing"
            self.face = face
            self.message = f"I followed your directions; it should be here on your {step.side}"
            return self._goto(x, y, face, self.message)
        if at_end and o is None:
            return self._fail(f"The hallway ended and I saw no opening on the {step.side}")
        return self._cruise(v, place, leg, f"the place on your {step.side}")
