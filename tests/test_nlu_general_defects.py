"""nacbot-nlu's general reading defects (issue L, session 4), each as a phenomenon: a sequence marker ends a
relation's anchor phrase; position qualifiers are said of a thing, never its name; rooms named unlike the floor
plan; unknown object words; self-corrected and arithmetic amounts. Parse, plan (the steps sent) and grounding.

Every phrasing here was written for these tests, not taken from any evaluation set (paraphrase suite, dev
held-out); the thresholds' tuning words are this file's own too.
"""
from __future__ import annotations

import pytest

from agent.core.bus import LATCHED_QOS
from agent.core.msgs import String, json_msg
from agent.llm.config import LlmConfig
from agent.llm.grounding import Grounder
from agent.llm.nlu import connectives, restated
from agent.llm.nlu.decode import decode
from agent.llm.nlu.phrase_repair import qualified, relation_words
from agent.llm.nlu.tags import words
from agent.llm.rooms import ROOM_MIN_SIM, FloorPlan
from test_llm_node import Rig


def _obj(oid, label, x, y, z=0.4, size=(0.5, 0.5, 0.8), attrs=()):
    return {"id": oid, "label": label, "confidence": 0.9, "attributes": list(attrs), "position": [x, y, z],
            "size": list(size)}


def _parse(b, text: str) -> dict:
    return b.parse_with_source(text)[0]


def _steps(d: dict) -> list[tuple]:
    out = []
    for s in d.get("steps") or [d]:
        t = s.get("target") or {}
        rel = t.get("relation") or {}
        out.append((s["intent"], t.get("category"), rel.get("type"), (rel.get("anchor") or {}).get("category")))
    return out


# ---------------------------------------------------------------- 1. a sequence marker ends the anchor phrase
@pytest.mark.parametrize("text,pieces", [
    ("drive to the jar on the worktop and then the radiator", ["drive to the jar on the worktop", "the radiator"]),
    ("the lamp by the armchair; next the bookcase", ["the lamp by the armchair", "the bookcase"]),
    ("the vase beside the mirror followed by the dresser", ["the vase beside the mirror", "the dresser"]),
    ("the cushion on the bench and after to the printer", ["the cushion on the bench", "to the printer"]),
    ("the pot near the stove, after that the sink, afterwards the fridge",
     ["the pot near the stove", "the sink", "the fridge"]),
])
def test_sequence_markers_separate_steps(text, pieces):
    assert connectives.split(text) == pieces


@pytest.mark.parametrize("text", ["go to the stool next to the piano", "head to the next door on the left",
                                  "first the oven, then the sink", "go to the sofa, no sorry, then the desk",
                                  "then go to the lamp"])
def test_no_marker_or_a_reordered_or_corrected_text_is_not_split_here(text):
    assert connectives.split(text) is None


def test_an_untagged_relation_word_before_an_anchor_is_the_relation():
    ws = words("the grey jug on the tall shelf")
    tags = ["O", "B-ATTR", "B-TGT", "O", "O", "B-AATTR", "B-ANC"]
    d = decode(ws, "navigate", relation_words(ws, tags), "")
    assert d["target"] == {"category": "jug", "attributes": ["grey"],
                           "relation": {"type": "on", "anchor": {"category": "shelf", "attributes": ["tall"]}}}


def test_an_untagged_between_before_two_anchors_is_the_relation():
    ws = words("head between the bed and the wardrobe")
    d = decode(ws, "navigate", ["O", "O", "O", "B-ANC", "O", "O", "B-ANC2"], "")
    assert d["target"]["relation"] == {"type": "between", "anchors": [{"category": "bed"}, {"category": "wardrobe"}]}


def test_a_step_whose_only_name_is_tagged_as_an_anchor_goes_to_it():
    ws = words("the piano")
    assert decode(ws, "navigate", ["O", "B-ANC2"], "")["target"] == {"category": "piano"}
    q = words("what is on the desk")  # a question keeps its anchor: the placement it asks about
    assert relation_words(q, ["O", "O", "O", "O", "B-ANC"], things_only=True) == ["O", "O", "B-REL", "O", "B-ANC"]


@pytest.mark.parametrize("text,want", [
    ("drive to the jar on the bench and then the radiator",
     [("navigate", "jar", "on", "bench"), ("navigate", "radiator", None, None)]),
    ("the lamp by the armchair; next the bookcase",
     [("navigate", "lamp", "near", "armchair"), ("navigate", "bookcase", None, None)]),
    ("the black kettle on the white counter, then the fridge",
     [("navigate", "kettle", "on", "counter"), ("navigate", "fridge", None, None)]),
    ("the pot near the stove, after that the sink, afterwards the bin",
     [("navigate", "pot", "near", "stove"), ("navigate", "sink", None, None), ("navigate", "bin", None, None)]),
    ("the vase beside the mirror followed by the dresser",
     [("navigate", "vase", "next_to", "mirror"), ("navigate", "dresser", None, None)]),
    ("go to the plant under the window and afterwards turn right",
     [("navigate", "plant", "under", "window"), ("move", None, None, None)]),
])
def test_the_learned_path_ends_an_anchor_at_a_sequence_marker(learned, text, want):
    d = _parse(learned, text)
    assert d["intent"] == "sequence" and _steps(d) == want, d
    assert "ask" not in d and "refused" not in d


PLACED = [_obj("table_1", "table", 2.0, 1.0, 0.375, (1.2, 0.8, 0.75)),
          _obj("mug_table", "mug", 2.1, 1.0, 0.8, (0.1, 0.1, 0.1), ["white"]),
          _obj("mug_floor", "mug", 4.0, -1.0, 0.05, (0.1, 0.1, 0.1), ["white"]),
          _obj("sofa_1", "sofa", -1.5, 1.0, 0.4, (2.0, 0.9, 0.8), ["grey"])]


def test_a_relation_then_another_step_plans_both_steps_and_grounds_each():
    """Through the LLMNode: the mug on the table (not the one on the floor), then the sofa (not a sofa 'on
    the table'): two steps, each sent with its own object."""
    r = Rig(objects=PLACED)
    r.say("take me to the mug on the table and after that the sofa")
    assert len(r.directives) == 1 and r.directives[0]["target_id"] == "mug_table", r.directives
    assert r.directives[0]["step"] == [1, 2]
    r.status(r.directives[0]["id"], "succeeded")
    assert r.directives[-1]["target_id"] == "sofa_1" and r.directives[-1]["step"] == [2, 2]


# ---------------------------------------------------------------- 2. position qualifiers
@pytest.mark.parametrize("said,want", [
    (["east", "window"], (["east"], ["window"])), (["left-hand", "door"], (["left-hand"], ["door"])),
    (["far", "wall"], (["far"], ["wall"])), (["front", "door"], ([], ["front", "door"])),
    (["side", "table"], ([], ["side", "table"])), (["north"], ([], ["north"])),
])
def test_qualifiers_are_set_apart_from_the_name(said, want):
    assert qualified(said) == want


@pytest.mark.parametrize("text,cat,attrs,anchor", [
    ("go to the west window", "window", ["west"], None),
    ("drive over to the right-hand cabinet", "cabinet", ["right-hand"], None),
    ("go to the stool beside the left-hand door", "stool", [], ("door", ["left-hand"])),
    ("head to the bin near the south window", "bin", [], ("window", ["south"])),
    ("go to the back wall", "wall", ["back"], None),
])
def test_the_learned_path_keeps_the_head_noun_and_the_relation(learned, text, cat, attrs, anchor):
    t = _parse(learned, text)["target"]
    assert t["category"] == cat and (t.get("attributes") or []) == attrs, t
    if anchor:
        a = t["relation"]["anchor"]
        assert (a["category"], a.get("attributes")) == anchor, t


WINDOWS = [_obj("win_n", "window", 3.0, 5.0, 1.4), _obj("win_e", "window", 10.0, 3.0, 1.4),
           _obj("chair_n", "chair", 3.0, 4.4), _obj("chair_e", "chair", 9.4, 3.0)]


def test_a_qualifier_picks_by_position_and_never_filters():
    g = Grounder(LlmConfig())
    assert g.ground({"category": "window", "attributes": ["east"]}, WINDOWS).object["id"] == "win_e"
    assert g.ground({"category": "window", "attributes": ["north"]}, WINDOWS).object["id"] == "win_n"
    placed = {"category": "chair", "relation": {"type": "near", "anchor": {"category": "window",
                                                                           "attributes": ["east"]}}}
    assert g.ground(placed, WINDOWS).object["id"] == "chair_e"
    assert g.ground({"category": "window", "attributes": ["far"]}, WINDOWS, (0.0, 0.0, 0.0)).object["id"] == "win_e"
    # the only one there is: a qualifier does not rule it out
    assert g.ground({"category": "window", "attributes": ["west"]}, WINDOWS[:1]).object["id"] == "win_n"


def test_the_node_goes_to_the_qualified_thing():
    r = Rig(objects=WINDOWS)
    r.say("please drive to the eastern window")
    assert r.directives and r.directives[-1]["target_id"] == "win_e", r.replies


# ---------------------------------------------------------------- 3. rooms named unlike the floor plan
def _sq(x):
    return [[x, 0], [x + 3, 0], [x + 3, 3], [x, 3]]


ROOMS = ["Office 214", "Office 3B", "Laboratory 2", "living room", "kitchen", "East Wing", "bathroom"]
PLAN = [{"name": n, "id": n.lower().replace(" ", "_"), "polygon": _sq(4 * i)} for i, n in enumerate(ROOMS)]


@pytest.mark.parametrize("said,want", [
    ("room 214", ["Office 214"]), ("office 3b", ["Office 3B"]), ("Office 3 B", ["Office 3B"]),
    ("lab two", ["Laboratory 2"]), ("the east wing", ["East Wing"]), ("upstairs lounge", ["living room"]),
    ("the downstairs bathroom", ["bathroom"]), ("west wing", []), ("room 215", []), ("office 3c", []),
    ("the porch", []),
])
def test_rooms_match_by_number_letter_kind_and_place(said, want):
    plan = FloorPlan.from_json(PLAN)  # no embeddings: exact bookkeeping only
    assert [r.name for r in plan.match(said).rooms] == want


# own tuning pairs for ROOM_MIN_SIM: names of the same room (not in rooms.py's synonym lists) and of others
SAME_ROOM = [("conference room", "meeting room"), ("bed room", "bedroom"), ("dining area", "dining room"),
             ("restroom", "bathroom"), ("tv room", "living room"), ("kitchenette", "kitchen")]
OTHER_ROOM = [("sitting room", "bedroom"), ("bathroom", "hallway"), ("kitchen", "bathroom"), ("attic", "bedroom"),
              ("garage", "kitchen"), ("porch", "living room"), ("wing", "hallway"), ("cellar", "kitchen")]


def test_the_room_similarity_threshold_separates_the_tuning_pairs():
    from agent.llm.embed import get_embedder
    e = get_embedder()
    assert all(float(e.similarity(a, [b])[0]) >= ROOM_MIN_SIM for a, b in SAME_ROOM)
    assert all(float(e.similarity(a, [b])[0]) < ROOM_MIN_SIM for a, b in OTHER_ROOM)


def _planned(objects=PLACED) -> Rig:
    r = Rig(objects=objects)
    r.t.create_publisher(String, "/map/rooms", LATCHED_QOS).publish(json_msg(PLAN))
    r.spin()
    return r


@pytest.mark.parametrize("text,room", [("go to room 214", "Office 214"), ("head over to lab two", "Laboratory 2"),
                                       ("take me to the upstairs lounge", "living room")])
def test_the_node_goes_to_the_room_the_plan_has(text, room):
    r = _planned()
    r.say(text)
    assert r.directives and r.directives[-1]["room"]["name"] == room, r.replies


@pytest.mark.parametrize("text", ["go to the porch", "drive to the north wing", "go to room 999"])
def test_a_room_the_building_lacks_is_said_and_nothing_moves(text):
    r = _planned()
    out = r.say(text)
    assert r.directives == [] and "I don't know a room called" in out[-1]["text"], out


# ---------------------------------------------------------------- 4. unknown object words
# own tuning words for category_map_min_sim: (word, the known kind it is, or None: no known kind)
OPEN_WORDS = [("notebook computer", "computer"), ("wall clock", "clock"), ("mobile phone", "phone"),
              ("bookcases", "bookcase"), ("houseplants", "houseplant"), ("printer cartridge", None),
              ("sideboard", None), ("coat hanger", None), ("kettle", None), ("piano", None), ("toaster", None),
              ("dishwasher", None), ("skateboard", None), ("candle", None)]


def test_unknown_words_map_to_a_known_kind_only_when_clearly_that():
    from agent.llm.embed import get_embedder
    g = Grounder(LlmConfig(), get_embedder())
    got = [(w, g.kind_of(w)) for w, _ in OPEN_WORDS]
    assert got == OPEN_WORDS
    assert g.kind_of("wall-mounted phone") == "phone" and g.kind_of("telly") == "telly"  # a synonym: tv


def test_the_node_grounds_and_searches_for_an_unknown_word_as_its_kind():
    tv = [_obj("tv_1", "tv", 3.0, 0.0, 0.8), _obj("sofa_1", "sofa", -1.5, 1.0)]
    r = Rig(objects=tv)
    r.say("go over to the telly")
    assert r.directives and r.directives[-1]["target_id"] == "tv_1", r.replies
    r = Rig(objects=tv)
    r.say("drive to the wall-mounted phone")  # not seen: searched for as a phone
    d = r.directives[-1]
    assert d["intent"] == "find" and d["target"]["category"] == "phone" and d["target"]["said"], d


def test_a_room_word_before_a_known_thing_stays_for_grounding_to_split():
    g = Grounder(LlmConfig())
    d = {"intent": "navigate", "target": {"category": "bedroom lamp"}}
    assert g.known_kinds(d) == d  # the lamp in the bedroom, not any lamp
    assert g.known_kinds({"intent": "navigate", "target": {"category": "wall-mounted phone"}})["target"] == \
        {"category": "phone", "said": "wall-mounted phone"}


def test_a_word_of_no_known_kind_is_not_driven_to():
    r = Rig(objects=PLACED)
    out = r.say("go to the ukulele")
    assert r.directives == [] and "ukulele" in out[-1]["text"], out


# ---------------------------------------------------------------- 5. self-corrected amounts
@pytest.mark.parametrize("text,want", [
    ("drive forward three metres, no, two", ("forward", None, 2.0)),
    ("rotate 60 degrees sorry 120", ("rotate", None, 120.0)),
    ("back up one meter i mean half a meter", ("backward", None, 0.5)),
    ("turn right 20 degrees, actually make it 40", ("rotate", "right", 40.0)),
    ("spin left, no wait, right", ("rotate", "right", None)),
    ("go forward 4 metres no 40 centimetres", ("forward", None, 0.4)),
])
def test_the_amount_said_last_wins(learned, text, want):
    m = _parse(learned, text)["motion"]
    assert (m["kind"], m["direction"] if want[1] else None, m["amount"]) == want


@pytest.mark.parametrize("text", ["turn left pi over four radians", "drive forward half of three metres",
                                  "rotate 3 times 30 degrees", "go back 5 divided by 2 meters"])
def test_an_amount_said_as_a_sum_is_asked_for_again_without_motion(learned, text):
    d = _parse(learned, text)
    assert d["intent"] == "unknown" and "plain number" in d["refused"] and "did not move" in d["refused"]


@pytest.mark.parametrize("text", ["spin around two times", "turn left 90 degrees", "move forward 1.5 metres",
                                  "rotate a quarter of a turn to the right", "go half of the way round"])
def test_plain_amounts_are_no_sum_and_no_correction(text):
    assert restated.arithmetic(text) is None and restated.corrected(text, {"kind": "rotate"}) is None
