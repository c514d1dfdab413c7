"""Task bookkeeping and its words: one utterance's motion task, run step by step on the TEN's results."""
from __future__ import annotations

from dataclasses import dataclass, field

from agent.core.payloads import TERMINAL_STATES

TERMINAL = TERMINAL_STATES


@dataclass
class Task:
    """A motion task: one directive, or a sequence whose next step starts on the previous step's result."""
    task_id: str
    utterance: str
    steps: list[dict]
    names: list[str]  # words for each step ("the red box", "turn left")
    index: int = 0
    active_id: str | None = None  # directive id the TEN is working on
    state: str = "pending"
    progress: float | None = None
    message: str = ""
    done: bool = False
    history: list[str] = field(default_factory=list)
    asker: str | int | None = None  # request id of the utterance that started it: its replies' in_reply_to
    sent_at: float = 0.0  # s bus time the active step's directive went to the TEN (silence is measured from it)
    blind_said: bool = False  # "perception is silent" already said for this silence (said once, not per check)
    failed: dict[int, str] = field(default_factory=dict)  # step index -> why it failed (the errand went on)
    skipped: dict[int, int] = field(default_factory=dict)  # step index -> the failed step it needed

    @property
    def is_sequence(self) -> bool:
        return len(self.steps) > 1

    def step_id(self) -> str:
        return self.task_id if not self.is_sequence else f"{self.task_id}.{self.index + 1}"

    def describe(self) -> str:
        """'going to the red box (step 2 of 3)'."""
        if self.done:
            return f"finished: {self.utterance}"
        name = self.names[self.index] if self.index < len(self.names) else "my task"
        s = f"{name}"
        if self.is_sequence:
            s += f" (step {self.index + 1} of {len(self.steps)})"
        if self.progress is not None:
            try:
                s += f", {float(self.progress) * 100:.0f} % done" if float(self.progress) <= 1 else f", progress {self.progress}"
            except (TypeError, ValueError):
                pass
        if self.state not in ("pending", ""):
            s += f" [{self.state}]"
        return s


def step_name(d: dict) -> str:
    """Words for a directive: 'go to the red box', 'turn left 90 degrees'."""
    it = d.get("intent")
    if it in ("navigate", "find"):
        t = d.get("target") or {}
        cat = t.get("category")
        if cat == "room" and t.get("room"):
            return ("go to the " if it == "navigate" else "find the ") + str(t["room"])
        if cat is None:
            anchors = [a.get("category") for a in (t.get("relation") or {}).get("anchors", [])]
            return "go between the " + " and the ".join(anchors)
        words = " ".join(["the", *(t.get("attributes") or []), cat])
        side = {"behind": "go behind ", "in_front_of": "go in front of ", "left_of": "go to the left of ",
                "right_of": "go to the right of "}.get(t.get("side")) if it == "navigate" else None
        return side + words if side else ("go to " if it == "navigate" else "find ") + words
    if it == "move":
        m = d.get("motion") or {}
        verb = {"rotate": "turn", "forward": "move forward", "backward": "back up"}[m.get("kind", "rotate")]
        s = verb + (f" {m['direction']}" if m.get("direction") else (" around" if m.get("kind") == "rotate" else ""))
        if m.get("amount") is not None:
            s += f" {m['amount']:g} {'degrees' if m.get('unit') == 'deg' else 'm'}"
            if d.get("vague_amount"):  # "a bit": say the default used
                s += f" (my small default for \"{d['vague_amount']}\")"
        return s
    if it == "route":
        return "follow your directions"
    if it == "describe":
        return "tell you what I see"
    return it or "step"


def ack_text(t: Task, s: dict) -> str:
    """'Going to the red box.' / 'Step 2 of 3: Okay, I'll turn left.': the reply when a step is sent."""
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


def fail_text(t: Task, why: str) -> str:
    """The result when a one-step task fails, or a sequence is stopped (its step canceled)."""
    step = t.steps[t.index] if t.index < len(t.steps) else {}
    whole = why.strip().endswith((".", "?", "!")) and len(why.split()) > 4
    if step.get("intent") in ("find", "route") and whole and not t.is_sequence:
        return why.strip()  # the TEN's own sentence ("I searched the whole floor ...") says it best
    if t.is_sequence:
        return f"Step {t.index + 1} of {len(t.steps)} ({t.names[t.index]}) failed: {why}. I stopped the sequence."
    return f"I could not {t.names[t.index]}: {why}."


def done_text(t: Task) -> str:
    """The result when every step succeeded: 'I reached the red box.', 'All 3 steps done: ...'."""
    if not t.is_sequence:
        s = t.steps[0]
        if s["intent"] == "navigate" and (s.get("target") or {}).get("side"):
            return f"Done: I am {step_name(s)[3:]}."
        if s["intent"] in ("navigate", "find"):
            return f"I reached {step_name(s).split(' ', 2)[-1] if s['intent'] == 'navigate' else step_name(s)[5:]}."
        return f"Done: I {'followed your directions' if s['intent'] == 'route' else t.names[0].replace('back up', 'backed up').replace('turn', 'turned').replace('move', 'moved')}."
    return f"All {len(t.steps)} steps done: " + "; ".join(t.history) + "."


def _why(why: str) -> str:
    return why.strip().rstrip(".")


def step_failed_text(t: Task, why: str) -> str:
    """'Step 2 of 3 (go to the garage) failed: ...; I'll go on with the next step.' (progress)."""
    return (f"Step {t.index + 1} of {len(t.steps)} ({t.names[t.index]}) failed: {_why(why)}. "
            "I'll go on with the next step.")


def skipped_text(t: Task, needed: int) -> str:
    """'Step 3 of 4 (turn around) skipped: it needs step 2 (go to the garage), which did not work.'"""
    return (f"Step {t.index + 1} of {len(t.steps)} ({t.names[t.index]}) skipped: it needs step {needed + 1} "
            f"({t.names[needed]}), which did not work.")


def outcome_text(t: Task) -> str:
    """The result of an errand in which some step failed: what was done, what failed and why, what was skipped."""
    n = len(t.steps)
    done = len(t.history)
    head = f"{done} of {n} steps done: " + "; ".join(t.history) + "." if done else f"None of the {n} steps worked."
    failed = [f"step {i + 1} ({t.names[i]}) failed: {_why(w)}" for i, w in sorted(t.failed.items())]
    skipped = [f"step {i + 1} ({t.names[i]}) was skipped, as it needs step {j + 1}"
               for i, j in sorted(t.skipped.items())]
    rest = "; ".join(failed + skipped)
    return f"{head} {rest[0].upper()}{rest[1:]}."
