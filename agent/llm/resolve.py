"""A navigate/find directive made sendable: a room goal, a side of a thing, or a memory object's id.

The one place that combines the floor plan's goals (agent.llm.room_goals) with grounding in the object
memory (agent.llm.grounding): the LLMNode asks it for a whole request and the task runner for each step.
"""
from __future__ import annotations

import math
from typing import Any

from agent.llm.config import LlmConfig
from agent.llm.grounding import Grounder, searchable
from agent.llm.inputs import WorldView
from agent.llm.room_goals import RoomGoals


class Resolver:
    """Directive -> ('ok', directive with target_id / target_point) | (status, Grounding) (reads only)."""

    def __init__(self, cfg: LlmConfig, grounder: Grounder, rooms: RoomGoals, world: WorldView):
        self.cfg = cfg
        self.grounder = grounder
        self.rooms = rooms
        self.world = world

    def ground(self, d: dict) -> tuple[str, Any]:
        """('ok', directive with target_id) | ('clarify'|'none'|'uncertain'|..., Grounding)."""
        if d["intent"] not in ("navigate", "find"):
            return "ok", d
        room_goal = self.rooms.room_goal(d) or self.rooms.side_goal(d)
        thing = None
        if room_goal is not None and self.rooms.plan:
            thing = self.rooms.as_object(d) if room_goal[0] == "noroom" else self.rooms.thing_over_room(d)
        if thing is not None:
            d = thing  # "go to the toilet": no room of that name (or one only of that kind), so the thing
        elif room_goal is not None:
            return room_goal
        pose = self.world.pose
        g = self.grounder.ground(d.get("target"), self.world.objects, pose)
        if g.status == "found":
            out = self.rooms.with_room(dict(d))
            if g.object is not None:
                out["target_id"] = g.object["id"]
            if g.point is not None:  # a place ("between"): arrive heading the way the robot came
                yaw = math.atan2(g.point[1] - pose[1], g.point[0] - pose[0]) if pose else 0.0
                out["target_point"] = [*g.point[:2], round(yaw, 4)]
            return "ok", out
        if g.status == "none" and d["intent"] == "find":
            return "ok", self.rooms.with_room(dict(d))  # the TEN searches for it (in the named room first)
        if g.status == "none" and thing is not None and self.cfg.search_unseen and searchable(d):
            return "ok", self.rooms.with_room(dict(d, intent="find"))  # the room word read as a thing: look for it
        split = self.grounder.room_compound_target(d.get("target"), self.world.objects) if g.status == "none" else None
        if split is not None and self.cfg.search_unseen and searchable({**d, "target": split}):
            # "the kitchen sink", no sink seen yet: look for a sink in the kitchen (the room first)
            return "ok", self.rooms.with_room(dict(d, intent="find", target=split))
        return g.status, g

    def step(self, s: dict) -> tuple[str, Any]:
        """As ``ground``, for a step of a running task: a later step's object may not be seen yet, so a
        navigate to a kind of thing buildings have becomes a search for it (keeping "in the R")."""
        status, g = self.ground(s)
        if status == "none" and s["intent"] == "navigate" and self.cfg.search_unseen and searchable(s):
            return "ok", self.rooms.with_room(dict(s, intent="find"))
        return status, g
