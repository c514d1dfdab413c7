"""The `--llm learned` path on requests where model and rules share the work (committed weights)."""
from __future__ import annotations

import pytest

from agent.llm import schema


@pytest.fixture(scope="module")
def backend():
    from agent.llm.backends import make_backend
    from agent.llm.config import LlmConfig
    return make_backend("learned", LlmConfig())


def _parse(backend, text: str) -> dict:
    d, src = backend.parse_with_source(text)
    assert src == "learned" and not schema.errors(d), (text, d)
    return d


def test_motion_to_a_thing_in_a_room_carries_the_room_both_ways(backend):
    d = _parse(backend, "go to the plant in the lounge and then to the green chair in the meeting room")
    assert d["intent"] == "sequence" and len(d["steps"]) == 2
    for step, room in zip(d["steps"], ("lounge", "meeting room")):
        assert step["target"]["room"] == room
        assert step["target"]["relation"] == {"type": "in", "anchor": {"category": room}}  # what the TEN reads


def test_the_rules_split_is_read_step_by_step_by_the_model(backend):
    d = _parse(backend, "Go to the entrance, then go to the kitchen")
    assert d["intent"] == "sequence"
    assert d["steps"][1]["target"] == {"category": "room", "room": "kitchen"}  # a room goal, not a thing


def test_the_rules_direction_fills_in_a_misheard_one(backend):
    d = _parse(backend, "turn lift")
    assert d["intent"] == "move" and d["motion"]["kind"] == "rotate" and d["motion"]["direction"] == "left"
