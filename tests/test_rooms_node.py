"""The LLMNode with a floor plan on /map/rooms (in-process bus, scripted objects and TEN), with both the
rules and the learned backend: grounding reads either one's form."""
from __future__ import annotations

import pytest

from agent.core.bus import LATCHED_QOS
from agent.llm.config import LlmConfig
from agent.core.msgs import String, json_msg
from test_llm_node import Rig

PLAN = [{"name": "living room", "id": "living_room", "polygon": [[-3, -2], [4.3, -2], [4.3, 3], [-3, 3]]},
        {"name": "kitchen", "id": "kitchen", "polygon": [[4.3, -2], [9, -2], [9, 3], [4.3, 3]]},
        {"name": "office A", "id": "office_a", "polygon": [[9, -2], [12, -2], [12, 3], [9, 3]]}]


@pytest.fixture(params=["rules", "learned"])
def backend(request) -> str:
    return request.param


def _rig(backend: str) -> Rig:
    rig = Rig(cfg=LlmConfig(backend=backend))
    pub = rig.t.create_publisher(String, "/map/rooms", LATCHED_QOS)
    pub.publish(json_msg(PLAN))
    rig.spin()
    return rig


def _inside(p, poly) -> bool:
    xs, ys = [q[0] for q in poly], [q[1] for q in poly]
    return min(xs) < p[0] < max(xs) and min(ys) < p[1] < max(ys)


def test_go_to_a_room_sends_a_point_inside_it(backend):
    rig = _rig(backend)
    out = rig.say("go to the kitchen")
    assert out and out[0]["kind"] == "ack", out
    d = rig.directives[-1]
    assert d["intent"] == "navigate" and d["room"]["name"] == "kitchen" and "target_id" not in d
    assert _inside(d["target_point"], PLAN[1]["polygon"]) and len(d["target_point"]) == 3
    assert "kitchen" in out[0]["text"]


def test_an_unknown_room_lists_the_rooms_and_sends_nothing(backend):
    rig = _rig(backend)
    out = rig.say("go to office C")
    assert out[-1]["kind"] == "error" and "office A" in out[-1]["text"] and "kitchen" in out[-1]["text"], out
    assert rig.directives == []


def test_find_in_a_room_carries_the_room_for_the_search(backend):
    rig = _rig(backend)
    rig.say("find a plant in the kitchen")
    d = rig.directives[-1]
    assert d["intent"] == "find" and d["room"]["id"] == "kitchen" and len(d["room"]["polygon"]) == 4
    assert d["target"]["relation"] == {"type": "in", "anchor": {"category": "kitchen"}}


def test_an_object_in_a_room_is_found_by_the_polygon_not_an_object_called_kitchen(backend):
    rig = _rig(backend)
    rig.say("go to the chair in the kitchen")
    d = rig.directives[-1]
    assert d["target_id"] == "chair_2" and d["room"]["name"] == "kitchen"


def test_capabilities_do_not_move(backend):
    rig = _rig(backend)
    out = rig.say("what can you do?")
    assert out[-1]["kind"] == "answer" and "I can go to" in out[-1]["text"] and rig.directives == []


def test_the_chair_in_the_living_room_is_the_other_one(backend):
    rig = _rig(backend)
    rig.say("go to the chair in the living room")
    assert rig.directives[-1]["target_id"] == "chair_1"


def test_an_object_in_an_unknown_room_is_neither_searched_nor_driven_to(backend):
    rig = _rig(backend)
    out = rig.say("find a lamp in the garage")
    assert out[-1]["kind"] == "error" and "garage" in out[-1]["text"] and "office A" in out[-1]["text"], out
    assert rig.directives == []


def test_a_numbered_room_in_the_sentence(backend):
    rig = _rig(backend)
    plan = [*PLAN, {"name": "storage room 2", "id": "storage_room_2", "polygon": [[-3, 3], [4.3, 3], [4.3, 6], [-3, 6]]}]
    rig.t.create_publisher(String, "/map/rooms", LATCHED_QOS).publish(json_msg(plan))
    rig.spin()
    rig.say("go to storage room two")
    d = rig.directives[-1]
    assert d["room"]["name"] == "storage room 2" and _inside(d["target_point"], plan[-1]["polygon"])


def test_between_two_things_is_a_point_the_ten_can_drive_to(backend):
    rig = _rig(backend)
    rig.say("go between the sofa and the table")
    d = rig.directives[-1]
    assert d["intent"] == "navigate" and "target_id" not in d, d
    x, y, yaw = d["target_point"]
    assert (x, y) == (0.25, 1.0)  # midway between sofa_1 (-1.5, 1.0) and table_1 (2.0, 1.0)
    from ten.config import TenConfig
    from ten.tasks import task_from_directive
    task = task_from_directive(d, "t", {}, TenConfig())
    assert task.kind == "goto" and (task.goal.x, task.goal.y) == (0.25, 1.0)


def test_a_later_step_searching_an_unseen_thing_keeps_its_room(backend):
    """A sequence's step that names an unseen object becomes a search, still in the named room."""
    rig = _rig(backend)
    rig.say("go to the sofa and then go to the plant in the kitchen")
    assert rig.directives and rig.directives[0]["intent"] == "navigate", rig.replies
    rig.status(rig.directives[0]["id"], "succeeded")
    d = rig.directives[-1]
    assert d["intent"] == "find" and d["room"]["id"] == "kitchen", d
    assert d["target"]["relation"]["type"] == "in"
