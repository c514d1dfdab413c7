"""Sequence steps keep their slots with the committed nacbot-nlu weights: a colour in a later step,
a thing named before 'in the <room>', 'X first, then Y' in order, names written with underscores."""
from __future__ import annotations

import pytest

from agent.llm.nlu import decode as D
from agent.llm.nlu.parser import attributes_first
from agent.llm.nlu.tags import words


def test_two_targets_side_by_side_make_an_attribute_and_a_thing():
    ws = ["go", "to", "the", "blue", "box"]
    assert attributes_first(ws, ["O", "O", "O", "B-TGT", "B-TGT"])[3] == "B-ATTR"
    # a tagged name is left alone
    assert attributes_first(["the", "cardboard", "box"], ["O", "B-TGT", "I-TGT"]) == ["O", "B-TGT", "I-TGT"]


def test_a_known_name_before_in_the_room_is_the_thing():
    ws = ["the", "door", "in", "the", "kitchen"]
    assert D.thing_before_room(ws, ["O", "O", "O", "O", "B-ROOM"])[1] == "B-TGT"
    # an unknown word stays untagged: the room goal stands
    assert D.thing_before_room(["the", "zorp", "in", "the", "kitchen"], ["O"] * 4 + ["B-ROOM"])[1] == "O"


def test_first_then_keeps_the_order_but_first_reorders():
    ws = "go to the sofa first , then the desk".split()
    tags = ["O", "O", "O", "B-TGT", "B-SEP", "I-SEP", "I-SEP", "O", "B-TGT"]
    assert [ws[i[-1]] for i in D.step_indices(ws, tags)] == ["sofa", "desk"]
    ws = "go to the sofa , but first the desk".split()
    tags = ["O", "O", "O", "B-TGT", "B-SEP", "I-SEP", "I-SEP", "O", "B-TGT"]
    assert [ws[i[-1]] for i in D.step_indices(ws, tags)] == ["desk", "sofa"]


def test_underscored_names_are_words():
    assert words("go to the trash_can") == ["go", "to", "the", "trash", "can"]


@pytest.fixture(scope="module")
def parse():
    from agent.llm.backends import make_backend
    return make_backend("learned").parse


@pytest.mark.parametrize("text, want", [
    ("go to the red box and then to the blue box", [("box", ["red"]), ("box", ["blue"])]),
    ("go to the red box, then the door in the kitchen", [("box", ["red"]), ("door", [])]),
    ("go to the fridge, then the yellow lamp, then the trash_can",
     [("fridge", []), ("lamp", ["yellow"]), ("trash can", [])]),
    ("go to the red box first, then the grey cart", [("box", ["red"]), ("cart", ["grey"])]),
])
def test_sequences_through_the_learned_backend(parse, text, want):
    d = parse(text)
    assert d["intent"] == "sequence"
    got = [(s["target"]["category"], s["target"].get("attributes") or []) for s in d["steps"]]
    assert got == want
