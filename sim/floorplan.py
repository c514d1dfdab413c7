"""The building's floor plan as a map layer: ``/map/rooms`` (DESIGN §2), latched.

Like Nav2's map_server serving an annotated map, this node gives the robot the room names and outlines
a service robot is handed with its building; it carries no objects. Entries are
``{"name", "polygon": [[x, y], ...]}`` plus additive keys: ``id`` (the scene's room name, as in
``/vlm/objects`` ``room``), ``doors`` and ``windows`` (``{"id", "segment": [[x, y], [x, y]],
"connects": [room names]}``: the opening along its wall, in the map frame).
"""
from __future__ import annotations

import json
import math
import re

from agent.core.bus.base import Bus
from agent.core.msgs import String
from agent.core.node import Node
from sim.scene import Scene, SceneObject

ROOMS_TOPIC = "/map/rooms"


def human_room_name(name: str) -> str:
    """``conference_room`` -> ``conference room``, ``office_a`` -> ``office A``, ``office_1`` -> ``office 1``."""
    words = [w for w in re.split(r"[_\s]+", name.strip()) if w]
    return " ".join(w.upper() if len(w) == 1 and w.isalpha() and i > 0 else w for i, w in enumerate(words))


def _opening(o: SceneObject, names: dict[str, str]) -> dict:
    """A door or window as the segment of wall it opens (m, map frame)."""
    half = o.size[0] / 2.0
    ux, uy = math.cos(o.yaw), math.sin(o.yaw)
    x, y = o.position[0], o.position[1]
    seg = [[round(x - half * ux, 3), round(y - half * uy, 3)], [round(x + half * ux, 3), round(y + half * uy, 3)]]
    return {"id": o.id, "segment": seg, "connects": [names.get(r, r) for r in (o.connects or ([o.room] if o.room else []))]}


def floor_plan(scene: Scene) -> list[dict]:
    """The ``/map/rooms`` document of a scene: rooms with human names, outlines, doors and windows."""
    names = {r.name: human_room_name(r.name) for r in scene.rooms}
    out = []
    for r in scene.rooms:
        entry = {"name": names[r.name], "id": r.name,
                 "polygon": [[round(float(x), 3), round(float(y), 3)] for x, y in r.polygon]}
        for kind, key in (("door", "doors"), ("window", "windows")):
            entry[key] = [_opening(o, names) for o in scene.objects
                          if o.kind == kind and (r.name in o.connects or o.room == r.name)]
        out.append(entry)
    return out


class FloorPlanNode(Node):
    """Publishes the scene's floor plan once on ``/map/rooms`` (transient local: late joiners get it)."""

    def __init__(self, bus: Bus, scene: Scene):
        super().__init__("floorplan", bus)
        self.rooms = floor_plan(scene)
        self.pub = self.create_topic_publisher(ROOMS_TOPIC)
        self.pub.publish(String(data=json.dumps(self.rooms)))
