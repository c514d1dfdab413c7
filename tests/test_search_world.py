"""Search for an unseen object in the real world: found and reached, and the nothing-found case."""
from __future__ import annotations

import json
import re

import pytest

from agent.core.bus import InProcBus
from agent.core.msgs import String
from agent.core.node import Node

sim_node = pytest.importorskip("sim.node")
from sim.config import SimConfig  # noqa: E402
from ten.config import TenConfig  # noqa: E402
from ten.node import TaskExecutionNode  # noqa: E402
from conftest import footprint_distance  # noqa: E402


def test_find_an_unseen_red_box_with_the_whole_system(make_system):
    system, client, rec = make_system("demo", start=(1.0, 1.0, 3.14))
    objs = system.sim.world.scene.to_json()["objects"]
    box = next(o for o in objs if o["category"] == "box" and "red" in o["attributes"])
    r = client.ask("find the red box", timeout=400)
    assert r.directive and r.directive["intent"] == "find" and not r.directive.get("target_id"), r.to_json()
    assert r.status == "succeeded", r.to_json()
    assert r.target_id == box["id"]
    x, y, _ = system.sim.world.pose
    assert footprint_distance(box, x, y) <= 1.0
    assert system.sim.world.collisions == []


def test_nothing_found_after_exploring_the_whole_floor():
    bus = InProcBus(realtime_factor=None)
    sim = sim_node.SimNode(bus, "demo", SimConfig(camera_hz=0.01), start=(1.0, 1.0, 3.14))
    ten = TaskExecutionNode(bus, TenConfig())
    probe = Node("probe", bus)
    status: list[dict] = []
    probe.create_subscription(String, "/ten/status", lambda m: status.append(json.loads(m.data)))
    pub = probe.create_publisher(String, "/llm/directive")
    try:
        bus.spin_until(lambda: ten.map is not None, timeout=2.0)
        pub.publish(String(json.dumps({"intent": "find", "id": "f1",
                                       "target": {"category": "unicorn", "attributes": ["purple"]}})))
        end = lambda: next((s for s in status if s["state"] in ("succeeded", "failed")  # noqa: E731
                            and (s.get("goal") or {}).get("id") == "f1"), None)
        assert bus.spin_until(lambda: end() is not None, timeout=600.0), status[-1]
        s = end()
        assert s["state"] == "failed"
        assert re.fullmatch(r"I searched (the whole floor|all of the floor I could get to \(\d+ places? I could "
                            r"not reach\)) and did not find a purple unicorn", s["reason"]), s["reason"]
        searching = [x for x in status if x["state"] == "searching"]
        assert searching and any("search" in x and x["search"]["explored_m2"] > 35 for x in searching)
        assert any(x["progress"] > 0 for x in searching)  # progress is reported while searching
        assert sim.world.collisions == []
    finally:
        ten.destroy()
        sim.destroy()
        sim.world.close()


def test_a_search_naming_a_room_goes_through_its_door_and_covers_it_first():
    """'the unicorn in the kitchen' from the living room: into the kitchen through its door, kitchen searched
    before any frontier elsewhere, and the status says so (no camera: only the map guides)."""
    from sim.floorplan import FloorPlanNode
    bus = InProcBus(realtime_factor=None)
    sim = sim_node.SimNode(bus, "demo", SimConfig(camera_hz=0.01), start=(1.0, 1.0, 3.14))
    plan = FloorPlanNode(bus, sim.world.scene)
    ten = TaskExecutionNode(bus, TenConfig())
    probe = Node("probe", bus)
    status: list[dict] = []
    poses: list[tuple[float, float]] = []
    probe.create_subscription(String, "/ten/status", lambda m: status.append(json.loads(m.data)))
    probe.create_subscription(String, "/sim/pose", lambda m: poses.append(tuple(json.loads(m.data)["pose"][:2])))
    pub = probe.create_publisher(String, "/llm/directive")
    kitchen = next(r for r in plan.rooms if r["id"] == "kitchen")
    try:
        bus.spin_until(lambda: ten.map is not None and ten.rooms, timeout=2.0)
        room = {k: kitchen[k] for k in ("name", "id", "polygon")}  # what the LLMNode sends with a room-named find
        target = {"category": "unicorn", "relation": {"type": "in", "anchor": {"category": "kitchen"}}}
        pub.publish(String(json.dumps({"intent": "find", "id": "f2", "room": room, "target": target})))
        rooms = lambda: [s["search"]["rooms"] for s in status  # noqa: E731
                         if "rooms" in s.get("search", {})]
        assert bus.spin_until(lambda: any("kitchen" in r["searched"] for r in rooms()), timeout=300.0), status[-1]
        goals = [s["search"]["goal"] for s in status if s.get("search", {}).get("goal")]
        assert goals[0][0] == "room" and goals[0][1] > 6.0  # first sub-goal: just inside the kitchen's door
        first_in = next(i for i, (x, y) in enumerate(poses) if x > 6.3)
        assert all(x > 5.7 for x, _ in poses[first_in:])  # once in, it stayed in the kitchen until searched
        assert rooms()[-1]["named"] and sim.world.collisions == []
    finally:
        ten.destroy()
        plan.destroy()
        sim.destroy()
        sim.world.close()
