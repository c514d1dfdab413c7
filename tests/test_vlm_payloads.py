"""The VLMNode's JSON inputs go through agent.core.payloads: bad ones are refused with a warning, never fatal."""
from __future__ import annotations

import json
import logging

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import String
from vlmnode.config import VlmConfig
from vlmnode.node import VLMNode

KITCHEN = {"name": "kitchen", "id": "kitchen", "polygon": [[0, 0], [4, 0], [4, 3], [0, 3]]}


def _deliver(bus: InProcBus) -> None:
    while bus.spin_once(max_wait=0.01):
        pass


def test_floor_plan_keeps_good_rooms_and_skips_a_malformed_entry(caplog) -> None:
    bus = InProcBus(realtime_factor=None)
    node = VLMNode(bus, VlmConfig(backend="learned"))
    with caplog.at_level(logging.WARNING):
        bus.publish("/map/rooms", String(json.dumps([KITCHEN, {"polygon": "nope"}])), LATCHED_QOS)
        _deliver(bus)
    assert [name for name, _ in node.backend.rooms] == ["kitchen"]
    assert "entry 1: Room" in caplog.text and bus.errors == []
    bus.publish("/map/rooms", String('{"rooms": "not a list"}'), LATCHED_QOS)  # off-contract: refused whole
    _deliver(bus)
    assert [name for name, _ in node.backend.rooms] == ["kitchen"] and bus.errors == []


def test_sim_objects_that_break_the_model_leave_the_oracle_as_it_was(caplog) -> None:
    bus = InProcBus(realtime_factor=None)
    node = VLMNode(bus, VlmConfig(backend="oracle"))
    obj = {"id": "cup_1", "seg_id": 3, "category": "cup", "position": [1, 1, 0.8], "size": [0.1, 0.1, 0.1]}
    bus.publish("/sim/objects", String(json.dumps({"scene": "t", "objects": [obj]})), LATCHED_QOS)
    _deliver(bus)
    before = dict(node.backend.by_seg)
    assert 3 in before
    with caplog.at_level(logging.WARNING):
        bus.publish("/sim/objects", String(json.dumps({"objects": 7})), LATCHED_QOS)
        _deliver(bus)
    assert node.backend.by_seg == before and "SimObjects: objects" in caplog.text and bus.errors == []
