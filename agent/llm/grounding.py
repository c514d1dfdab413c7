"""Grounding: a directive target -> an object id of the object memory.

Reads DESIGN §3 targets and issue L's additive fields from any backend: ``room`` (filtered by the floor
plan's polygons), ``superlative`` (closest/farthest to an anchor or the robot, biggest, tallest, leftmost,
...), relations to walls, doors and windows (the floor plan when perception has none). Which labels a word
names (synonyms, MiniLM similarity) is category_words.py, a mixin of the Grounder.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from agent.core.wording import RELATIVE_SIZES, attribute_word
from agent.llm import asking, qualifiers
from agent.llm import lexicon as L
from agent.llm import spatial
from agent.llm.asking import question  # noqa: F401  (re-exported: callers ask with the grounding's choices)
from agent.llm.category_words import KNOWN_KINDS, CategoryWords  # noqa: F401  (KNOWN_KINDS: re-exported)
from agent.llm.config import LlmConfig
from agent.llm.objects import attrs_of, distance, extent_of, plural, robot_frame, room_key, xy_of
from agent.llm.rooms import WALL_WORDS, FloorPlan, seg_dist

OPENINGS = ("door", "window", "doorway", "entrance")  # in the wall between rooms: in every room they border
ON_OUTLINE_M = 0.15  # a centre this far (m) beyond its half footprint from an outline still counts in that room


@dataclass
class Grounding:
    """Result of grounding one target: status found | none | ambiguous | uncertain."""
    status: str
    object: dict | None = None
    candidates: list[dict] = field(default_factory=list)
    reason: str = ""
    choices: list[dict] = field(default_factory=list)  # [{"id","text","position"}] when ambiguous
    point: list[float] | None = None  # [x, y] for a 'between' place


class Grounder(CategoryWords):
    """Maps words to memory objects; embeddings only for words the lexicon does not know (category_words.py)."""

    def __init__(self, cfg: LlmConfig | None = None, embedder=None):
        self.cfg = cfg or LlmConfig()
        self.embedder = embedder
        self._sim_cache: dict[tuple[str, str], float] = {}
        self._pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.plan = FloorPlan(embedder=embedder)  # the /map/rooms layer (empty until use_plan)

    def use_plan(self, plan: FloorPlan) -> None:
        """Ground against this floor plan from now on (the LLMNode's /map/rooms)."""
        self.plan = plan

    # ------------------------------------------------------------ rooms
    def normalize(self, target: dict) -> dict:
        """Any backend's target in one form: a room said as relation 'in' (or near/on a room word) -> ``room``."""
        t = dict(target)
        rel = t.get("relation")
        if isinstance(rel, dict) and rel.get("type") in ("in", "near", "on"):
            acat = (rel.get("anchor") or {}).get("category")
            named = self.plan.is_room_word(acat) if self.plan else False
            if named or L.is_room(acat):
                t["room"] = t.get("room") or acat
                t["relation"] = None
        return t

    def in_room(self, cands: list[dict], room: str) -> tuple[list[dict], str]:
        """Candidates inside the named room (floor-plan polygon; the objects' own room words without one)."""
        if self.plan:
            m = self.plan.match(room)
            if not m.rooms:
                return [], f"I don't know a room called {room!r}; the rooms I know are {', '.join(self.plan.names())}"
            want = {id(r) for r in m.rooms}
            return [c for c in cands if any(id(r) in want for r in self.rooms_of(c))], ""
        want = set(room_key(room).split())  # "the office" is any office_*; "office a" only office_a
        return [c for c in cands if want and want <= set(room_key(c.get("room")).split())], ""

    def openings_of_room(self, cands: list[dict], room: str) -> list[dict]:
        """Of several doors or windows in a named room, those that open onto that room alone: "the door in the
        hallway" is not the one between the hallway and the bedroom (the bedroom door) when another one opens
        only onto the hallway; candidates unchanged when none or all do, or without a floor plan."""
        if not self.plan or not all(str(c.get("label") or c.get("category") or "").lower() in OPENINGS for c in cands):
            return cands
        want = {id(r) for r in self.plan.match(room).rooms}
        only = [c for c in cands if all(id(r) in want for r in self.rooms_of(c))]
        return only if 0 < len(only) < len(cands) else cands

    def rooms_of(self, o: dict) -> list:
        """The floor-plan rooms an object is in: the room holding its centre; a door or window (and anything
        whose centre lies on or just outside every outline: a thing against a wall, a noisy estimate) is in
        every room its footprint overlaps, else in the room nearest its centre."""
        x, y = xy_of(o)
        inside = [r for r in self.plan.rooms if r.contains(x, y)]
        opening = str(o.get("label") or o.get("category") or "").lower() in OPENINGS
        if inside and not opening:
            return inside
        reach = 0.5 * min(extent_of(o)) + ON_OUTLINE_M  # the depth of its footprint (an opening: through the wall)
        dist = [(min(seg_dist(x, y, a, b) for a, b in r.edges()), i) for i, r in enumerate(self.plan.rooms)]
        near = [self.plan.rooms[i] for d, i in dist if d <= reach]
        out = inside + [r for r in near if r not in inside]
        if out or not dist:
            return out
        return [self.plan.rooms[min(dist)[1]]]

    # ------------------------------------------------------------ main
    def ground(self, target: dict | None, objects: list[dict],
               pose: tuple[float, float, float] | None = None, among: list[dict] | None = None) -> Grounding:
        """Resolve a DESIGN target against the object memory (optionally only `among` these candidates)."""
        pose = pose or (0.0, 0.0, 0.0)
        self._pose = pose  # what "the left-hand door" of an anchor is left of
        if not isinstance(target, dict):
            return Grounding("none", reason="there was no object in that request")
        objects = [o for o in objects if isinstance(o, dict) and o.get("id") is not None]
        target = self.normalize(target)
        rel = target.get("relation")
        cat = target.get("category")
        room = target.get("room")
        if cat is None:
            return self._place(target, objects, rel)
        labels = {str(o.get("label", "")).lower() for o in objects}
        split = None if room or str(cat).lower() in labels else self._room_compound(str(cat), labels)
        if split is not None:  # "the kitchen window", "the bathroom sink": a thing of that room, if it has one
            g = self.ground({**target, "category": split[0], "room": split[1]}, objects, pose, among)
            if g.status != "none" or self.plan or not self.labels_for(cat, labels):
                return g  # with a floor plan the room is certain: not some other room's sink
        elif not room and str(cat).lower() not in labels:
            unseen = self.room_compound_target(target, objects)
            if unseen is not None:  # "the kitchen sink", no sink seen: never the whole name by similarity (a counter)
                return Grounding("none", reason=f"I haven't seen a {unseen['category']} in the {unseen['room']}")
        if not self.labels_for(cat, labels):
            kind = self.kind_of(cat)  # "the telly": a tv, if one is known; else said honestly as asked
            if kind and kind != str(cat).lower() and self.labels_for(kind, labels):
                return self.ground({**target, "category": kind}, objects, pose, among)
            return Grounding("none", reason=f"I don't know of any {cat} here")
        cands = self._match({"category": cat, "attributes": []}, objects)
        if among is not None:
            keep = {o.get("id") for o in among}
            cands = [o for o in cands if o.get("id") in keep]
        if room:
            cands, why = self.in_room(cands, room)
            if not cands:
                return Grounding("none", reason=why or f"I haven't seen a {cat} in the {room}")
        quals = [a for a in target.get("attributes") or [] if qualifiers.is_qualifier(a)]
        # one spelling per word, as the entries' (a reading may say "wood", "big", "metallic")
        said = [a if a in quals else attribute_word(a) for a in target.get("attributes") or []]
        for a in said:
            if a in RELATIVE_SIZES or a in quals:  # "the east window": where, not what
                continue
            kept = [o for o in cands if a in attrs_of(o)]
            if not kept:
                n = len(cands)
                return Grounding("none", reason=f"I see {n} {plural(cat) if n != 1 else cat} but no {a} one")
            cands = kept
        if rel:
            cands, why = self._relation(cands, rel, objects, pose)
            if not cands:
                return Grounding("none", reason=why)
        for a in said:
            if a in RELATIVE_SIZES and len(cands) > 1:
                cands = self._size(cands, a)
        cands = qualifiers.pick(cands, quals, pose)
        if room and len(cands) > 1:
            cands = self.openings_of_room(cands, room)
        sup = target.get("superlative")
        if isinstance(sup, dict) and sup.get("kind"):
            cands, why = self.superlative(cands, sup, objects, pose)
            if not cands:
                return Grounding("none", reason=why)
        if target.get("ordinal") is not None:
            n = int(target["ordinal"])
            cands = self._order(cands, target.get("ordinal_from") or "left", pose)
            if abs(n) > len(cands) or n == 0:
                return Grounding("none", reason=f"I only know {len(cands)} {plural(cat) if len(cands) != 1 else cat}")
            cands = [cands[n - 1 if n > 0 else n]]
        return self._finish(cat, cands, objects, pose)

    def room_compound_target(self, target: dict | None, objects: list[dict]) -> dict | None:
        """'the kitchen sink' with no sink seen: the sink in the kitchen (a target to search that room for),
        when the first words name a room and the rest a known category; None when the name is seen whole, is
        no such compound, or already has a room."""
        if not isinstance(target, dict) or target.get("room") or not isinstance(target.get("category"), str):
            return None
        cat = target["category"].lower()
        labels = {str(o.get("label", "")).lower() for o in objects if isinstance(o, dict)}
        if cat in labels:
            return None
        ws = cat.split()
        for k in range(len(ws) - 1, 0, -1):
            pre, rest = " ".join(ws[:k]), " ".join(ws[k:])
            if (rest in L.CATEGORIES or rest in L.SYNONYMS) and \
                    (self.plan.is_room_word(pre) if self.plan else L.is_room(pre)):
                return {**target, "category": rest, "room": pre}
        return None

    def _room_compound(self, cat: str, labels: set[str]) -> tuple[str, str] | None:
        """(thing, room) of a name whose first words name a room and whose rest names a known thing ('kitchen
        window' -> window in the kitchen); None for any other name."""
        ws = cat.lower().split()
        for k in range(len(ws) - 1, 0, -1):
            pre, rest = " ".join(ws[:k]), " ".join(ws[k:])
            if (self.plan.is_room_word(pre) if self.plan else L.is_room(pre)) and self.labels_for(rest, labels):
                return rest, pre
        return None

    def _finish(self, cat: str, cands: list[dict], objects: list[dict], pose) -> Grounding:
        if not cands:
            return Grounding("none", reason=f"I don't see a {cat} like that")
        if len(cands) == 1:
            o = cands[0]
            return Grounding("uncertain" if o.get("uncertain") else "found", o, cands)
        cands = self._order(cands, "left", pose)
        return Grounding("ambiguous", None, cands, reason=f"I know {len(cands)} {plural(cat)}",
                         choices=self.choices(cat, cands, objects))

    # ------------------------------------------------------------ pieces
    def _place(self, target, objects, rel) -> Grounding:
        if not rel or rel.get("type") != "between":
            return Grounding("none", reason="I need an object to go to")
        pts = []
        for a in rel.get("anchors") or []:
            m = self._match(a, objects)
            if not m:
                return Grounding("none", reason=f"I don't know where the {a.get('category')} is")
            pts.append(m[0])
        if len(pts) == 2 and pts[0] is pts[1]:
            return Grounding("none", reason="I need two different things to go between")
        (x0, y0), (x1, y1) = xy_of(pts[0]), xy_of(pts[1])
        return Grounding("found", None, [], point=[(x0 + x1) / 2, (y0 + y1) / 2])

    def _relation(self, cands, rel, objects, pose) -> tuple[list[dict], str]:
        rtype = rel.get("type")
        if rtype == "between":
            anchors = [self._match(a, objects) for a in rel.get("anchors") or []]
            if len(anchors) != 2 or not all(anchors):
                return [], "I don't know where both of those things are"
            a, b = anchors[0][0], anchors[1][0]
            mid = {"position": [(xy_of(a)[0] + xy_of(b)[0]) / 2, (xy_of(a)[1] + xy_of(b)[1]) / 2, 0]}
            kept = [c for c in cands if distance(c, mid) <= max(1.0, 0.6 * distance(a, b))]
            return sorted(kept, key=lambda c: distance(c, mid))[:1], "nothing like that is between them"
        anchor = rel.get("anchor") or {}
        acat = anchor.get("category") or ""
        room = room_key(acat)
        rooms = {room_key(o.get("room")) for o in objects}
        if rtype in ("in", "near", "on") and not self.plan and (L.is_room(acat) or room in rooms):
            return self.in_room(cands, acat)[0], f"I don't know of one in the {acat}"
        near_max = self.cfg.near_max_m
        scored: list[tuple[float, dict]] = []
        if acat in WALL_WORDS:
            walls = self.plan.walls()
            if not walls:
                return [], "I have no floor plan, so I don't know where the walls are"
            scored = [(d, c) for c in cands if (d := spatial.wall_distance(c, walls)) <= near_max]
        else:
            anchors = self.anchors(anchor, objects, cands)
            if not anchors:
                return [], f"I don't know where the {acat} is"
            for c in cands:
                ds = [d for a in anchors if (d := spatial.relation_distance(c, a, rtype, pose, near_max)) is not None]
                if ds:
                    scored.append((min(ds), c))
        if not scored:
            return [], f"I don't see one {rtype.replace('_', ' ')} the {acat}"
        scored.sort(key=lambda t: t[0])
        if len(scored) == 1 or scored[0][0] + 0.05 < self.cfg.relation_margin * scored[1][0]:
            return [scored[0][1]], ""
        return [c for d, c in scored if d <= scored[0][0] / self.cfg.relation_margin + 0.05], ""

    def anchors(self, anchor: dict, objects: list[dict], cands: list[dict]) -> list[dict]:
        """The objects an anchor names (not the candidates themselves); doors and windows from the floor
        plan when perception has none; the anchor's own room filters it."""
        found = [o for o in self._match(anchor, objects) if not any(o is c for c in cands)]
        acat = str(anchor.get("category") or "").lower()
        kind = L.SYNONYMS.get(acat, acat)
        if self.plan and kind in ("door", "window"):  # structure: every one the floor plan has, seen or not
            seen = {o.get("id") for o in found}
            found += [o for o in self.plan.openings(kind) if o["id"] not in seen
                      and all(distance(o, f) > 0.5 for f in found)]
        if anchor.get("room") and found:
            found = self.in_room(found, anchor["room"])[0]
        return qualifiers.pick(found, [a for a in anchor.get("attributes") or [] if qualifiers.is_qualifier(a)],
                               self._pose)

    def superlative(self, cands: list[dict], sup: dict, objects: list[dict], pose) -> tuple[list[dict], str]:
        """The one candidate a superlative picks ('the chair closest to the window', 'the biggest box')."""
        from agent.llm.superlatives import pick
        return pick(self, cands, sup, objects, pose)

    def _size(self, cands, word) -> list[dict]:
        def vol(o):
            s = o.get("size") or [0.3, 0.3, 0.3]
            return float(s[2]) if word in ("tall", "short") else float(s[0]) * float(s[1]) * float(s[2])
        big = word in ("large", "tall")
        ranked = sorted(cands, key=vol, reverse=big)
        a, b = vol(ranked[0]), vol(ranked[1])
        ratio = (a / b if big else b / a) if min(a, b) > 0 else 2.0
        return [ranked[0]] if ratio >= self.cfg.size_margin else ranked[:2]

    def _order(self, cands, frm: str, pose) -> list[dict]:
        if frm in ("near", "far"):
            key = lambda o: math.hypot(xy_of(o)[0] - pose[0], xy_of(o)[1] - pose[1])
            return sorted(cands, key=key, reverse=(frm == "far"))
        def bearing(o):
            ahead, left = robot_frame(o, pose)
            return math.atan2(left, ahead)
        return sorted(cands, key=bearing, reverse=(frm == "left"))

    # ------------------------------------------------------------ asking back
    def choices(self, cat: str, cands: list[dict], objects: list[dict]) -> list[dict]:
        """What tells each candidate apart (agent.llm.asking), with this grounder's floor plan."""
        return asking.choices(cat, cands, objects, self.plan)


def searchable(d: dict) -> bool:
    """A known object category (optionally in a named room, or placed by a thing: "the book on the white
    desk"): worth exploring for when unseen. The head noun is what is searched for; the anchor only places it
    (the search looks for a book, not a desk). A place between two things is not an object to search for."""
    t = d.get("target") or {}
    cat = t.get("category")
    word = str(cat or "").replace("_", " ")  # "trash_can" as labels spell it
    known = any(w in L.CATEGORIES or w in L.SYNONYMS or w in L.COMPOUND_CATEGORIES for w in (cat, word))
    rel = t.get("relation") or {}
    placed = rel.get("type") not in (None, "between") and bool((rel.get("anchor") or {}).get("category"))
    return bool(cat) and known and cat not in L.UNSEARCHABLE and (not rel or placed)


def phrase(d: dict) -> str:
    """'a red box': the target in words, for replies."""
    t = d.get("target") or {}
    return "a " + " ".join([*t.get("attributes", []), t.get("category") or "thing"])
