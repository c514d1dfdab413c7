"""Typed payloads of the JSON topics: decode checks keys and values, extras pass, encode round-trips."""
from __future__ import annotations

import json

import pytest

from agent.core import payloads as P
from agent.core.topics import decode


def test_reply_round_trip_keeps_extras_and_final_rule():
    r = P.Reply.decode(json.dumps({"text": "Got it.", "kind": "ack", "in_reply_to": "c-1", "task_id": "t1",
                                   "extra_key": [1, 2]}))
    assert r.kind == "ack" and not r.is_final and r.model_extra == {"extra_key": [1, 2]}
    assert json.loads(r.encode())["extra_key"] == [1, 2]
    assert P.Reply.decode('{"text": "done", "kind": "result"}').is_final
    assert not P.Reply.decode('{"text": "x", "kind": "answer", "final": false}').is_final


@pytest.mark.parametrize("data, where", [
    ('{"text": "x", "kind": "shout"}', "kind"),
    ('{"kind": "answer"}', "text"),
    ('not json {', "not JSON"),
    ('[1, 2]', "(top)"),
])
def test_bad_reply_names_the_field(data, where):
    with pytest.raises(P.PayloadError, match="Reply") as e:
        P.Reply.decode(data)
    assert where in str(e.value)


def test_status_values_are_checked():
    st = decode("/ten/status", json.dumps({"state": "navigating", "goal": {"id": "t1", "target_id": "box_1",
                                           "pose": [1.0, 2.0, 0.5]}, "progress": 0.25, "message": "",
                                           "stamp": 3.5, "fault": None}))
    assert st.goal.target_id == "box_1" and not st.terminal
    for bad in ({"state": "dancing"}, {"state": "idle", "progress": 1.5}, {"state": "idle", "goal": {"pose": [1, 2]}}):
        with pytest.raises(P.PayloadError):
            P.Status.decode(json.dumps(bad))
    assert set(P.TERMINAL_STATES) | set(P.ACTIVE_STATES) | {"idle"} == set(P.TEN_STATES)


def test_objects_and_detections():
    obj = {"id": "box_1", "label": "box", "confidence": 0.9, "position": [1, 2, 0.2], "bbox": [0, 0, 10, 10],
           "last_seen": 4.0, "room": "kitchen"}
    assert P.decode_dict(P.Objects, json.dumps([obj])) == [obj]          # the message's own dict back
    with pytest.raises(P.PayloadError, match="0.position"):
        P.Objects.decode(json.dumps([{**obj, "position": [1, 2]}]))
    with pytest.raises(P.PayloadError, match="confidence"):
        P.Objects.decode(json.dumps([{**obj, "confidence": 2}]))
    d = P.Detections.decode(json.dumps({"stamp": 1.0, "perception": "oracle", "objects": [obj]}))
    assert d.objects[0].label == "box"


def test_directive_nested_steps_and_motion():
    d = P.Directive.decode(json.dumps({"intent": "sequence", "steps": [
        {"intent": "move", "motion": {"kind": "rotate", "direction": "left", "amount": 90, "unit": "deg"}},
        {"intent": "navigate", "target": {"category": "door"}}], "id": "t3"}))
    assert d.steps[0].motion.amount == 90
    with pytest.raises(P.PayloadError, match="steps.0.motion.kind"):
        P.Directive.decode(json.dumps({"intent": "sequence", "steps": [{"intent": "move", "motion": {"kind": "fly"}}]}))
    with pytest.raises(P.PayloadError, match="intent"):
        P.Directive.decode('{"intent": "teleport"}')


def test_user_text_envelope():
    assert json.loads(P.user_text("hi", id="c-1")) == {"text": "hi", "id": "c-1"}
    assert json.loads(P.user_text("go", id="c-2", mode="conversation", choice="chair_2"))["mode"] == "conversation"
    with pytest.raises(P.PayloadError, match="mode"):
        P.user_text("go", id="c-3", mode="sleep")
    with pytest.raises(P.PayloadError, match="id"):
        P.user_text("go", id="x" * 201)
    assert set(P.USER_MODES) == {"command", "conversation"}


def test_llm_inputs_accept_what_the_payload_accepts():
    """The LLMNode's envelope reader and the payload agree on modes."""
    from agent.core.msgs import String
    from agent.llm.inputs import MODES, decode_request
    assert tuple(MODES) == P.USER_MODES
    assert decode_request(String(P.user_text("go", id="a", mode="conversation")), 4000).mode == "conversation"
    assert decode_request(String('{"text": "go", "id": "a", "mode": "sleep"}'), 4000).error
