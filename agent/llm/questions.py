"""Questions about the world answered from object memory, honest about what has not been seen.

count ("how many chairs are in the kitchen?"), property (colour, material, size), placement ("what is on
the counter?", "what is beside the chair?") and exists ("is there a sink in the kitchen?"). Each answer
says what it rests on: the objects seen so far, and how much of the room or building has been looked at.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from agent.llm import lexicon as L
from agent.llm import spatial
from agent.llm.answers import heading_word
from agent.llm.grounding import Grounder
from agent.llm.objects import attrs_of, plural
from agent.llm.rooms import FloorPlan, seen_fraction

BESIDE_MAX = 1.0  # m, gap within which a thing is "beside"/"next to" another in an answer
LIST_MAX = 6  # objects named in one answer


@dataclass
class World:
    """What an answer may use: remembered objects, the robot's pose, the floor plan and the map."""
    objects: list[dict]
    pose: tuple[float, float, float] | None
    plan: FloorPlan
    grid: object = None  # rooms.grid_from_msg(...) of the TEN's /map, or None
    visited: frozenset = frozenset()  # room names the robot has been in


def name(o: dict) -> str:
    """'the red chair' (one attribute at most)."""
    attrs = [a for a in (o.get("attributes") or []) if isinstance(a, str)][:1]
    return " ".join(["the", *attrs, str(o.get("label", "thing"))])


def a_name(o: dict) -> str:
    n = name(o)[4:]
    return ("an " if n[:1] in "aeiou" else "a ") + n


def listing(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def coverage_words(w: World, room: str | None) -> str:
    """' (I have only seen about 40 % of the kitchen, so there may be more)' or ''."""
    if w.grid is None and not w.visited:
        return ""  # no map yet: nothing to say how much was looked at
    if room and w.plan:
        rooms = w.plan.match(room).rooms
        if not rooms:
            return ""
        names = {r.name for r in rooms}
        fr = [f for f in (seen_fraction(r, w.grid) for r in rooms) if f is not None]
        if not (names & w.visited) and (not fr or max(fr) < 0.05):
            return f"; I have not been in the {rooms[0].name} yet, so there may be some I haven't seen"
        if fr and min(fr) < 0.9:
            return f"; I have only seen about {100 * min(fr):.0f} % of the {rooms[0].name}, so there may be more"
        return ""
    if w.plan and w.grid is not None:
        fr = [f for f in (seen_fraction(r, w.grid) for r in w.plan.rooms) if f is not None]
        if fr and min(fr) < 0.9:
            return "; there may be more in parts of the building I haven't seen"
    return ""


def _where(room: str | None) -> str:
    return f" in the {room}" if room else ""


def _matching(g: Grounder, target: dict, w: World) -> tuple[list[dict], str | None, str]:
    """All remembered objects the target describes (category, attributes, room, relation); no asking back."""
    t = g.normalize(target)
    room = t.get("room")
    cat = t.get("category") or "thing"
    labels = {str(o.get("label", "")).lower() for o in w.objects}
    if not g.labels_for(cat, labels):
        return [], room, ""
    cands = g._match({"category": cat, "attributes": [a for a in t.get("attributes") or []
                                                      if a not in ("large", "small", "tall", "short")]}, w.objects)
    why = ""
    if room:
        cands, why = g.in_room(cands, room)
    pose = w.pose or (0.0, 0.0, 0.0)
    if t.get("relation") and cands:
        cands, why = g._relation(cands, t["relation"], w.objects, pose)
    if isinstance(t.get("superlative"), dict) and t["superlative"].get("kind") and cands:
        cands, why = g.superlative(cands, t["superlative"], w.objects, pose)
    if t.get("ordinal") is not None and cands:
        n = int(t["ordinal"])
        ordered = g._order(cands, t.get("ordinal_from") or "left", pose)
        cands = [ordered[n - 1 if n > 0 else n]] if 0 < abs(n) <= len(ordered) else []
    return cands, room, why


def count(g: Grounder, target: dict, w: World) -> str:
    """'I have seen 2 chairs in the kitchen so far.'"""
    cands, room, why = _matching(g, target, w)
    cat = (target.get("category") or "thing")
    if why.startswith("I don't know a room"):
        return why + "."
    n = len(cands)
    noun = cat if n == 1 else plural(cat)
    head = f"I have seen {n} {noun}{_where(room)} so far" if n else f"I haven't seen any {plural(cat)}{_where(room)}"
    return head + coverage_words(w, room) + "."


def exists(g: Grounder, target: dict, w: World) -> str:
    """'Yes, I have seen a sink in the kitchen (map: 7.1, 2.0).' / 'I haven't seen one ...'"""
    cands, room, why = _matching(g, target, w)
    cat = target.get("category") or "thing"
    if why.startswith("I don't know a room"):
        return why + "."
    if cands:
        o = cands[0]
        more = f" ({len(cands)} in all)" if len(cands) > 1 else ""
        return f"Yes, I have seen {a_name(o)}{_where(room)}{more} (map: {o['position'][0]:.1f}, {o['position'][1]:.1f})."
    art = "an" if cat[:1] in "aeiou" else "a"
    return f"I haven't seen {art} {cat}{_where(room)}" + coverage_words(w, room) + "."


def _size_words(o: dict) -> str:
    s = o.get("size")
    if not s or len(s) < 3:
        return "I don't know its size"
    return f"about {float(s[0]):.1f} × {float(s[1]):.1f} m and {float(s[2]):.1f} m tall"


def property_of(o: dict, prop: str) -> str:
    """'red', 'wooden', 'about 0.5 × 0.5 m and 0.9 m tall', or a sentence saying it is not known."""
    attrs = attrs_of(o)
    if prop == "colour":
        cs = sorted(a for a in attrs if a in L.COLOURS)
        return " and ".join(cs) if cs else ""
    if prop == "material":
        ms = sorted(a for a in attrs if a in set(L.MATERIALS.values()))
        return " and ".join(ms) if ms else ""
    return _size_words(o)


def properties(g: Grounder, target: dict, prop: str, w: World) -> str:
    """'The armchair is red (from what my perception reported).'"""
    cands, room, why = _matching(g, target, w)
    cat = target.get("category") or "thing"
    prop = {"color": "colour"}.get(prop, prop or "colour")
    if not cands:
        return (why + ".") if why.startswith("I don't know a room") else \
            f"I haven't seen {'an' if cat[:1] in 'aeiou' else 'a'} {cat}{_where(room)}, so I can't tell its {prop}."
    parts = []
    for o in cands[:4]:
        v = property_of(o, prop)
        where = f" at ({o['position'][0]:.1f}, {o['position'][1]:.1f})" if len(cands) > 1 else ""
        if prop == "size":
            parts.append(f"{name(o)[0].upper()}{name(o)[1:]}{where} is {v}")
        elif v:
            parts.append(f"The {o.get('label')}{where} is {v}")
        else:
            parts.append(f"I don't know the {prop} of the {o.get('label')}{where}: my perception reported none")
    head = f"I know {len(cands)} {plural(cat)}{_where(room)}. " if len(cands) > 1 else ""
    sup = (target.get("superlative") or {}).get("kind")
    if sup and len(cands) == 1:  # "which box is the biggest?": say which one first
        o = cands[0]
        r = w.plan.of(o) if w.plan else None
        head = (f"The {sup} {cat} is {name(o)}{' in the ' + r.name if r else ''} "
                f"(map: {o['position'][0]:.1f}, {o['position'][1]:.1f}). ")
    parts = parts[:1] + [p[0].lower() + p[1:] if p.startswith("The ") else p for p in parts[1:]]
    return head + "; ".join(parts) + " (from what I have seen)."


def placement(g: Grounder, anchor_t: dict, rtype: str, w: World) -> str:
    """'On the counter I have seen a cup and a book.' / 'Beside the chair: a plant and a box.'"""
    t = g.normalize(anchor_t)
    acat = t.get("category") or "thing"
    anchors, room, why = _matching(g, {k: v for k, v in t.items() if k != "relation"}, w)
    if not anchors:
        if why.startswith("I don't know a room"):
            return why + "."
        return f"I haven't seen {'an' if acat[:1] in 'aeiou' else 'a'} {acat}{_where(room)}, so I can't say what is {rtype.replace('_', ' ')} it."
    pose = w.pose or (0.0, 0.0, 0.0)
    word = {"on": "on", "under": "under", "next_to": "beside", "near": "near", "left_of": "left of",
            "right_of": "right of", "in_front_of": "in front of", "behind": "behind", "in": "in"}.get(rtype, rtype)
    lim = BESIDE_MAX if rtype in ("next_to", "near", "in") else g.cfg.near_max_m
    rt = "near" if rtype == "in" else rtype
    lines = []
    labels = [g.choices(acat, anchors, w.objects)[i]["text"] for i in range(len(anchors))] if len(anchors) > 1 else [name(anchors[0])]
    for a, lab in list(zip(anchors, labels))[:3]:
        hits = sorted(((d, o) for o in w.objects if o is not a and o.get("id") != a.get("id")
                       and (d := spatial.relation_distance(o, a, rt, pose, lim)) is not None), key=lambda x: x[0])
        if rt in spatial.SIDE_RELATIONS:  # the cup on the table beside the chair: the table is what is beside it
            hits = [(d, o) for d, o in hits if not any(spatial.is_on(o, h) for _, h in hits)]
        found = [a_name(o) for _, o in hits[:LIST_MAX]]
        lines.append(f"{word} {lab}: {listing(found)}" if found else f"nothing that I have seen is {word} {lab}")
    text = "; ".join(lines)
    head = f"I know {len(anchors)} {plural(acat)}. " if len(anchors) > 1 else ""
    return head + text[0].upper() + text[1:] + " (from what I have seen)."


def room_contents(g: Grounder, room: str, w: World) -> str:
    """'In the kitchen I have seen a table, 2 chairs and a red box (I have only seen about 60 % of it).'"""
    rooms = w.plan.match(room).rooms if w.plan else []
    if not rooms:
        known = f"; the rooms I know are {', '.join(w.plan.names())}" if w.plan else ""
        return f"I don't know a room called \"{room}\"{known}."
    inside = [o for o in w.objects if any(r.contains(*spatial.xy(o)) for r in rooms)
              and str(o.get("label")) not in spatial.STRUCTURE]
    if not inside:
        return f"I haven't seen anything in the {rooms[0].name}" + coverage_words(w, room) + "."
    by: dict[str, int] = {}
    for o in inside:
        by[str(o.get("label"))] = by.get(str(o.get("label")), 0) + 1
    items = [f"{n} {plural(lab)}" if n > 1 else ("an " if lab[:1] in "aeiou" else "a ") + lab
             for lab, n in sorted(by.items(), key=lambda kv: (-kv[1], kv[0]))]
    return f"In the {rooms[0].name} I have seen {listing(items[:8])}" + coverage_words(w, room) + "."


def where_room(room: str, w: World) -> str:
    """'The kitchen is east of me, about 5.2 m away (map: 8.0, 2.5); I am in the living room.'"""
    rooms = w.plan.match(room).rooms if w.plan else []
    if not rooms:
        known = f" The rooms I know are {', '.join(w.plan.names())}." if w.plan else " I have no floor plan."
        return f"I don't know a room called \"{room}\".{known}"
    r = rooms[0]
    cx, cy = float(r.polygon[:, 0].mean()), float(r.polygon[:, 1].mean())
    here = w.plan.at(w.pose[0], w.pose[1]) if w.pose else None
    if here is not None and here.name == r.name:
        return f"I am in the {r.name} now (its centre is at map {cx:.1f}, {cy:.1f})."
    where = ""
    if w.pose:
        d = math.hypot(cx - w.pose[0], cy - w.pose[1])
        where = f" {heading_word(math.atan2(cy - w.pose[1], cx - w.pose[0]))} of me, about {d:.1f} m away"
    tail = f"; I am in the {here.name}" if here is not None else ""
    return f"The {r.name} is{where} (map: {cx:.1f}, {cy:.1f}){tail}. Say \"go to the {r.name}\" and I'll go there."
