"""The thesis' examples through the real system: SAPIEN world, in-process bus, every node, `--llm learned`.

One system for the whole module (start-up is the expensive part); each test checks one example's behaviour,
in the order a person might try them. The scene is tests/data/thesis_scene.yaml: the demo scene with one
window (so "the chair closest to the window" has one answer) and a kitchen chair not in view at the start.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from conftest import Recorder, footprint_distance

SCENE = str(Path(__file__).resolve().parent / "data" / "thesis_scene.yaml")
ROOMS = {"living_room": (0, 0, 6, 5), "kitchen": (6, 0, 10, 5)}


@pytest.fixture(scope="module")
def robot():
    from agent.client import RobotClient
    from agent.config import SystemConfig
    from agent.launcher import System
    system = System(SystemConfig(scene=SCENE, realtime_factor=None, llm="learned")).build()
    client = RobotClient(system.bus, name="thesis_client")
    rec = Recorder(system)
    system.start()
    try:
        assert client.wait_ready(timeout=120), "perception never processed a camera frame"
        yield system, client, rec
    finally:
        system.shutdown()


def _scene(system) -> dict:
    return {o["id"]: o for o in system.sim.world.scene.to_json()["objects"]}


def _llm(system):
    return next(n for n in system.nodes if type(n).__name__ == "LLMNode")


def test_capabilities_are_answered_not_the_state(robot):
    system, client, rec = robot
    r = client.ask("What are your capabilities?", timeout=120)
    assert r.status == "answered", r.to_json()
    text = r.reply.lower()
    assert "i can go to" in text and "search" in text
    assert "i am at" not in text and "map frame" not in text  # not where the robot is
    assert not rec.moving_cmds()


def test_what_is_beside_the_chair_names_other_things(robot):
    system, client, rec = robot
    r = client.ask("What object is beside the chair?", timeout=120)
    assert r.status == "answered", r.to_json()
    listed = r.reply.split(":", 1)[1].lower() if ":" in r.reply else r.reply.lower()
    assert "table" in listed, r.reply  # both living-room chairs stand at the table
    assert "blue box" not in listed, "the blue box is on the table, not beside the chair: " + r.reply
    assert not re.search(r"\b(a|an) (red|blue|green|black)? ?chair\b", listed.split("(")[0]), r.reply
    assert not rec.moving_cmds()


def test_how_many_chairs_in_the_kitchen_counts_memory_honestly(robot):
    system, client, rec = robot
    r = client.ask("how many chairs are in the kitchen?", timeout=120)
    assert r.status == "answered", r.to_json()
    x0, y0, x1, y1 = ROOMS["kitchen"]
    remembered = [o for o in _llm(system).world.objects if o.get("label") == "chair"
                  and x0 <= o["position"][0] <= x1 and y0 <= o["position"][1] <= y1]
    true = [o for o in _scene(system).values() if o["category"] == "chair" and o["room"] == "kitchen"]
    n = len(remembered)
    said = re.search(r"\b(\d+) chairs?\b", r.reply)
    assert (said and int(said.group(1)) == n) or (n == 0 and "haven't seen any chairs" in r.reply), r.reply
    if n < len(true):
        assert re.search(r"not been|% of the kitchen|haven't seen|may be", r.reply), r.reply


def test_go_to_the_chair_closest_to_the_window(robot):
    system, client, rec = robot
    objs = _scene(system)
    r = client.ask("go to the chair closest to the window", timeout=300)
    assert r.status == "succeeded", r.to_json()
    assert r.target_id == "chair_2", r.to_json()  # 1.4 m from the window; chair_1 is beyond the table
    x, y, _ = system.sim.world.pose
    assert footprint_distance(objs["chair_2"], x, y) <= 1.0


def test_the_box_beside_the_table_is_not_the_box_on_it(robot):
    system, client, rec = robot
    objs = _scene(system)
    r = client.ask("the box beside the table", timeout=300)
    assert r.status == "succeeded", r.to_json()
    assert r.target_id == "box_2", r.to_json()  # box_1 stands on the table
    x, y, _ = system.sim.world.pose
    assert footprint_distance(objs["box_2"], x, y) <= 1.0


def test_go_to_the_kitchen_ends_inside_it(robot):
    system, client, rec = robot
    r = client.ask("go to the kitchen", timeout=300)
    assert r.status == "succeeded", r.to_json()
    assert r.directive and r.directive.get("target", {}).get("room") == "kitchen", r.directive
    x, y, _ = system.sim.world.pose
    x0, y0, x1, y1 = ROOMS["kitchen"]
    assert x0 + 0.2 < x < x1 - 0.2 and y0 + 0.2 < y < y1 - 0.2, (x, y)
    assert system.sim.world.collisions == []


def test_unknown_room_and_unsupported_request_do_not_move(robot):
    system, client, rec = robot
    before = len(rec.moving_cmds())
    r = client.ask("go to office C", timeout=120)
    assert r.status != "succeeded" and "kitchen" in r.reply and "living room" in r.reply, r.to_json()
    r = client.ask("pick up the red box", timeout=120)
    assert r.reply.lower().startswith("i can't") or "can't" in r.reply.lower(), r.to_json()
    assert r.reply_msg.get("kind") == "error"
    assert len(rec.moving_cmds()) == before, "a refused request moved the robot"
