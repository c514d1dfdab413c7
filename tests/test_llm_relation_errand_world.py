"""An errand whose first goal has a relation and whose second step follows a sequence marker, through the whole
system (real bus, SAPIEN world, TEN, VLMNode, floor plan, LLMNode with the learned parser): the anchor phrase
ends at "and after that", so the robot goes to the box on the wooden table, then to the red box in the kitchen.

The phrasing was written for this test, not taken from any evaluation set.
"""
from __future__ import annotations

from conftest import footprint_distance, watch_directives


def test_a_relation_then_another_step_goes_to_both(make_system):
    system, client, rec = make_system()
    sent = watch_directives(system)
    objs = {o["id"]: o for o in system.sim.world.scene.to_json()["objects"]}
    r = client.ask("the box on the wooden table and after that the red box", timeout=600)
    assert r.status == "succeeded", [x["text"] for x in r.replies][::-1]
    goals = [d for d in sent if d["intent"] in ("navigate", "find")]
    assert len(goals) == 2, sent
    first, second = goals
    assert first["target"]["category"] == "box" and first["target"]["relation"]["type"] == "on"
    assert first["target"]["relation"]["anchor"]["category"] == "table"
    assert first.get("target_id") in (None, "box_1")  # the blue box on the wooden table (or searched for)
    assert second["target"]["category"] == "box" and second["target"].get("attributes") == ["red"]
    assert "relation" not in second["target"] or not second["target"]["relation"]
    x, y, _ = system.sim.world.pose
    assert footprint_distance(objs["box_3"], x, y) <= 1.0  # the red box, in the kitchen
    assert system.sim.world.collisions == []
    assert r.reply.startswith("All 2 steps done: ") and "red box" in r.reply, r.reply
