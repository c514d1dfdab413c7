"""The LLMNode's use of the floor plan: rooms as goals, rooms on directives, questions answered from memory.

A collaborator of the LLMNode (issue O): it holds the floor plan of ``/map/rooms`` and the TEN's ``/map``
(both handed in by the node's subscriptions) and gives ``room_goal`` (a free point well inside a named
room, sent as ``target_point``), ``side_goal``, ``with_room`` (the room's name and outline on a directive,
so the TEN's search can prefer it) and ``question_text``. It reads the world view and never moves the robot.
"""
from __future__ import annotations

import logging
import math
from typing import Any

from agent.core.msgs import OccupancyGrid
from agent.core.payloads import Room as RoomEntry
from agent.llm import lexicon as L
from agent.llm import questions as Q
from agent.llm.answers import perception_suffix
from agent.llm.grounding import Grounder, Grounding, searchable
from agent.llm.inputs import WorldView, decode_entries
from agent.llm.places import SIDES, side_point
from agent.llm.rooms import FloorPlan, Room, goal_point, grid_from_msg


class RoomGoals:
    """Floor plan in, room goals and world questions out (never motion by itself)."""

    def __init__(self, world: WorldView, grounder: Grounder, log: logging.Logger):
        self.world = world
        self.grounder = grounder  # grounds "the X" beside a room goal and answers questions
        self.log = log
        self.plan: FloorPlan = grounder.plan  # the /map/rooms layer (empty until it arrives)
        self._map_msg: OccupancyGrid | None = None  # newest /map, converted only when needed
        self._grid: Any = None  # (occupied, seen free, origin, resolution) of _map_msg, or None
        self._said: set[str] = set()  # malformed /map/rooms reasons already logged (each once)

    def on_rooms(self, data: str) -> None:
        """/map/rooms: each entry checked against the contract's Room (a bad one skipped); no list keeps the plan."""
        entries = decode_entries(data, RoomEntry, self._said, self.log, "/map/rooms")
        if entries is None:
            return
        self.plan = FloorPlan.from_json(entries, self.grounder.embedder)
        self.grounder.use_plan(self.plan)

    def on_map(self, msg: OccupancyGrid) -> None:
        self._map_msg, self._grid = msg, None  # converted only when a question or a room goal needs it

    @property
    def grid(self) -> Any:
        if self._grid is None and self._map_msg is not None:
            self._grid = grid_from_msg(self._map_msg)
        return self._grid

    def room_phrase(self, d: dict) -> str | None:
        """The room a navigate/find directive goes to, or None when its goal is an object."""
        t = d.get("target") or {}
        cat = t.get("category")
        if cat == "room":  # the rules' "go to storage room 2" keeps only "room": the sentence names it
            named = self.plan.named_in(d.get("utterance")) if not t.get("room") else []
            return t.get("room") or (named[0].name if len(named) == 1 else None)
        if not isinstance(cat, str) or t.get("superlative") or t.get("ordinal") is not None:
            return None
        rel = t.get("relation") or {}
        anchor = (rel.get("anchor") or {}).get("category") if rel.get("type") == "in" else None
        if anchor and len(cat) <= 2 and (cat.isdigit() or cat.isalpha()):  # the rules' "office C": c in office
            return f"{anchor} {cat}"
        labels = {str(o.get("label", "")).lower() for o in self.world.objects}
        if not rel and self.plan.is_room_word(cat) and cat.lower() not in labels:
            return cat  # the rules' "go to the kitchen": a room of this building, not a thing seen
        return None

    def as_object(self, d: dict, name: str | None = None) -> dict | None:
        """A room goal the floor plan lacks, as the object of that name ("toilet", "kitchen window"; ``name``
        when the word said is another name for it), when it names a thing rather than a numbered or lettered
        room; None otherwise."""
        t = d.get("target") or {}
        if t.get("category") != "room" or not isinstance(t.get("room"), str):
            return None
        name = name or t["room"].strip().lower()
        if not name or any(w.isdigit() or len(w) == 1 for w in name.split()):
            return None
        rest = {k: v for k, v in t.items() if k not in ("category", "room")}
        out = {**d, "target": {"category": name, **rest}}
        seen = any(str(o.get("label", "")).lower() == name for o in self.world.objects)
        return out if seen or searchable(out) else None  # a thing seen, or a kind of thing buildings have

    def thing_over_room(self, d: dict) -> dict | None:
        """A room goal the plan matches only by kind ("toilet" ~ bathroom) whose word is itself an object
        category of the lexicon: the thing of that name (a person saying "go to the toilet" in a flat with
        a bathroom means the fixture); None when a room is named so literally or the word is no object."""
        phrase = self.room_phrase(d)
        if phrase is None or not self.plan:
            return None
        word = phrase.strip().lower()
        thing = word if word in L.CATEGORIES else L.SYNONYMS.get(word)  # "the loo": the toilet, in its room
        if thing not in L.CATEGORIES or self.plan.match(phrase).how not in ("synonym", "embedding"):
            return None
        t = d.get("target") or {}
        if t.get("category") in (word, thing):
            return {**d, "target": {**t, "category": thing}}  # already the thing
        return self.as_object(d, thing)  # the room word as the thing

    def room_goal(self, d: dict) -> tuple[str, Any] | None:
        """('ok', directive with target_point) | ('noroom', Grounding) for a room goal; None otherwise."""
        phrase = self.room_phrase(d)
        if phrase is None:
            return None
        if not self.plan:
            return "noroom", Grounding("none", reason=f"I have no floor plan, so I don't know where the {phrase} is")
        rooms = self.plan.match(phrase).rooms
        if not rooms:
            return "noroom", Grounding("none", reason=f"I don't know a room called \"{phrase}\". "
                                       f"The rooms I know are: {', '.join(self.plan.names())}")
        if len(rooms) > 1:
            return "whichroom", Grounding("ambiguous", reason=f"there are {len(rooms)} rooms called that: "
                                          f"{', '.join(r.name for r in rooms)}. Which one do you mean")
        room = rooms[0]
        p = goal_point(room, self.world.objects, self.grid)
        if p is None:
            return "noroom", Grounding("none", reason=f"I found no free spot inside the {room.name}")
        yaw = math.atan2(p[1] - self.world.pose[1], p[0] - self.world.pose[0]) if self.world.pose else 0.0
        out = {**d, "intent": "navigate", "target": {"category": "room", "room": room.name},
               "target_point": [round(p[0], 3), round(p[1], 3), round(yaw, 4)], "room": self.room_doc(room)}
        out.pop("target_id", None)
        return "ok", out

    def side_goal(self, d: dict) -> tuple[str, Any] | None:
        """('ok', directive with target_point) for "behind / in front of / left of / right of the X" when X is
        known and that side has a free spot; None otherwise (the node then goes to X itself)."""
        t = d.get("target") or {}
        if t.get("side") not in SIDES or d.get("intent") != "navigate" or self.world.pose is None:
            return None
        g = self.grounder.ground({k: v for k, v in t.items() if k != "side"}, self.world.objects, self.world.pose)
        if g.status != "found" or g.object is None:
            return None
        p = side_point(g.object, t["side"], self.world.pose, self.world.objects, self.plan, self.grid)
        if p is None:
            return None
        out = {**d, "target_point": [round(p[0], 3), round(p[1], 3), round(p[2], 4)], "anchor_id": g.object["id"]}
        out.pop("target_id", None)
        return "ok", out

    @staticmethod
    def room_doc(room: Room) -> dict:
        return {"name": room.name, "id": room.id, "polygon": [[round(float(x), 3), round(float(y), 3)]
                                                               for x, y in room.polygon]}

    def with_room(self, d: dict) -> dict:
        """An object directive naming a room carries it (name, id, polygon); a search also gets the room as
        relation 'in' (what today's TEN search reads to prefer it)."""
        t = d.get("target") or {}
        phrase = t.get("room")
        rel = t.get("relation") or {}
        if not phrase and rel.get("type") == "in":
            a = (rel.get("anchor") or {}).get("category")
            phrase = a if self.plan.is_room_word(a) else None
        if not phrase or not self.plan:
            return d
        rooms = self.plan.match(phrase).rooms
        if len(rooms) != 1:
            return d
        out = {**d, "room": self.room_doc(rooms[0])}
        if d.get("intent") == "find" and not t.get("relation"):
            out["target"] = {**t, "relation": {"type": "in", "anchor": {"category": rooms[0].id or rooms[0].name}}}
        return out

    def unknown_room(self, d: dict) -> str | None:
        """'I don't know a room called "garage" ...' when an object target names a room the plan lacks."""
        if not self.plan:
            return None
        t = self.grounder.normalize(d.get("target") or {})
        room = t.get("room")
        if not room or t.get("category") == "room" or self.plan.match(room).rooms:
            return None
        return f"I don't know a room called \"{room}\". The rooms I know are: {', '.join(self.plan.names())}"

    # ------------------------------------------------------------ questions
    def _questions_world(self) -> Q.World:
        here = self.plan.at(self.world.pose[0], self.world.pose[1]) if self.world.pose and self.plan else None
        return Q.World(self.world.objects, self.world.pose, self.plan, self.grid, frozenset([here.name] if here else []))

    def question_text(self, d: dict) -> str | None:
        """The answer to a count / property / placement / exists question; None for other locates."""
        kind = d.get("question")
        t = d.get("target") or {}
        room = self.room_phrase({"target": t}) if kind in ("placement", "where", None) else None
        if room is not None and self.plan:  # "what is in the kitchen?", "where is the kitchen?"
            return (Q.room_contents(self.grounder, room, self._questions_world()) if kind == "placement"
                    else Q.where_room(room, self._questions_world()))
        if kind == "count":
            text = Q.count(self.grounder, t, self._questions_world())
        elif kind == "exists":
            text = Q.exists(self.grounder, t, self._questions_world())
        elif kind == "property":
            text = Q.properties(self.grounder, t, str(d.get("property") or "colour"), self._questions_world())
        elif kind == "placement" and d.get("placement"):
            text = Q.placement(self.grounder, t, str(d["placement"]), self._questions_world())
        else:
            return None
        return text + perception_suffix(self.world.perception)
