"""Route directions as plan concepts (dialogue-navigation paper, Tables I-V) and follow-up questions."""
from __future__ import annotations

import re

from agent.llm.lexicon import ORDINALS

GOALS = ("goal-F", "goal-L", "goal-R")
INTERSECTIONS = ("int-L", "int-R", "end", "elbow")
THANKS = "Got it. Thanks!"

_CUE = re.compile(
    r"\b(hallway|hall|corridor|aisle|corner|intersection|junction|crossroads?|elevator|lift|floor|"
    r"stairs|elbow|bend|make a (left|right)|take a (left|right)|hang a (left|right)|"
    r"take the (\w+ )?(left|right)|(first|second|third|fourth|next) (left|right)|"
    r"on your (left|right)|on the (left|right) side|straight ahead|you will see it|end of|"
    r"to the end|till the end|until the end|all the way|keep going|uturn|u-turn)\b")
_SPLIT = re.compile(r"\s*(?:,|\band then\b|\bthen\b|\band\b|\bafter that\b|\bafterwards\b|\buntil\b|\btill\b|\bonce\b)\s*")


def has_route_cue(text: str) -> bool:
    """True when the text talks about hallways, corners, turns at places or where a goal is."""
    return bool(_CUE.search(text))


def _turn_dir(c: str) -> str | None:
    m = re.search(r"\b(left|right)\b", c)
    if m and re.search(r"\b(turn|make|take|hang|go|bear|veer|head|swing|left|right)\b", c):
        return m.group(1)
    return None


def _ordinal(c: str) -> int:
    for w, n in ORDINALS.items():
        if re.search(rf"\b{w}\b", c) and n > 0:
            return n
    m = re.search(r"\b(\d)\s*(st|nd|rd|th)?\s*(corner|intersection|junction|left|right|turn|hallway|opening)", c)
    return int(m.group(1)) if m else 1


def clause_concepts(c: str, prev: str | None) -> list[str]:
    """Plan concepts of one clause; `prev` is the last concept so far (avoids double intersections)."""
    c = f" {c.strip()} "
    out: list[str] = []
    if re.search(r"\b(elevator|lift|stairs|staircase)\b|\b(up|down)\b.*\bfloor\b|\bfloor\b", c) and \
            re.search(r"\b(take|use|ride|go|get|floor|up|down)\b", c):
        return ["change-floor"]
    goal = None
    m = re.search(r"\b(on|to) (your|the) (left|right)( side| hand side)?\b", c)
    if m and re.search(r"\b(it|room|office|door|one|place|destination|there|will|is|see|find)\b", c) \
            and not re.search(r"\b(turn|make|take|hang)\b", c):
        goal = "goal-L" if m.group(3) == "left" else "goal-R"
    elif re.search(r"\b(straight ahead|in front of you|right there|you will see it|you will find it|"
                   r"you are there|that is it|that is all|there you are|it is there|you will be there|"
                   r"dead ahead|and stop|then stop|is it)\b", c) or re.fullmatch(r"\s*(stop|done|that is it)\s*", c):
        goal = "goal-F"
    if goal:
        return [goal]
    if re.search(r"\b(turn around|turn back|go back|head back|uturn|u-turn|turnaround|other way|come back)\b", c):
        out.append("turn-around")
        c = re.sub(r"\b(turn around|turn back|go back|head back|uturn|u-turn|turnaround|come back)\b", " ", c)
    if re.search(r"\b(around the corner|round the corner|around the bend|follow the (hall|hallway|corridor) around)\b", c) \
            and not _turn_dir(c):
        return out + ["elbow", "either"]
    straight = re.search(r"\b(straight|forward|ahead|down the|keep going|continue|go past|walk down|"
                         r"follow the|along the|all the way|to the end|through)\b", c)
    at_end = re.search(r"\b(end|dead end)\b", c)
    d = _turn_dir(c)
    if d is None:
        if straight or (at_end and re.search(r"\b(go|walk|head|drive|get|reach)\b", c)):
            out.append("forward")
            if at_end:
                out.append("end")
        elif at_end:
            out.append("end")
        return out
    if straight and re.search(r"\b(straight|forward|ahead|down|along)\b", c.split(d)[0]):
        out.append("forward")
        if at_end and c.find("end") < c.find(d):
            out.append("end")
    side = "int-L" if d == "left" else "int-R"
    if at_end:
        if "end" not in out and prev != "end":
            out.append("end")
    elif re.search(r"\b(elbow|bend|where it bends|corner turns)\b", c):
        out.append("elbow")
    else:
        n = _ordinal(c)
        if n > 1:
            out += [side, "forward"] * (n - 1)
        if not (n == 1 and prev in INTERSECTIONS):
            out.append(side)
    out.append(d)
    return out


def plan_fragment(text: str) -> list[str]:
    """Plan concepts said in `text`, in order, without the partial-plan '?' marks."""
    plan: list[str] = []
    for c in _SPLIT.split(text):
        if c and c.strip() and not _NEGATED.match(c.strip()):
            plan += clause_concepts(c, plan[-1] if plan else None)
    return plan


# A clause that says where NOT to go ("don't turn left", "not right", "it is not on the left") adds
# nothing to the plan: reading its direction word would turn the robot the way it was told not to.
_NEGATED = re.compile(r"^(?:(?:please|just|but|so|and|then|it is|it|you|that is|there is|i|we)\s+)*"
                      r"(?:do not|does not|did not|dont|never|not|no|nope|is not|isn't|should not|must not)\b")


def complete(fragment: list[str]) -> list[str]:
    """A first-turn plan: '?' where the directions stop short (no goal) or need the elevator."""
    if not fragment:
        return ["?"]
    plan = list(fragment)
    if plan[0] == "change-floor":
        plan.insert(0, "?")
    if plan[-1] not in GOALS:
        plan.append("?")
    return plan


def merge(current: list[str], fragment: list[str]) -> list[str]:
    """Fill the first '?' of `current` with `fragment` (a follow-on answer)."""
    if "?" not in current:
        return list(current)
    if not fragment:
        return list(current)
    i = current.index("?")
    if i == len(current) - 1 and fragment[-1] not in GOALS:
        fragment = fragment + ["?"]
    if i == 0 and fragment[0] == "change-floor" and len(current) > 1 and current[1] == "change-floor":
        fragment = fragment[1:] or ["?"]
    return current[:i] + fragment + current[i + 1:]


def category(plan: list[str]) -> str | None:
    """Partial-plan category of Table II (None for a complete plan)."""
    if "?" not in plan:
        return None
    if plan == ["?"]:
        return "empty"
    i = plan.index("?")
    if i + 1 < len(plan) and plan[i + 1] == "change-floor":
        return "need-elevator"
    if i == 0:
        return "need-first"
    return "need-last"


_AFTER = {"right": "turning right", "left": "turning left", "forward": "going straight",
          "turn-around": "turning around", "either": "going around the corner",
          "end": "reaching the end of the hallway", "elbow": "reaching the bend",
          "int-L": "reaching that intersection", "int-R": "reaching that intersection",
          "change-floor": "taking the elevator"}


def follow_up(plan: list[str]) -> str:
    """The follow-up question of Table IV for the plan's category, or the thanks of a complete plan."""
    cat = category(plan)
    if cat is None:
        return THANKS
    if cat == "empty":
        return "Sorry, I did not get any directions from that. How do I get there?"
    if cat == "need-elevator":
        return "How do I get to the elevator?"
    if cat == "need-first":
        return "Which direction should I start out going?"
    i = plan.index("?")
    return f"What do I do after {_AFTER.get(plan[i - 1], 'that')}?"


def usable_prefix(plan: list[str]) -> list[str]:
    """The executable part of a partial plan: concepts before the first '?' (no floor change)."""
    if "?" not in plan:
        return list(plan)
    head = plan[: plan.index("?")]
    if "change-floor" in head:
        head = head[: head.index("change-floor")]
    return head if any(c in ("forward", "left", "right", "turn-around", "either") for c in head) else []


_CMD = {("end", "left"): "end_left", ("end", "right"): "end_right", ("int-L", "forward"): "int-L_forward",
        ("int-L", "left"): "int-L_left", ("int-R", "forward"): "int-R_forward",
        ("int-R", "right"): "int-R_right", ("elbow", "left"): "elbow_left",
        ("elbow", "right"): "elbow_right", ("elbow", "either"): "elbow_either"}


def commands(plan: list[str]) -> list[str]:
    """Table V commands from a plan (adjacent intersection+direction pairs; turn-around alone)."""
    out: list[str] = []
    for i, c in enumerate(plan):
        if c == "turn-around":
            out.append("int-B_backward")
        elif c in INTERSECTIONS and i + 1 < len(plan) and (c, plan[i + 1]) in _CMD:
            out.append(_CMD[(c, plan[i + 1])])
    return out


def describe(plan: list[str]) -> str:
    """Short words for a plan ("go straight, turn right at the intersection, goal on the left")."""
    words = {"forward": "go straight", "turn-around": "turn around", "left": "turn left",
             "right": "turn right", "either": "follow the bend", "end": "to the end of the hallway",
             "int-L": "to the next left", "int-R": "to the next right", "elbow": "to the bend",
             "goal-F": "it is ahead", "goal-L": "it is on the left", "goal-R": "it is on the right",
             "change-floor": "take the elevator", "?": "…"}
    return ", ".join(words[c] for c in plan)
