"""LLMNode: a directive the backend is unsure is a request ("ask") makes the robot ask before it moves."""
from __future__ import annotations

from test_llm_node import Rig

from agent.llm.config import LlmConfig


class _Unsure:
    """A backend whose every reading of a request comes with a question (what LearnedBackend sends when the
    speech-act guard and the model disagree)."""
    name = "learned"
    label = "test"

    def parse_with_source(self, text):
        if text.strip() in ("yes", "no", "go to the sofa"):
            from agent.llm.backends import make_backend
            return make_backend("rules", LlmConfig(use_embeddings=False)).parse_with_source(text)
        return ({"intent": "navigate", "target": {"category": "sofa"}, "utterance": text,
                 "ask": "Just to be sure: do you want me to go to the sofa?"}, "learned")


def _rig():
    r = Rig(cfg=LlmConfig(backend="rules", use_embeddings=False))
    r.node.backend = _Unsure()
    return r


def test_the_robot_asks_and_moves_only_after_yes():
    r = _rig()
    out = r.say("would you mind the sofa")
    assert out[-1]["kind"] == "clarify" and "sofa" in out[-1]["text"]
    assert [c["id"] for c in out[-1]["choices"]] == ["yes", "no"] and not r.directives
    r.say("yes")
    assert r.directives and r.directives[-1]["target_id"] == "sofa_1" and "ask" not in r.directives[-1]


def test_no_or_a_new_request_means_no_motion_from_the_question():
    r = _rig()
    r.say("would you mind the sofa")
    out = r.say("no")
    assert out[-1]["kind"] == "answer" and not r.directives
    r.say("would you mind the sofa")
    r.say("go to the sofa")  # a new request replaces the question and runs as itself
    assert len(r.directives) == 1 and r.directives[0]["target_id"] == "sofa_1"


def test_final_replies_name_the_language_model():
    r = Rig(cfg=LlmConfig(backend="rules", use_embeddings=False))
    out = r.say("where are you?")
    assert out[-1]["final"] and out[-1]["llm"] == "LLM: rule-based parser (no language model)"


def test_a_room_word_the_plan_lacks_is_the_thing_of_that_name():
    """'go to the toilet' in a building whose floor plan has no room called so: the toilet seen there."""
    from agent.llm.hostile import OBJECTS, NodeRig
    toilet = {"id": "toilet_1", "label": "toilet", "confidence": 0.9, "attributes": ["white"], "position": [-2.0, -2.5, 0.4],
              "size": [0.4, 0.6, 0.8], "room": "living room"}
    r = NodeRig(LlmConfig(), objects=OBJECTS + [toilet])
    moves, _ = r.say("go to the toilet")
    assert moves and moves[0]["target_id"] == "toilet_1"
    moves, replies = r.say("go to the bathroom")  # a room word for no thing: the rooms it knows, no motion
    assert moves == [] and "rooms I know" in replies[-1]["text"]


def test_a_fixture_named_like_a_room_kind_is_the_fixture_and_the_room_names_stay_rooms():
    """The plan has a bathroom: "toilet" names it only by kind, and is an object category, so the toilet itself;
    the room's own name and a word for no thing ("washroom") still go to the room."""
    from agent.core.msgs import String, json_msg
    from agent.llm.hostile import FLOOR_PLAN, OBJECTS, NodeRig
    bath = {"name": "bathroom", "polygon": [[5.5, 1.0], [9.0, 1.0], [9.0, 4.0], [5.5, 4.0]]}
    toilet = {"id": "toilet_1", "label": "toilet", "confidence": 0.9, "attributes": ["white"],
              "position": [8.5, 3.5, 0.4], "size": [0.4, 0.6, 0.8], "room": "bathroom"}
    r = NodeRig(LlmConfig(), objects=OBJECTS + [toilet])
    r.tester.create_publisher(String, "/map/rooms").publish(json_msg(FLOOR_PLAN + [bath]))
    r.spin()
    for said in ("go to the toilet", "i need the loo"):
        moves, _ = r.say(said)
        assert moves and moves[0].get("target_id") == "toilet_1", (said, moves)
    for said in ("go to the bathroom", "go to the washroom"):
        moves, _ = r.say(said)
        assert moves and "target_id" not in moves[0] and moves[0].get("target_point"), (said, moves)
        x, y = moves[0]["target_point"][:2]
        assert 5.5 <= x <= 9.0 and 1.0 <= y <= 4.0, (said, moves[0])


def test_an_unseen_fixture_named_like_a_room_kind_is_searched_for_not_the_room():
    """No toilet seen yet and the plan has a bathroom: 'move to the toilet' looks for the toilet."""
    from agent.core.msgs import String, json_msg
    from agent.llm.hostile import FLOOR_PLAN, OBJECTS, NodeRig
    bath = {"name": "bathroom", "polygon": [[5.5, 1.0], [9.0, 1.0], [9.0, 4.0], [5.5, 4.0]]}
    r = NodeRig(LlmConfig(), objects=list(OBJECTS))
    r.tester.create_publisher(String, "/map/rooms").publish(json_msg(FLOOR_PLAN + [bath]))
    r.spin()
    for said in ("move to the toilet", "go to the toilet", "robot, the loo, quick", "take me to the lavatory"):
        moves, _ = r.say(said)
        assert moves and moves[0]["target"]["category"] == "toilet" and "target_point" not in moves[0], (said, moves)


def test_an_unseen_thing_named_with_its_room_is_searched_for_in_that_room():
    """'the kitchen sink' with no sink seen yet: a search for a sink, in the kitchen first; a step of an errand
    alike. Before, the robot said it knew of no 'kitchen sink' and only offered to search."""
    from agent.core.msgs import String, json_msg
    from agent.llm.hostile import FLOOR_PLAN, OBJECTS, NodeRig
    assert not any(o.get("label") == "sink" for o in OBJECTS)
    r = NodeRig(LlmConfig(), objects=list(OBJECTS))
    r.tester.create_publisher(String, "/map/rooms").publish(json_msg(FLOOR_PLAN))
    r.spin()
    for said in ("navigate to the kitchen sink", "go to the kitchen sink please"):
        moves, _ = r.say(said)
        assert moves and moves[0]["intent"] == "find", (said, moves)
        t = moves[0]["target"]
        assert t["category"] == "sink" and t.get("room") == "kitchen", (said, moves)
    moves, _ = r.say("go to the unicorn stable")  # no room word, no category: not searched for
    assert not moves or moves[0]["target"]["category"] != "stable"
