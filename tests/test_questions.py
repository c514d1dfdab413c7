"""Questions answered from object memory (count, property, placement, exists) on plain lists (fast)."""
from __future__ import annotations

import re

import numpy as np

from agent.llm import questions as Q
from agent.llm.grounding import Grounder
from agent.llm.rooms import FloorPlan
from test_rooms import OBJECTS, PLAN, obj


def _world(objects=OBJECTS, seen=None, here=None):
    plan = FloorPlan.from_json(PLAN)
    grid = None
    if seen is not None:  # seen: x range (m) of the map that is known, 0.1 m cells over 0..12 x 0..9
        occ = np.zeros((90, 120), bool)
        free = np.zeros_like(occ)
        free[:, int(seen[0] * 10):int(seen[1] * 10)] = True
        grid = (occ, free, (0.0, 0.0), 0.1)
    return Q.World(objects, (1.0, 1.0, 0.0), plan, grid, frozenset([here] if here else []))


def _g():
    g = Grounder()
    g.plan = FloorPlan.from_json(PLAN)
    return g


def test_count_in_a_room_says_how_much_was_seen():
    text = Q.count(_g(), {"category": "chair", "room": "kitchen"}, _world(seen=(0, 4), here="kitchen"))
    assert re.search(r"\b2 chairs\b", text) and "kitchen" in text
    assert "not been" not in text and "%" not in text  # the kitchen is fully seen
    part = Q.count(_g(), {"category": "chair", "room": "office c"}, _world(seen=(0, 6)))
    assert re.search(r"\b1 chair\b", part) and re.search(r"\b50 %", part), part
    unseen = Q.count(_g(), {"category": "chair", "room": "storage room 2"}, _world(seen=(0, 4)))
    assert "haven't seen any chairs" in unseen and "not been in the storage room 2" in unseen


def test_count_without_a_room_and_in_an_unknown_room():
    assert re.search(r"\b3 chairs\b", Q.count(_g(), {"category": "chair"}, _world()))
    assert "rooms I know" in Q.count(_g(), {"category": "chair", "room": "garage"}, _world())


def test_property_colour_material_size():
    armchair = obj("armchair_1", "armchair", 5, 6, attrs=["red", "leather"])
    w = _world(OBJECTS + [armchair])
    assert "red" in Q.properties(_g(), {"category": "armchair"}, "colour", w)
    assert "wooden" in Q.properties(_g(), {"category": "table"}, "material", w)
    size = Q.properties(_g(), {"category": "table"}, "size", w)
    assert "1.2" in size and "0.8" in size
    assert "haven't seen" in Q.properties(_g(), {"category": "sofa"}, "colour", w)
    nocol = Q.properties(_g(), {"category": "lamp", "room": "office c"}, "colour", w)
    assert "don't know the colour" in nocol


def test_placement_on_versus_beside():
    on = Q.placement(_g(), {"category": "table"}, "on", _world())
    assert "blue box" in on and "green box" not in on
    beside = Q.placement(_g(), {"category": "table"}, "next_to", _world())
    assert "green box" in beside and "blue box" not in beside
    chair = Q.placement(_g(), {"category": "chair", "room": "office c"}, "next_to", _world())
    assert "lamp" in chair and "chair" not in chair.split(":", 1)[1]  # the things beside it, not chairs


def test_exists_yes_and_honest_no():
    yes = Q.exists(_g(), {"category": "plant", "room": "kitchen"}, _world())
    assert yes.startswith("Yes") and "plant" in yes
    no = Q.exists(_g(), {"category": "sink", "room": "kitchen"}, _world(seen=(0, 2)))
    assert no.startswith("I haven't seen a sink") and "50 %" in no


def test_a_superlative_question_names_the_one_it_picked():
    boxes = [obj("b_small", "box", 1, 1, size=(0.3, 0.3, 0.3), attrs=["red"]),
             obj("b_big", "box", 6, 1, size=(0.6, 0.6, 0.5), attrs=["yellow"])]
    text = Q.properties(_g(), {"category": "box", "superlative": {"kind": "biggest", "anchor": None}}, "colour",
                        _world(boxes))
    assert "yellow" in text and "red" not in text and "office C" in text, text


def test_what_is_in_a_room_and_where_a_room_is():
    w = _world(here="kitchen")
    text = Q.room_contents(_g(), "office c", w)
    assert "office C" in text and "a chair" in text and "a lamp" in text and "table" not in text
    assert "rooms I know" in Q.room_contents(_g(), "garage", w)
    where = Q.where_room("storage room 2", w)
    assert "storage room 2" in where and "east of me" in where and "I am in the kitchen" in where
    assert Q.where_room("kitchen", w).startswith("I am in the kitchen")
