"""Long errands through the whole system (issue N): real bus, SAPIEN world, TEN, VLMNode, floor plan, LLMNode.

A four-step errand in the demo scene whose second step names a room the building does not have: that step
fails and is reported, the turn that needed it is skipped with a reply saying why, and the last step (an
absolute goal across the house) is still done.
"""
from __future__ import annotations

from conftest import footprint_distance, watch_directives


def test_errand_goes_on_past_an_unfindable_step_and_skips_the_turn_that_needed_it(make_system):
    system, client, rec = make_system()
    sent = watch_directives(system)
    objs = {o["id"]: o for o in system.sim.world.scene.to_json()["objects"]}
    r = client.ask("go to the green box, then go to the garage, then turn around, then go to the red box",
                   timeout=600)
    texts = [x["text"] for x in r.replies]
    assert r.status == "failed", r.to_json()  # a step failed, so the errand as a whole did
    failed = [t for t in texts if t.startswith("Step 2 of 4 (go to the garage) failed")]
    assert failed and "I don't know a room called" in failed[0]
    assert any(t.startswith("Step 3 of 4 (turn around 180 degrees) skipped: it needs step 2") for t in texts)
    assert any(t.startswith("Step 4 of 4: ") and "red box" in t for t in texts)  # going to it, or looking for it
    assert r.reply.startswith("2 of 4 steps done: go to the green box; go to the red box."), r.reply
    assert "step 3 (turn around 180 degrees) was skipped, as it needs step 2" in r.reply
    x, y, _ = system.sim.world.pose
    assert footprint_distance(objs["box_3"], x, y) <= 1.0  # the red box, in the kitchen
    assert system.sim.world.collisions == []
    assert [d["intent"] for d in sent][1:] in (["navigate"], ["find"]) and sent[0]["target_id"] == "box_2"
    assert sent[1]["target"]["attributes"] == ["red"] and rec.moving_cmds()  # the red box; no turn was sent
