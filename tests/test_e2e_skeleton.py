"""Issue A end to end: real bus, real SAPIEN world, real nodes, from words to wheels."""
from __future__ import annotations

import json
import os
import random
import subprocess
import sys

import numpy as np
import pytest

from conftest import footprint_distance

NACBOT = [sys.executable, "-m", "agent.cli"]


def _scene_objects(system) -> list[dict]:
    return system.sim.world.scene.to_json()["objects"]


def test_go_to_red_box_succeeds_without_collision(make_system):
    system, client, rec = make_system()
    objs = _scene_objects(system)
    red_boxes = [o for o in objs if o["category"] == "box" and "red" in o["attributes"]]
    assert len(red_boxes) == 1, "the demo scene must have exactly one red box"
    box = red_boxes[0]
    r = client.ask("go to the red box", timeout=240)
    assert r.status == "succeeded", r.to_json()
    assert r.target_id == box["id"]
    x, y, _ = system.sim.world.pose
    assert footprint_distance(box, x, y) <= 1.0
    assert system.sim.world.collisions == []
    assert rec.moving_cmds(), "the robot never moved"


def test_what_do_you_see_names_exactly_the_visible_objects(make_system):
    system, client, rec = make_system()
    world = system.sim.world
    from sim.groundtruth import seg_to_object
    from vlmnode.config import VlmConfig
    _, depth, seg = world.render()
    seg = np.where((depth > 0) & (depth <= VlmConfig().max_depth), seg, 0)  # the sensing range
    by_id = {o["id"]: o for o in _scene_objects(system)}
    seg_to_obj = {s: by_id[i] for s, i in seg_to_object(world.scene).items() if i in by_id}
    ids, counts = np.unique(seg[seg > 0], return_counts=True)
    min_px = 0.002 * seg.size
    visible = {seg_to_obj[i]["category"] for i, c in zip(ids, counts) if c >= min_px and i in seg_to_obj}
    present = {seg_to_obj[i]["category"] for i in ids if i in seg_to_obj}
    r = client.ask("what do you see", timeout=120)
    assert r.status == "answered", r.to_json()
    text = r.reply.lower()
    assert "simulator ground truth" in text
    for cat in visible:
        assert cat in text, f"{cat} is in view but not named: {r.reply}"
    for cat in {o["category"] for o in _scene_objects(system)} - present:
        assert f" {cat}" not in text.replace("perception: simulator ground truth", ""), \
            f"{cat} is not in view but named: {r.reply}"
    assert r.reply_msg.get("image"), "describe replies carry the camera frame"
    assert not rec.moving_cmds()


def test_stop_during_motion_zeroes_cmd_vel_within_half_a_second(make_system):
    system, client, rec = make_system()
    client.send("go to the red box")
    assert system.bus_wait(lambda: len(rec.moving_cmds()) > 5, timeout=60)
    first = client.wait(timeout=1)  # the ack turn is not final: this times out harmlessly
    t_stop = system.bus.now()
    r = client.ask("stop", timeout=60)
    assert r.directive and r.directive["intent"] == "stop"
    after = [c for c in rec.cmds if c[0] >= t_stop + 0.5]
    assert system.bus_wait(lambda: system.bus.now() > t_stop + 1.0, timeout=30)
    after = [c for c in rec.cmds if c[0] >= t_stop + 0.5]
    assert after and all(abs(v) < 1e-6 and abs(w) < 1e-6 for _, v, w in after)
    assert first is not None


@pytest.mark.parametrize("text", ["", "   ", "<random>", "go to the unicorn"])
def test_bad_input_gets_a_reply_and_no_motion(make_system, text):
    system, client, rec = make_system()
    if text == "<random>":
        rnd = random.Random(7)
        text = bytes(rnd.getrandbits(8) for _ in range(10_000)).decode("latin-1")
    r = client.ask(text, timeout=60)
    assert r.reply.strip(), "every input gets a clear reply"
    assert r.status in ("failed", "answered"), r.to_json()
    assert not rec.moving_cmds()
    r2 = client.ask("where are you", timeout=60)  # still running
    assert r2.status == "answered" and r2.reply


def test_cli_chat_unknown_scene_exits_2_listing_scenes():
    p = subprocess.run(NACBOT + ["chat", "--scene", "nope", "hello"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert "demo" in p.stderr and "office" in p.stderr


def test_cli_parse_prints_directive():
    p = subprocess.run(NACBOT + ["parse", "go to the red box"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout.strip().splitlines()[-1])
    assert d["intent"] == "navigate" and d["target"]["category"] == "box"
    assert d["target"]["attributes"] == ["red"] and d["utterance"] == "go to the red box"


def test_cli_chat_prints_design_json_lines():
    env = dict(os.environ)
    p = subprocess.run(NACBOT + ["chat", "what do you see", "where are you"], capture_output=True,
                       text=True, timeout=300, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    lines = [json.loads(line) for line in p.stdout.strip().splitlines()]
    assert len(lines) == 2
    for d in lines:
        assert set(d) == {"utterance", "reply", "directive", "status", "robot_pose", "target_id", "latency_ms"}
        assert set(d["latency_ms"]) == {"directive", "first_motion", "reply"}
        assert d["status"] == "answered" and len(d["robot_pose"]) == 3
