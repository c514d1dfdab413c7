"""Long errands (issue N): a failed step is reported and the next one still runs unless it needs the failed one.

The real LLMNode (learned parser) on an in-process bus; the test node plays the TEN's status and the VLM's
memory, as in tests/test_llm_node.py. The same through the real TEN and SAPIEN world:
tests/test_errands_world.py.
"""
from __future__ import annotations

from test_llm_node import Rig, finals


def _motions(r: Rig) -> list[dict]:
    return [d for d in r.directives if d["intent"] != "stop"]


def test_three_step_errand_whose_step_two_fails_still_does_step_three():
    r = Rig()
    r.say("go to the table, then the sofa, then stop at the door")
    r.status(r.directives[0]["id"], "succeeded")
    out = r.status(r.directives[1]["id"], "failed", "I could not find a path to the sofa.")
    assert [p["kind"] for p in out] == ["progress", "progress"] and not finals(out)  # the failure, step 3's ack
    assert out[0]["text"].startswith("Step 2 of 3 (go to the sofa) failed: I could not find a path to the sofa")
    assert out[1]["text"] == "Step 3 of 3: Going to the door."
    d3 = r.directives[2]
    assert d3["target_id"] == "door_1" and d3["step"] == [3, 3]
    res = finals(r.status(d3["id"], "succeeded"))
    assert len(res) == 1 and res[0]["kind"] == "result" and res[0]["status"] == "failed"
    assert res[0]["text"].startswith("2 of 3 steps done: go to the table; go to the door. "
                                     "Step 2 (go to the sofa) failed: I could not find a path to the sofa")


def test_relative_motion_after_a_failed_goal_is_skipped_and_the_next_goal_runs():
    r = Rig()
    r.say("go to the sofa, then turn left, then go to the table")
    out = r.status(r.directives[0]["id"], "failed", "no path")
    texts = [p["text"] for p in out]
    assert texts[0].startswith("Step 1 of 3 (go to the sofa) failed: no path")
    assert "Step 2 of 3 (turn left) skipped: it needs step 1 (go to the sofa), which did not work." in texts
    assert [d["intent"] for d in _motions(r)] == ["navigate", "navigate"]  # no turn was sent
    assert _motions(r)[1]["target_id"] == "table_1"
    res = finals(r.status(_motions(r)[1]["id"], "succeeded"))
    assert res[0]["status"] == "failed" and "step 2 (turn left) was skipped, as it needs step 1" in res[0]["text"]
    assert res[0]["text"].startswith("1 of 3 steps done: go to the table.")


def test_a_step_pointing_back_at_a_failed_one_is_skipped():
    r = Rig()
    r.say("go to the table, then tell me what is on it, then go to the sofa")
    out = r.status(r.directives[0]["id"], "failed", "blocked")
    assert any("Step 2 of 3 (tell you what I see) skipped: it needs step 1 (go to the table)" in p["text"]
               for p in out)
    assert not any(p.get("image") for p in out)  # the view was not described
    assert _motions(r)[-1]["target_id"] == "sofa_1"


def test_a_step_pointing_back_at_a_done_one_runs():
    r = Rig()
    r.say("go to the table, then tell me what is on it, then go to the sofa")
    out = r.status(r.directives[0]["id"], "succeeded")
    assert any(p["kind"] == "progress" and "I see a red box" in p["text"] for p in out)
    assert _motions(r)[-1]["target_id"] == "sofa_1"
    res = finals(r.status(_motions(r)[-1]["id"], "succeeded"))
    assert res[0]["text"].startswith("All 3 steps done") and res[0].get("status") is None


def test_the_last_step_failing_gives_one_result_naming_it():
    r = Rig()
    r.say("go to the red box and then to the blue box")
    r.status(r.directives[0]["id"], "succeeded")
    out = r.status(r.directives[1]["id"], "failed", "the goal is unreachable")
    assert [p["kind"] for p in out] == ["result"]  # no progress just before the result
    assert out[0]["status"] == "failed" and out[0]["text"].startswith(
        "1 of 2 steps done: go to the red box. Step 2 (go to the blue box) failed: the goal is unreachable")


def test_a_canceled_step_stops_the_errand():
    r = Rig()
    r.say("go to the table, then the sofa, then stop at the door")
    res = finals(r.status(r.directives[0]["id"], "canceled", "emergency stop"))
    assert len(res) == 1 and "I stopped the sequence" in res[0]["text"]
    assert len(_motions(r)) == 1  # nothing more was sent


def test_which_steps_point_back():
    from agent.llm.step_deps import depends_on, refers_back
    assert refers_back({"intent": "describe", "utterance": "look on it"})
    assert refers_back({"intent": "navigate", "target": {"category": "chair"}, "utterance": "go to the chair next to it"})
    assert refers_back({"intent": "navigate", "target": {"category": "it"}})
    # its own goal, or "there" as existence, is no pointer back
    assert not refers_back({"intent": "navigate", "target": {"category": "fridge"},
                            "utterance": "go to the fridge and look on it"})
    assert not refers_back({"intent": "locate", "target": {"category": "cup"}, "utterance": "is there a cup in the kitchen"})
    assert not refers_back({"intent": "navigate", "target": {"category": "room", "room": "kitchen"}})
    steps = [{"intent": "navigate"}, {"intent": "find"}, {"intent": "move"}, {"intent": "describe", "utterance": "what is on it"},
             {"intent": "navigate", "target": {"category": "sofa"}}, {"intent": "move"}]
    assert [depends_on(steps, i) for i in range(len(steps))] == [None, None, 1, 1, None, 4]
