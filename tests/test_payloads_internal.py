"""Payload models of the bench-only and bus-internal topics: decode checks, extras pass, errors name the field."""
from __future__ import annotations

import json

import pytest

from agent.core import payloads as P
from agent.core.bus.actions import GoalStatus


def test_collision_reads_the_wire_key_with_and_encodes_it_back() -> None:
    d = {"t": 1.5, "with": "wall", "position": [1.0, 2.0], "yaw": 0.1, "contact": [1.1, 2.0]}
    assert P.decode_dict(P.Collision, json.dumps(d)) == d
    c = P.Collision.decode(json.dumps(d))
    assert c.with_ == "wall" and json.loads(c.encode())["with"] == "wall"
    with pytest.raises(P.PayloadError, match="Collision: position"):
        P.Collision.decode(json.dumps({**d, "position": [1.0]}))


def test_sim_objects_takes_the_document_or_a_bare_list() -> None:
    doc = {"scene": "demo", "objects": [{"id": "a", "seg_id": 1}]}
    assert P.decode_dict(P.SimObjects, json.dumps(doc)) == doc
    assert P.SimObjects.decode(json.dumps(doc["objects"])).objects == doc["objects"]
    with pytest.raises(P.PayloadError, match="SimObjects: objects"):
        P.SimObjects.decode('{"objects": 3}')
    with pytest.raises(P.PayloadError, match="not JSON"):
        P.SimObjects.decode("{not json")


def test_vlm_status_counts_are_integers() -> None:
    st = {"perception": "oracle", "frames": 3, "rejected": {"info_focal": 2}, "repaired": {}, "extra": 1}
    assert P.decode_dict(P.VlmStatus, json.dumps(st)) == st
    with pytest.raises(P.PayloadError, match="rejected.info_focal"):
        P.VlmStatus.decode(json.dumps({"rejected": {"info_focal": "many"}}))


def test_action_result_statuses_are_the_goal_statuses() -> None:
    assert set(P.GOAL_STATUSES) == {s.value for s in GoalStatus}
    for s in GoalStatus:
        assert P.ActionResult.decode(json.dumps({"goal_id": "g", "status": s.value})).status == s.value
    with pytest.raises(P.PayloadError, match="ActionResult: status"):
        P.ActionResult.decode('{"goal_id": "g", "status": "done"}')
    with pytest.raises(P.PayloadError, match="ActionFeedback: goal_id"):
        P.ActionFeedback.decode('{"feedback": {}}')


def test_service_envelopes_need_an_id_and_keep_the_request_as_sent() -> None:
    req = P.ServiceRequest.decode(json.dumps({"id": "b-1", "bus": "b", "request": {"x": [1, 2]}}))
    assert req.request == {"x": [1, 2]} and req.bus == "b"
    with pytest.raises(P.PayloadError, match="ServiceRequest: id"):
        P.ServiceRequest.decode('{"request": {}}')
    assert P.ServiceResponse.decode('{"id": "b-1"}').ok is False   # no "ok": a failure
    assert P.ServiceResponse.decode('{"id": "b-1", "ok": true, "response": 3}').response == 3


def test_decode_entries_keeps_the_good_entries_and_names_the_bad() -> None:
    good = {"name": "kitchen", "polygon": [[0, 0], [1, 0], [1, 1]], "id": "kitchen"}
    rooms, bad = P.decode_entries(P.Room, json.dumps([good, {"polygon": []}, 5]))
    assert rooms == [good]
    assert len(bad) == 2 and bad[0].startswith("entry 1: Room: name")
    with pytest.raises(P.PayloadError, match="list"):
        P.decode_entries(P.Room, '{"rooms": []}')
