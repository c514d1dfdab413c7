"""The floor-plan layer /map/rooms: human room names, outlines, doors and windows, latched (no objects)."""
from __future__ import annotations

import json

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import String
from agent.core.node import Node
from sim.floorplan import FloorPlanNode, floor_plan, human_room_name
from sim.scene import load_scene


def test_human_names_keep_letters_and_numbers():
    assert human_room_name("conference_room") == "conference room"
    assert human_room_name("office_a") == "office A"
    assert human_room_name("storage_room_2") == "storage room 2"
    assert human_room_name("corridor") == "corridor"


def test_office_plan_has_rooms_doors_windows_and_no_objects():
    scene = load_scene("office")
    plan = floor_plan(scene)
    names = {r["name"] for r in plan}
    assert {"hallway", "office A", "conference room", "storage room"} <= names
    conf = next(r for r in plan if r["id"] == "conference_room")
    assert len(conf["polygon"]) >= 3 and all(len(p) == 2 for p in conf["polygon"])
    assert conf["doors"], "the conference room has a door"
    door = conf["doors"][0]
    assert "conference room" in door["connects"] and len(door["segment"]) == 2
    assert all(set(r) == {"name", "id", "polygon", "doors", "windows"} for r in plan)


def test_late_subscriber_gets_the_latched_plan():
    bus = InProcBus(realtime_factor=None)
    node = FloorPlanNode(bus, load_scene("gen:3"))
    got: list[list] = []
    sub = Node("late", bus)
    sub.create_subscription(String, "/map/rooms", lambda m: got.append(json.loads(m.data)), LATCHED_QOS)
    assert bus.spin_until(lambda: bool(got), timeout=1.0)
    assert [r["name"] for r in got[0]] == [r["name"] for r in node.rooms]
    assert "storage room 1" in {r["name"] for r in got[0]}
    sub.destroy()
    node.destroy()
