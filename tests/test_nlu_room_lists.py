"""A bare room beside a thing in a verb-less list is the thing's room (agent/llm/nlu/room_lists.py)."""
from __future__ import annotations

from agent.llm.nlu.room_lists import merge_room_into_thing


def _room(r):
    return {"intent": "navigate", "target": {"category": "room", "room": r}}


def _thing(cat, **kw):
    return {"intent": "navigate", "target": {"category": cat, **kw}}


def test_room_then_thing_without_verbs_is_one_goal_in_the_room():
    d = {"intent": "sequence", "steps": [_room("hallway"), _thing("door", attributes=["wooden"])]}
    got = merge_room_into_thing(d, "hallway, wooden door")
    assert got["intent"] == "navigate" and "steps" not in got
    assert got["target"] == {"category": "door", "attributes": ["wooden"], "room": "hallway",
                             "relation": {"type": "in", "anchor": {"category": "hallway"}}}


def test_thing_then_room_is_merged_too():
    d = {"intent": "sequence", "steps": [_thing("door", attributes=["white"]), _room("hallway")]}
    assert merge_room_into_thing(d, "white door, hallway. quick")["target"]["room"] == "hallway"
    d = {"intent": "sequence", "steps": [_room("storage room"), _thing("shelf", attributes=["wooden"])]}
    assert merge_room_into_thing(d, "storage room, wooden shelf. go")["target"]["category"] == "shelf"


def test_markers_verbs_and_longer_lists_keep_their_steps():
    d = {"intent": "sequence", "steps": [_room("kitchen"), _thing("fridge")]}
    for text in ("go to the kitchen, then the fridge", "kitchen and then the fridge", "kitchen, after that fridge",
                 "go to the kitchen, go to the fridge"):
        assert merge_room_into_thing(d, text) is d, text
    three = {"intent": "sequence", "steps": [_room("kitchen"), _thing("fridge"), _thing("sink")]}
    assert merge_room_into_thing(three, "kitchen, fridge, sink") is three
    two_things = {"intent": "sequence", "steps": [_thing("cart"), _thing("stool")]}
    assert merge_room_into_thing(two_things, "cart, stool") is two_things
    placed = {"intent": "sequence", "steps": [_room("kitchen"), _thing("fridge", room="pantry")]}
    assert merge_room_into_thing(placed, "kitchen, fridge") is placed


def test_the_learned_path_reads_a_room_and_a_thing_listed_as_one_goal():
    """Through the whole --llm learned path (weights, rules' checks): one goal, the utterance kept whole."""
    import pytest
    pytest.importorskip("torch")
    from agent.llm.config import LlmConfig
    from agent.llm.nlu.backend import LearnedBackend
    b = LearnedBackend(LlmConfig())
    for text in ("hallway, wooden door", "white door, hallway. quick"):
        d = b.parse(text)
        assert d["intent"] == "navigate" and d["target"]["category"] == "door", (text, d)
        assert d["target"]["room"] == "hallway" and d["utterance"] == text
    assert b.parse("go to the kitchen, then the fridge")["intent"] == "sequence"
