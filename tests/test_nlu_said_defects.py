"""nacbot-nlu's defect groups of issue L, session 5, each as a phenomenon through the whole `--llm learned` path:
questions about the robot's own state, polite stops, trailing remarks; attributes after the name, two-word and
taken-back attributes; compound names said whole; vague and imperial amounts; rooms as a search's scope, turn
fractions and 'X after Y'. Parse, and through the LLMNode what is sent (or that nothing moves) and said.

Every phrasing here was written for these tests, not taken from any evaluation set (dev held-out, paraphrase
suite, the tuning probes).
"""
from __future__ import annotations

import pytest

from agent.core.bus import LATCHED_QOS
from agent.core.msgs import String, json_msg
from agent.llm.nlu import np_said, remarks
from agent.llm.nlu.evaluate import as_labels
from agent.llm.nlu.parser import continued_names
from test_llm_node import Rig


def _parse(b, text: str) -> dict:
    return b.parse_with_source(text)[0]


def _target(d: dict) -> dict:
    return {k: v for k, v in (d.get("target") or {}).items() if v not in (None, [], {})}


# ---------------------------------------------------------------- 1. wrong class
@pytest.mark.parametrize("text", ["how's your battery doing", "battery level?", "what's your charge at", "do you need "
                                  "a recharge", "how much power do you have left", "are you working on anything",
                                  "are you stuck right now?", "r u busy"])
def test_questions_about_the_robot_itself_are_status_questions(learned, text):
    assert _parse(learned, text)["intent"] == "state"


@pytest.mark.parametrize("text", ["where is the charging dock?", "go to the charger", "go plug yourself in"])
def test_a_question_or_request_about_a_charger_is_not_a_status_question(text):
    assert not remarks.is_self_question(text)


@pytest.mark.parametrize("text", ["that'll do, cheers", "okay, that will be all, thank you", "right there is fine",
                                  "lovely, you can stop now please", "no need to go any further", "hang on a second",
                                  "don't go any further", "great, that's far enough robot"])
def test_polite_and_indirect_stops_are_stops(learned, text):
    assert _parse(learned, text)["intent"] == "stop"


@pytest.mark.parametrize("text,want", [
    ("drive over to the bookcase, thanks ever so much", ("navigate", "bookcase")),
    ("find the blue bucket, it's freezing in this place", ("find", "bucket")),
    ("head to the wardrobe, there's no hurry", ("navigate", "wardrobe")),
    ("go to the armchair, the kids are watching telly on the sofa", ("navigate", "armchair")),
    ("find the torch, i can barely see anything", ("find", "torch")),
    ("go over to the dresser, take your time", ("navigate", "dresser")),
])
def test_a_trailing_remark_is_no_step_and_no_thing(learned, text, want):
    d = _parse(learned, text)
    assert (d["intent"], _target(d).get("category")) == want, d


@pytest.mark.parametrize("text", ["find the stapler, i reckon it's on the shelf", "go to the cup, it's the red one",
                                  "spin left, no wait, right", "go to the bin, right next to the door",
                                  "walk down the hall, take a left, and it's on your right"])
def test_what_says_where_or_which_is_no_remark(text):
    assert remarks.without_remark(text) == text


def test_a_remark_after_two_steps_leaves_two_steps(learned):
    d = _parse(learned, "go to the fridge and then the oven, much appreciated")
    assert [_target(s).get("category") for s in d["steps"]] == ["fridge", "oven"], d


# ---------------------------------------------------------------- 2. attributes
@pytest.mark.parametrize("text,cat,attrs", [
    ("go to the bucket, the orange one", "bucket", ["orange"]),
    ("find the stool which is wooden", "stool", ["wooden"]),
    ("head to the bin that's green", "bin", ["green"]),
    ("go to the cabinet -- the metal one", "cabinet", ["metal"]),
    ("find the kettle, it's black", "kettle", ["black"]),
    ("go to the brushed steel bin", "bin", ["brushed steel"]),
    ("find the navy blue cushion", "cushion", ["navy blue"]),
    ("go to the pale yellow chair", "chair", ["pale yellow"]),
    ("go to the solid oak cupboard", "cupboard", ["solid oak"]),
    ("go to the green, no sorry, the purple box", "box", ["purple"]),
    ("find the big, i mean the small cushion", "cushion", ["small"]),
    ("go to the white bin, no wait, the black one", "bin", ["black"]),
])
def test_attributes_after_the_name_two_word_and_taken_back(learned, text, cat, attrs):
    t = _target(_parse(learned, text))
    assert (t.get("category"), t.get("attributes")) == (cat, attrs), t


def test_attributes_said_apart_stay_apart_and_a_different_thing_is_no_correction():
    assert np_said.joined(["light", "blue"], "the light, blue lamp") == ["light", "blue"]
    assert remarks.attribute_taken_back("go to the red box, no, the blue chair") == \
        "go to the red box, no, the blue chair"


# ---------------------------------------------------------------- 3. compound names
def test_a_name_tag_after_an_anchor_continues_the_anchor():
    assert continued_names(["O", "B-TGT", "B-REL", "O", "B-ANC", "B-TGT"]) == \
        ["O", "B-TGT", "B-REL", "O", "B-ANC", "I-ANC"]
    assert continued_names(["O", "B-ANC", "B-TGT"]) == ["O", "B-ANC", "B-TGT"]  # no thing named before it


@pytest.mark.parametrize("text,cat,anchor", [
    ("go to the bucket beside the kitchen sink", "bucket", "kitchen sink"),
    ("find the radio next to the back door", "radio", "back door"),
    ("go to the plant near the office door", "plant", "office door"),
    ("go to the tray on the kitchen counter", "tray", "kitchen counter"),
])
def test_a_compound_anchor_is_one_name_and_the_thing_stays_the_thing(learned, text, cat, anchor):
    t = _target(_parse(learned, text))
    assert (t.get("category"), t["relation"]["anchor"]["category"]) == (cat, anchor), t


@pytest.mark.parametrize("np,text,want", [
    ({"category": "door", "attributes": ["front"]}, "wait at the front door", {"category": "front door"}),
    ({"category": "counter", "room": "kitchen"}, "the kitchen counter", {"category": "kitchen counter"}),
    ({"category": "counter", "room": "kitchen"}, "the counter in the kitchen", {"category": "counter", "room": "kitchen"}),
    ({"category": "door", "attributes": ["red", "front"]}, "the red front door", {"category": "front door",
                                                                                 "attributes": ["red"]}),
])
def test_a_vocabulary_compound_said_whole_is_one_name(np, text, want):
    assert np_said.rejoined(np, text) == want


# ---------------------------------------------------------------- 4. amounts
@pytest.mark.parametrize("text,kind,amount,vague", [
    ("scoot forward a touch", "forward", 0.2, True),
    ("reverse a tad", "backward", 0.2, True),
    ("rotate right a wee bit", "rotate", 15.0, True),
    ("roll forward a couple of metres", "forward", 2.0, False),
    ("back up roughly a foot", "backward", 0.305, False),
    ("move forward four feet", "forward", 1.219, False),
    ("go forward 30 inches", "forward", 0.762, False),
    ("drive ahead three yards", "forward", 2.743, False),
])
def test_vague_and_imperial_amounts(learned, text, kind, amount, vague):
    d = _parse(learned, text)
    m = d["motion"]
    assert (m["kind"], round(m["amount"], 3), bool(d.get("vague_amount"))) == (kind, amount, vague), d
    assert (as_labels(d)["motion"]["amount"] is None) == vague  # no number said: none in the label space


def test_the_reply_says_the_default_amount_used():
    r = Rig()
    out = r.say("move forward a smidge")
    assert r.directives and r.directives[-1]["motion"]["amount"] == pytest.approx(0.2)
    assert "0.2 m" in out[-1]["text"] and "default" in out[-1]["text"], out


@pytest.mark.parametrize("text,deg", [("turn left a third of a circle", 120.0), ("rotate two thirds of a turn "
                                                                                 "to the right", 240.0),
                                      ("turn right a quarter of a rotation", 90.0)])
def test_a_fraction_of_a_turn_is_that_fraction_of_360(learned, text, deg):
    assert _parse(learned, text)["motion"]["amount"] == pytest.approx(deg)


# ---------------------------------------------------------------- 5. rooms as scope, 'after'
@pytest.mark.parametrize("text,cat,room", [
    ("search the north wing for the green bucket", "bucket", "north wing"),
    ("have a look in the conservatory for my hat", "hat", "conservatory"),
    ("check the garage for the toolbox", "toolbox", "garage"),
    ("comb office 3b for the stapler", "stapler", "office 3b"),
])
def test_the_room_searched_is_the_scope(learned, text, cat, room):
    d = as_labels(_parse(learned, text))
    t = _target(d)
    assert (d["intent"], t.get("category"), t.get("room"), t.get("relation")) == ("find", cat, room, None), d


def test_a_thing_searched_inside_another_thing_keeps_the_relation(learned):
    t = _target(_parse(learned, "check the drawer for the scissors"))
    assert np_said.room_scope("check the drawer for the scissors") is None
    assert t.get("category") == "scissors" and t.get("room") != "drawer", t


def test_a_thing_in_a_room_word_is_in_that_room():
    np = {"category": "hose", "relation": {"type": "in", "anchor": {"category": "shed"}}}
    assert np_said.room_of_in(np) == {"category": "hose", "room": "shed"}
    np = {"category": "spoon", "relation": {"type": "in", "anchor": {"category": "drawer"}}}
    assert np_said.room_of_in(np) == np


def test_the_step_after_after_is_done_first(learned):
    d = _parse(learned, "drive to the printer after the fridge")
    assert [_target(s).get("category") for s in d["steps"]] == ["fridge", "printer"], d
    assert not np_said.said_after("go to the printer and after that the fridge")


def _sq(x):
    return [[x, 0], [x + 3, 0], [x + 3, 3], [x, 3]]


PLAN = [{"name": n, "id": n.lower().replace(" ", "_"), "polygon": _sq(4 * i)}
        for i, n in enumerate(["North Wing", "kitchen"])]
OBJS = [{"id": "sofa_1", "label": "sofa", "confidence": 0.9, "attributes": [], "position": [9.5, 1.5, 0.4],
         "size": [2.0, 0.9, 0.8]}]


def _planned() -> Rig:
    r = Rig(objects=OBJS)
    r.t.create_publisher(String, "/map/rooms", LATCHED_QOS).publish(json_msg(PLAN))
    r.spin()
    return r


def test_the_node_searches_the_named_room():
    r = _planned()
    r.say("search the north wing for the green bucket")
    d = r.directives[-1]
    assert d["intent"] == "find" and d["target"]["category"] == "bucket" and d["room"]["name"] == "North Wing", d


def test_a_search_scope_the_building_lacks_is_said_and_nothing_moves():
    r = _planned()
    out = r.say("search the east wing for the green bucket")
    assert r.directives == [] and "I don't know a room called" in out[-1]["text"], out


# ---------------------------------------------------------------- more of the same groups
def test_a_named_robot_is_stopped_politely_too(learned):
    assert _parse(learned, "nacbot, that will do thank you")["intent"] == "stop"


def test_an_attribute_aside_before_a_relation_keeps_one_thing(learned):
    d = _parse(learned, "go to the vase, the one that's green, on the shelf")
    t = _target(d)
    assert (d["intent"], t.get("category"), t.get("attributes"), t["relation"]["anchor"]["category"]) == \
        ("navigate", "vase", ["green"], "shelf"), d


@pytest.mark.parametrize("text,attrs", [("find the jug that is made of glass", ["glass"]),
                                        ("go to the stainless-steel bin", ["stainless steel"])])
def test_made_of_and_hyphenated_materials(learned, text, attrs):
    assert _target(_parse(learned, text)).get("attributes") == attrs


def test_the_whole_house_is_no_room(learned):
    t = _target(as_labels(_parse(learned, "search the whole house for the remote")))
    assert t.get("category") == "remote" and not t.get("room") and not t.get("relation"), t


@pytest.mark.parametrize("text,m", [("go forward a yard and a half", 1.3716), ("back up two feet and a half", 0.762)])
def test_and_a_half_adds_half_a_unit(learned, text, m):
    assert _parse(learned, text)["motion"]["amount"] == pytest.approx(m, abs=0.002)


@pytest.mark.parametrize("text,cat", [("head over to the bathroom robot", "bathroom"),
                                      ("drive to the garage nacbot", "garage")])
def test_the_robot_addressed_after_a_room_is_no_thing_in_it(learned, text, cat):
    assert _target(_parse(learned, text)) == {"category": "room", "room": cat}


@pytest.mark.parametrize("text,cat", [("go over to the bookcase and stay there", "bookcase"),
                                      ("drive to the radiator and wait there for me", "radiator")])
def test_staying_at_the_goal_is_no_stop_and_no_step(learned, text, cat):
    d = _parse(learned, text)
    assert (d["intent"], _target(d).get("category")) == ("navigate", cat), d


def test_a_stop_after_a_motion_with_no_goal_stays_in_the_text():
    assert remarks.without_stay("go forward and stop") == "go forward and stop"


@pytest.mark.parametrize("text", ["drive to the pantry, never mind", "find my wallet, only joking",
                                  "go over to the desk. actually, forget it"])
def test_a_request_taken_back_as_it_is_said_is_called_off(learned, text):
    assert _parse(learned, text)["intent"] == "stop"


def test_a_taken_back_request_sends_no_goal_through_the_node():
    r = Rig()
    r.say("go to the red box, never mind")
    assert not [d for d in r.directives if d.get("intent") in ("navigate", "find")], r.directives


@pytest.mark.parametrize("text", ["it would be wonderful if you stopped", "i'd appreciate it if you halted now"])
def test_a_stop_asked_as_a_wish_is_a_stop(learned, text):
    assert _parse(learned, text)["intent"] == "stop"


@pytest.mark.parametrize("text,want", [
    ("drive to the front door as someone's at the bell", ("navigate", "front door")),
    ("go to the window because the cat is on the table", ("navigate", "window")),
    ("head to the pantry, i fancy a biscuit from the tin", ("navigate", "pantry")),
])
def test_a_reason_or_wish_after_a_request_names_no_thing(learned, text, want):
    d = _parse(learned, text)
    t = _target(d)
    assert (d["intent"], t.get("category") if t.get("category") != "room" else t.get("room")) == want, d


def test_as_far_as_is_no_reason():
    assert remarks.without_reason("drive forward as far as the wall") == "drive forward as far as the wall"


@pytest.mark.parametrize("text,cat", [("drive to the dresser- no, the wardrobe", "wardrobe"),
                                      ("go to the- sorry, the bookcase", "bookcase"),
                                      ("find the remote, no, my phone", "phone")])
def test_the_thing_said_last_after_a_correction_is_the_one(learned, text, cat):
    d = _parse(learned, text)
    assert d["intent"] in ("navigate", "find") and _target(d).get("category") == cat, d


def test_a_filler_before_the_one_is_no_correction():
    assert remarks.noun_taken_back("go to the lamp, um, the one by the bed") == "go to the lamp, um, the one by the bed"


@pytest.mark.parametrize("text,deg", [("spin round twice", 720.0), ("do a circle three times", 1080.0)])
def test_whole_turns_counted(learned, text, deg):
    assert _parse(learned, text)["motion"]["amount"] == pytest.approx(deg)


def test_a_question_with_a_stop_word_in_it_is_still_a_question(learned):
    d = _parse(learned, "where is stay the kettle")
    assert d["intent"] == "locate" and _target(d).get("category") == "kettle", d


@pytest.mark.parametrize("text,direction", [("pivot left", "left"), ("pivot to the right a bit", "right")])
def test_a_word_starting_with_pi_is_no_arithmetic(learned, text, direction):
    d = _parse(learned, text)
    assert d["intent"] == "move" and d["motion"]["direction"] == direction, d


@pytest.mark.parametrize("text,cat,room", [("take me over to the bedroom lamp", "lamp", "bedroom"),
                                           ("find the bathroom towel", "towel", "bathroom")])
def test_a_room_word_before_a_thing_is_its_room(learned, text, cat, room):
    t = _target(as_labels(_parse(learned, text)))
    assert (t.get("category"), t.get("room")) == (cat, room), t


def test_an_unseen_thing_of_a_room_compound_is_searched_for_in_that_room():
    r = _planned()  # a kitchen, no lamp seen
    r.say("head to the kitchen lamp")
    d = r.directives[-1] if r.directives else {}
    assert d.get("intent") == "find" and d["target"]["category"] == "lamp" and d["room"]["name"] == "kitchen", \
        (r.directives, r.replies)
