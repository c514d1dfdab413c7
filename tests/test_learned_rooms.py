"""Which room an object is in (issue L): centre in the outline, openings in every room they border, things
on an outline in the room their footprint overlaps; and room targets in the form the TEN's search reads."""
from __future__ import annotations

from agent.llm.config import LlmConfig
from agent.llm.grounding import Grounder
from agent.llm.nlu.compat import in_room_relation
from agent.llm.rooms import FloorPlan

# two rooms side by side sharing the wall x = 4: office A (0..4) and office B (4..8), 0 <= y <= 3
PLAN = [{"name": "office A", "id": "office_a", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]},
        {"name": "office B", "id": "office_b", "polygon": [[4, 0], [8, 0], [8, 3], [4, 3]]}]


def _grounder() -> Grounder:
    g = Grounder(LlmConfig(use_embeddings=False))
    g.plan = FloorPlan.from_json(PLAN)
    return g


def _obj(i: str, label: str, x: float, y: float, size=(0.4, 0.4, 0.4)) -> dict:
    return {"id": i, "label": label, "attributes": [], "position": [x, y, 0.5], "size": list(size)}


def _names(g: Grounder, o: dict) -> list[str]:
    return sorted(r.name for r in g.rooms_of(o))


def test_an_object_inside_an_outline_is_in_that_room_only():
    g = _grounder()
    assert _names(g, _obj("c1", "chair", 3.8, 1.5)) == ["office A"]  # against the shared wall: still A only
    assert _names(g, _obj("c2", "chair", 4.3, 1.5)) == ["office B"]


def test_a_window_on_an_outer_wall_is_in_the_room_it_borders():
    g = _grounder()
    win = _obj("w", "window", 8.0, 1.3, size=(1.0, 0.14, 1.2))  # centre exactly on B's outer wall
    assert _names(g, win) == ["office B"]
    cands, why = g.in_room([win], "office B")
    assert cands == [win] and not why
    assert g.in_room([win], "office A")[0] == []


def test_a_door_in_a_shared_wall_is_in_both_rooms():
    g = _grounder()
    door = _obj("d", "door", 4.0, 1.5, size=(0.1, 0.9, 2.0))
    assert _names(g, door) == ["office A", "office B"]


def test_a_centre_just_outside_every_outline_counts_in_the_room_it_touches_else_the_nearest():
    g = _grounder()
    assert _names(g, _obj("p", "plant", 8.1, 1.0)) == ["office B"]  # 0.1 m out, half footprint 0.2 m
    assert _names(g, _obj("far", "bench", 12.0, 1.0)) == ["office B"]  # outside everything: the nearest room


def test_grounding_picks_the_object_in_the_named_room_not_the_nearer_one():
    g = _grounder()
    objs = [_obj("plant_a", "plant", 1.0, 1.0), _obj("plant_b", "plant", 8.05, 2.0)]
    r = g.ground({"category": "plant", "room": "office B"}, objs, (1.0, 1.5, 0.0))
    assert r.status == "found" and r.object["id"] == "plant_b"


def test_an_object_in_a_room_also_carries_relation_in_for_the_search():
    d = in_room_relation({"intent": "navigate", "target": {"category": "plant", "room": "lounge"}})
    assert d["target"]["room"] == "lounge"
    assert d["target"]["relation"] == {"type": "in", "anchor": {"category": "lounge"}}
    kept = in_room_relation({"intent": "navigate", "target": {"category": "lamp", "room": "lounge",
                                                              "relation": {"type": "next_to",
                                                                           "anchor": {"category": "sofa"}}}})
    assert kept["target"]["relation"]["type"] == "next_to"  # an explicit relation is never replaced
    room = in_room_relation({"intent": "navigate", "target": {"category": "room", "room": "kitchen"}})
    assert "relation" not in room["target"]
    q = in_room_relation({"intent": "locate", "question": "count", "target": {"category": "plant", "room": "lounge"}})
    assert "relation" not in q["target"]  # a question is answered from memory: only motion goes to the TEN
    seq = in_room_relation({"intent": "sequence", "steps": [d, {"intent": "find", "target": {"category": "box",
                                                                                              "room": "lab 2"}}]})
    assert seq["steps"][1]["target"]["relation"]["anchor"]["category"] == "lab 2"
