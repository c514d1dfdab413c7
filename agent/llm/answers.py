"""Wording of state and locate answers: pose in the map frame and in words, object places."""
from __future__ import annotations

import math

from agent.llm import spatial
from agent.llm.objects import distance, plural, radius_of, robot_frame, room_key
from agent.core.wording import ago

CAPABILITIES = ("I can go to things I see (\"go to the red box\") and to rooms (\"go to the kitchen\"), "
                "search for things (\"find a plant\"), turn and move (\"turn left\", \"back up half a meter\"), "
                "follow hallway directions, do several steps in a row, tell you what I see, where I am and where "
                "things are, count what I have seen (\"how many chairs are in the kitchen?\"), say what is on or "
                "beside something and what colour it is, and answer questions. I have no arm, so I can't pick up, "
                "carry or open things. Say \"stop\" any time.")
_HEADINGS = ["east", "north-east", "north", "north-west", "west", "south-west", "south", "south-east"]


def ago_words(dt: float) -> str:
    """Elapsed seconds in words (agent.core.wording.ago: one wording for memory and documents)."""
    return ago(dt)


def heading_word(yaw: float) -> str:
    return _HEADINGS[int(round(yaw / (math.pi / 4))) % 8]


def nearest(objects: list[dict], xy: tuple[float, float], exclude: dict | None = None,
            max_d: float = 3.0) -> tuple[dict | None, float]:
    best, bd = None, max_d
    here = {"position": [xy[0], xy[1], 0.0]}
    for o in objects:
        if o is exclude or not isinstance(o, dict) or "position" not in o:
            continue
        d = max(0.0, distance(here, o) - radius_of(o))
        if d < bd:
            best, bd = o, d
    return best, bd


def _name(o: dict) -> str:
    attrs = [a for a in (o.get("attributes") or []) if isinstance(a, str)][:1]
    return " ".join(["the", *attrs, str(o.get("label", "thing"))])


def pose_text(pose: tuple[float, float, float] | None, objects: list[dict]) -> str:
    """'I am at (1.2, 3.4) in the map frame, facing north, in the kitchen, near the red box.'"""
    if pose is None:
        return "I don't know my position yet (no odometry received)."
    x, y, yaw = pose
    near, d = nearest(objects, (x, y))
    words = f"I am at ({x:.1f}, {y:.1f}) in the map frame, facing {heading_word(yaw)}"
    if near is not None:
        r = room_key(near.get("room"))
        if r:
            words += f", in the {r}"
        words += f", {'next to' if d < 0.8 else 'near'} {_name(near)}"
    return words + "."


def relative_words(o: dict, pose: tuple[float, float, float] | None) -> str:
    """'about 2.1 m from me, ahead and to my left'."""
    if pose is None:
        return ""
    ahead, left = robot_frame(o, pose)
    d = math.hypot(ahead, left)
    fb = "ahead" if ahead > 0.3 else ("behind me" if ahead < -0.3 else "")
    lr = "to my left" if left > 0.3 else ("to my right" if left < -0.3 else "")
    where = " and ".join(w for w in (fb, lr) if w) or "right here"
    return f"about {d:.1f} m from me, {where}"


def locate_text(o: dict, objects: list[dict], pose) -> str:
    """'The red box is in the kitchen, on the table, about 2.0 m from me, ahead and to my left.'"""
    parts = []
    r = room_key(o.get("room"))
    if r:
        parts.append(f"in the {r}")
    host, d = nearest(objects, tuple(o["position"][:2]), exclude=o, max_d=1.5)
    if host is not None and host.get("label") != o.get("label"):
        oz = float(o["position"][2]) if len(o["position"]) > 2 else 0.0
        hz = float(host["position"][2]) if len(host.get("position", [])) > 2 else 0.0
        rel = "on" if spatial.is_on(o, host) or (d < 0.05 and oz > hz + 0.2) else ("next to" if d < 0.8 else "near")
        parts.append(f"{rel} {_name(host)}")
    rw = relative_words(o, pose)
    if rw:
        parts.append(rw)
    x, y = o["position"][0], o["position"][1]
    text = f"{_name(o)[0].upper()}{_name(o)[1:]} is {', '.join(parts) or 'known to me'} (map: {x:.1f}, {y:.1f})"
    if o.get("stale"):
        text += "; I last saw it a while ago"
    if o.get("uncertain"):
        text += "; I'm not sure it really is one"
    return text + "."


def many_text(cat: str, objs: list[dict], objects: list[dict], pose) -> str:
    lines = [locate_text(o, objects, pose).rstrip(".") for o in objs[:4]]
    return f"I know {len(objs)} {plural(cat)}: " + "; ".join(lines) + "."


def perception_suffix(perception: str, text: str = "") -> str:
    """' (perception: NAME)': which perception an answer or result came from; '' when ``text`` says it."""
    tag = f"(perception: {perception})"
    return "" if tag in text else f" {tag}"
