"""Rooms and spatial grounding on plain object lists and room polygons (fast; no world, no model)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from agent.llm.grounding import Grounder
from agent.llm.nlu.compat import compat
from agent.llm.rooms import FloorPlan, goal_point, seen_fraction, words_of
from agent.llm.spatial import is_on, relation_distance

PLAN = [
    {"name": "kitchen", "id": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
     "doors": [{"id": "door_1", "segment": [[4, 1.5], [4, 2.4]], "connects": ["kitchen", "office C"]}],
     "windows": [{"id": "window_1", "segment": [[1, 4], [2.5, 4]], "connects": ["kitchen"]}]},
    {"name": "office C", "id": "office_c", "polygon": [[4, 0], [8, 0], [8, 4], [4, 4]], "doors": [], "windows": []},
    {"name": "storage room 2", "id": "storage_room_2", "polygon": [[8, 0], [12, 0], [12, 4], [8, 4]],
     "doors": [], "windows": []},
    {"name": "living room", "id": "living_room", "polygon": [[0, 4], [8, 4], [8, 9], [0, 9]], "doors": [], "windows": []},
]


def obj(oid, label, x, y, z=0.4, size=(0.45, 0.45, 0.8), attrs=()):
    return {"id": oid, "label": label, "position": [x, y, z], "size": list(size), "attributes": list(attrs)}


TABLE = obj("table_1", "table", 2.0, 2.0, 0.375, (1.2, 0.8, 0.75), ["wooden"])
OBJECTS = [
    TABLE,
    obj("box_on", "box", 2.1, 2.0, 0.85, (0.2, 0.2, 0.2), ["blue"]),        # on the table
    obj("box_beside", "box", 1.0, 1.2, 0.2, (0.4, 0.4, 0.4), ["green"]),    # beside it, on the floor
    obj("chair_1", "chair", 1.8, 3.5, attrs=["red"]),                       # near the window
    obj("chair_2", "chair", 3.5, 0.5, attrs=["blue"]),                      # far from it, by the door side
    obj("chair_3", "chair", 6.0, 2.0, attrs=["green"]),                     # in office C
    obj("lamp_1", "lamp", 5.0, 7.0, 0.7, (0.3, 0.3, 1.4)),                  # in the living room
    obj("lamp_2", "lamp", 6.0, 1.0, 0.7, (0.3, 0.3, 1.4)),                  # in office C
    obj("plant_1", "plant", 3.7, 2.0, 0.5, (0.3, 0.3, 1.0)),                # next to the door
]


@pytest.fixture
def grounder():
    g = Grounder()
    g.plan = FloorPlan.from_json(PLAN)
    return g


@pytest.mark.parametrize("words, name", [
    ("the kitchen", "kitchen"), ("Kitchen", "kitchen"), ("office c", "office C"), ("Office C", "office C"),
    ("storage room 2", "storage room 2"), ("storage room two", "storage room 2"), ("the lounge", "living room"),
    ("living room", "living room"), ("storeroom 2", "storage room 2")])
def test_room_words_match_the_floor_plan(words, name):
    m = FloorPlan.from_json(PLAN).match(words)
    assert [r.name for r in m.rooms] == [name], (words, m)


@pytest.mark.parametrize("words", ["office d", "storage room 3", "garage", "the bathroom"])
def test_rooms_the_plan_lacks_match_nothing(words):
    assert FloorPlan.from_json(PLAN).match(words).rooms == []


def test_letters_survive_but_articles_go():
    assert words_of("office a") == (["office"], ["a"])
    assert words_of("a kitchen") == (["kitchen"], [])
    assert words_of("storage_room_2") == (["storage"], ["2"])


def test_goal_point_is_free_and_well_inside():
    plan = FloorPlan.from_json(PLAN)
    kitchen = plan.match("kitchen").rooms[0]
    p = goal_point(kitchen, OBJECTS)
    assert p is not None and kitchen.contains(*p)
    assert 0.5 <= p[0] <= 3.5 and 0.5 <= p[1] <= 3.5, "well inside the walls"
    for o in OBJECTS:
        if o["position"][2] - o["size"][2] / 2 < 0.5:  # floor-standing things
            assert math.hypot(p[0] - o["position"][0], p[1] - o["position"][1]) > 0.5, o["id"]


def test_goal_point_avoids_occupied_map_cells_and_prefers_seen_free_ones():
    plan = FloorPlan.from_json(PLAN)
    office = plan.match("office c").rooms[0]
    res, origin = 0.1, (0.0, 0.0)
    occ = np.zeros((40, 120), bool)
    occ[5:35, 50:70] = True  # a big obstacle in the middle of office C (x 5..7, y 0.5..3.5)
    free = np.zeros_like(occ)
    free[:, 40:50] = True  # only a strip by its west wall has been seen free
    p = goal_point(office, [], (occ, free, origin, res))
    assert p is not None and office.contains(*p)
    assert not (5.0 - 0.25 <= p[0] <= 7.0 + 0.25 and 0.25 <= p[1] <= 3.75)
    # seen: the free strip (4 m²) and the obstacle (6 m²) of 16 m²
    assert seen_fraction(office, (occ, free, origin, res)) == pytest.approx(10 / 16, abs=0.05)


def test_object_in_a_room_is_filtered_by_polygon(grounder):
    g = grounder.ground({"category": "lamp", "room": "lounge"}, OBJECTS)
    assert g.status == "found" and g.object["id"] == "lamp_1"
    g = grounder.ground({"category": "lamp", "room": "office c"}, OBJECTS)
    assert g.status == "found" and g.object["id"] == "lamp_2"
    # the rules' form ("in" a room word) reads the same, never as an object called lounge
    g = grounder.ground({"category": "lamp", "relation": {"type": "in", "anchor": {"category": "lounge"}}}, OBJECTS)
    assert g.status == "found" and g.object["id"] == "lamp_1"


def test_unknown_room_lists_the_known_ones(grounder):
    g = grounder.ground({"category": "lamp", "room": "garage"}, OBJECTS)
    assert g.status == "none" and "garage" in g.reason and "office C" in g.reason and "kitchen" in g.reason


def test_beside_is_not_on_everywhere(grounder):
    box_on, box_beside = OBJECTS[1], OBJECTS[2]
    assert is_on(box_on, TABLE) and not is_on(box_beside, TABLE)
    assert relation_distance(box_on, TABLE, "next_to", (0, 0, 0), 2.0) is None
    assert relation_distance(box_beside, TABLE, "next_to", (0, 0, 0), 2.0) is not None
    beside = grounder.ground({"category": "box", "relation": {"type": "next_to", "anchor": {"category": "table"}}}, OBJECTS)
    on = grounder.ground({"category": "box", "relation": {"type": "on", "anchor": {"category": "table"}}}, OBJECTS)
    near = grounder.ground({"category": "box", "relation": {"type": "near", "anchor": {"category": "table"}}}, OBJECTS)
    assert beside.object["id"] == "box_beside" and near.object["id"] == "box_beside"
    assert on.object["id"] == "box_on"


@pytest.mark.parametrize("sup, pose, want", [
    ({"kind": "closest", "anchor": {"category": "window"}}, (0, 0, 0), "chair_1"),   # window from the floor plan
    ({"kind": "farthest", "anchor": {"category": "window"}}, (0, 0, 0), "chair_2"),  # within the kitchen
    ({"kind": "closest", "anchor": None}, (3.5, 1.0, 0), "chair_2"),                 # nearest the robot
    ({"kind": "farthest", "anchor": None}, (3.5, 1.0, 0), "chair_1"),
    ({"kind": "leftmost", "anchor": None}, (0.5, 2.0, 0), "chair_1"),                # facing +x: +y is left
    ({"kind": "rightmost", "anchor": None}, (0.5, 2.0, 0), "chair_2")])
def test_superlatives_pick_one(grounder, sup, pose, want):
    g = grounder.ground({"category": "chair", "room": "kitchen", "superlative": sup}, OBJECTS, pose)
    assert g.status == "found" and g.object["id"] == want, (sup, g)


def test_biggest_and_tallest():
    objs = [obj("b1", "box", 1, 1, size=(0.3, 0.3, 0.3)), obj("b2", "box", 2, 1, size=(0.6, 0.6, 0.5)),
            obj("b3", "box", 3, 1, size=(0.2, 0.2, 0.9))]
    g = Grounder()
    assert g.ground({"category": "box", "superlative": {"kind": "biggest", "anchor": None}}, objs).object["id"] == "b2"
    assert g.ground({"category": "box", "superlative": {"kind": "smallest", "anchor": None}}, objs).object["id"] == "b1"
    assert g.ground({"category": "box", "superlative": {"kind": "tallest", "anchor": None}}, objs).object["id"] == "b3"


def test_structure_anchors_door_and_wall(grounder):
    g = grounder.ground({"category": "plant", "relation": {"type": "next_to", "anchor": {"category": "door"}}}, OBJECTS)
    assert g.status == "found" and g.object["id"] == "plant_1"
    middle, by_wall = obj("c_mid", "chair", 2.0, 1.0), obj("c_wall", "chair", 0.35, 2.0)
    for t in ({"category": "chair", "relation": {"type": "near", "anchor": {"category": "wall"}}},
              {"category": "chair", "superlative": {"kind": "closest", "anchor": {"category": "wall"}}}):
        g = grounder.ground(t, [middle, by_wall])
        assert g.status == "found" and g.object["id"] == "c_wall", t
    g = grounder.ground({"category": "chair", "superlative": {"kind": "farthest", "anchor": {"category": "wall"}}},
                        [middle, by_wall])
    assert g.object["id"] == "c_mid"


def test_compat_keeps_the_additive_fields():
    d = compat({"intent": "locate", "question": "placement",
                "target": {"category": None, "relation": {"type": "on", "anchor": {"category": "counter"}}}})
    assert d["target"] == {"category": "counter"} and d["placement"] == "on" and d["question"] == "placement"
    d = compat({"intent": "navigate", "target": {"category": "chair", "room": "kitchen",
                                                 "superlative": {"kind": "closest", "anchor": {"category": "window"}}}})
    assert d["target"]["room"] == "kitchen" and d["target"]["superlative"]["kind"] == "closest"
    assert "relation" not in d["target"]
    d = compat({"intent": "unknown", "unsupported": "follow"})
    assert d["refused"].startswith("I can't follow people") and "I can go to" in d["refused"]


def test_asking_back_tells_on_from_beside():
    plain = [dict(o, attributes=[]) for o in (OBJECTS[1], OBJECTS[2])]  # no colour to tell them apart
    g = Grounder().ground({"category": "box"}, [TABLE, *plain])
    assert g.status == "ambiguous"
    texts = {c["id"]: c["text"] for c in g.choices}
    assert texts == {"box_on": "the box on the table", "box_beside": "the box next to the table"}


def test_a_spot_on_a_side_of_an_object_is_free_and_on_that_side():
    from agent.llm.places import side_point
    sofa = obj("sofa_1", "sofa", 2.0, 2.0, 0.4, (2.0, 0.9, 0.8))
    plan = FloorPlan.from_json(PLAN)
    pose = (2.0, 0.2, math.pi / 2)  # south of the sofa, facing north (+y): left is -x
    spots = {side: side_point(sofa, side, pose, [sofa], plan) for side in ("behind", "in_front_of", "left_of", "right_of")}
    assert spots["behind"][1] > 2.45 + 0.3 and abs(spots["behind"][0] - 2.0) < 1e-6
    assert spots["in_front_of"][1] < 2.0 - 0.45 - 0.3
    assert spots["left_of"][0] < 2.0 - 1.0 - 0.3 and spots["right_of"][0] > 2.0 + 1.0 + 0.3
    for x, y, yaw in spots.values():
        assert plan.at(x, y).name == "kitchen"
        assert abs(math.atan2(2.0 - y, 2.0 - x) - yaw) < 1e-6  # facing the sofa
    wall_side = side_point(obj("s", "sofa", 2.0, 3.6, 0.4, (2.0, 0.5, 0.8)), "behind", pose, [], plan)
    assert wall_side is None, "behind it is the next room: no spot in the sofa's own room"
    blocked = side_point(sofa, "behind", pose, [sofa, obj("box", "box", 2.0, 3.1)], plan)
    assert blocked is None or math.hypot(blocked[0] - 2.0, blocked[1] - 3.1) > 0.4


def test_compat_turns_a_side_spot_into_the_anchor_with_its_side():
    d = compat({"intent": "navigate", "target": {"category": None, "relation": {"type": "behind",
                                                                                "anchor": {"category": "sofa"}}}})
    assert d["target"] == {"category": "sofa", "side": "behind"}
    d = compat({"intent": "navigate", "target": {"category": None, "relation": {"type": "next_to",
                                                                                "anchor": {"category": "door"}}}})
    assert d["target"] == {"category": "door"}


def test_closest_to_a_room_measures_to_its_outline(grounder):
    g = grounder.ground({"category": "chair", "superlative": {"kind": "closest", "anchor": {"category": "storage room 2"}}},
                        OBJECTS, (0, 0, 0))
    assert g.status == "found" and g.object["id"] == "chair_3"  # in office C, next door to storage room 2


def test_minilm_takes_a_room_only_when_close():
    from agent.llm.embed import get_embedder
    emb = get_embedder("", 1)
    plan = FloorPlan.from_json(PLAN + [{"name": "bathroom", "id": "bathroom",
                                        "polygon": [[8, 4], [12, 4], [12, 9], [8, 9]]}], embedder=emb)
    assert [r.name for r in plan.match("the restroom").rooms] == ["bathroom"]   # the synonym table
    assert [r.name for r in plan.match("the bath").rooms] == ["bathroom"]       # MiniLM alone, 0.74
    no_bath = FloorPlan.from_json(PLAN, embedder=emb)
    assert no_bath.match("the bathroom").rooms == [] and no_bath.match("garage").rooms == []  # not the hallway
    assert no_bath.match("livingroom").rooms == [] or no_bath.match("livingroom").rooms[0].name == "living room"
