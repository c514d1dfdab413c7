"""nacbot-nlu past its grammar (issue L, session 3): an addressee is never part of a name, enumerated items
are steps, a head noun placed by an attributed anchor stays the target (parse, grounding and search), an
indirect request is not a question to ask back about, and the second corpus source agrees with the decoder.

The phrasings here were written for these tests, not taken from any evaluation set."""
from __future__ import annotations

import random

import pytest

from agent.llm import speech_acts
from agent.llm.config import LlmConfig
from agent.llm.grounding import Grounder, searchable
from agent.llm.nlu import enumerated, sequences, speaker
from agent.llm.nlu.corpus import build, to_example
from agent.llm.nlu.decode import decode, name_of, room_of, split_steps
from agent.llm.nlu.tags import words
from agent.llm.nlu.train import _same, step_class


@pytest.mark.parametrize("said,want", [
    ("kettle robot", "kettle"), ("bookshelf buddy !!!", "bookshelf"), ("lamp please", "lamp"),
    ("radiator thank you", "radiator"), ("robot wardrobe", "wardrobe"), ("dresser my friend", "dresser"),
    ("bin hey robot", "bin"), ("oven nacbot", "oven"), ("coffee table", "coffee table"),
    ("robot arm", "robot arm"), ("robot arms", "robot arm"),  # a name of the vocabulary stays whole
])
def test_an_addressee_or_politeness_is_never_part_of_a_name(said, want):
    assert name_of(said) == want


def test_a_vocative_tagged_into_the_name_is_dropped_when_decoding():
    ws = words("drive over to the microwave robot!!!")
    tags = ["O", "O", "O", "O", "B-TGT", "I-TGT", "O", "O", "O"]
    assert decode(ws, "navigate", tags, "")["target"] == {"category": "microwave"}
    assert room_of("pantry buddy") == "pantry"


@pytest.mark.parametrize("text,items", [
    ("Leg one: the radiator. Leg two: the piano.", ["the radiator", "the piano"]),
    ("destination 1 - the sink; destination 2 - the oven; destination 3 - the bin",
     ["the sink", "the oven", "the bin"]),
    ("firstly the dresser, secondly the mirror and lastly the door", ["the dresser", "the mirror", "the door"]),
    ("a) the printer b) the water cooler", ["the printer", "the water cooler"]),
    ("First, head to the fridge. Second, turn right.", ["head to the fridge", "turn right"]),
    ("first stop: the couch, second stop: the lamp", ["the couch", "the lamp"]),
])
def test_enumerated_items_are_steps(text, items):
    assert enumerated.split(text) == items


@pytest.mark.parametrize("text", [
    "go to the first door and then the second door", "move forward 1.5 metres", "go to room 1 and then room 2",
    "take the second left then the first right", "go to the second chair from the left", "first go to the sofa",
])
def test_ordinals_and_numbers_that_enumerate_nothing_do_not_split(text):
    assert enumerated.split(text) is None


def test_stop_as_an_enumeration_label_is_not_a_halt():
    assert enumerated.only_labels_say_stop("Stop one: the sink. Stop two: the oven.")
    assert not enumerated.only_labels_say_stop("stop! stop one: the sink. stop two: the oven.")


def test_the_enumerated_training_items_split_into_their_steps():
    rng = random.Random(4)
    for _ in range(300):
        c = sequences.enumerated(rng)
        e = to_example(c.segs, c.intent, c.directive, rng, 0.0)
        assert len(split_steps(e.words, e.tags)) == len(c.directive["steps"]), e.text


@pytest.mark.parametrize("text", [
    "Could I ask you to drive over to the fridge, please?", "May I ask you to go to the piano?",
    "Would you be willing to head to the door?", "Any chance you could go over to the sink?",
    "Do you think you could go to the window?", "I was wondering if you could go to the lamp?",
    "Would it trouble you to go to the bin?", "Can I get you to go to the sofa?",
])
def test_indirect_requests_are_requests_not_questions(text):
    assert speech_acts.assess(text) is None


@pytest.mark.parametrize("text", ["how do you go to the chair?", "can i go to the door?",
                                  "could i ask you why you went to the sofa?"])
def test_real_questions_about_motion_stay_questions(text):
    v = speech_acts.assess(text)
    assert v is not None and v.kind == "question"


def _obj(oid, label, x, y, z, size, attrs=()):
    return {"id": oid, "label": label, "position": [x, y, z], "size": size, "attributes": list(attrs)}


def test_a_head_noun_placed_by_an_attributed_anchor_grounds_to_the_head():
    objects = [_obj("desk_w", "desk", 0.0, 0.0, 0.38, [1.2, 0.6, 0.76], ["white"]),
               _obj("desk_b", "desk", 3.0, 0.0, 0.38, [1.2, 0.6, 0.76], ["brown"]),
               _obj("book_1", "book", 0.1, 0.0, 0.8, [0.2, 0.15, 0.05], ["red"]),
               _obj("book_2", "book", 3.1, 0.0, 0.8, [0.2, 0.15, 0.05], ["red"])]
    g = Grounder(LlmConfig())
    t = {"category": "book", "relation": {"type": "on", "anchor": {"category": "desk", "attributes": ["white"]}}}
    assert g.ground(t, objects).object["id"] == "book_1"
    t = {"category": "book", "attributes": ["red"],
         "relation": {"type": "on", "anchor": {"category": "desk", "attributes": ["brown"]}}}
    assert g.ground(t, objects).object["id"] == "book_2"


def test_an_unseen_head_noun_placed_by_an_anchor_is_searched_for():
    placed = {"intent": "navigate", "target": {"category": "book", "relation": {
        "type": "on", "anchor": {"category": "desk", "attributes": ["white"]}}}}
    assert searchable(placed)
    between = {"intent": "navigate", "target": {"category": "book", "relation": {
        "type": "between", "anchors": [{"category": "desk"}, {"category": "sofa"}]}}}
    assert not searchable(between)


def test_the_speaker_model_and_the_decoder_agree_on_every_gold_reading():
    """The second corpus source's labels are what the decoder makes of its gold slots (steps too)."""
    rng = random.Random(7)
    for _ in range(800):
        c = speaker.utterance(rng)
        e = to_example(c.segs, c.intent, c.directive, rng, 0.0)
        gold = [(step_class(s), t) for (_, t), s in zip(split_steps(e.words, e.tags), c.directive.get("steps", []))]
        assert _same(decode(e.words, c.intent, e.tags, e.text, lambda many: gold), c.directive), e.text


def test_the_corpus_mixes_in_the_speaker_model_when_asked():
    from agent.llm.nlu.corpus import GENERATORS
    share = GENERATORS["speaker"][1] / sum(w for _, w in GENERATORS.values())
    assert GENERATORS["speaker"][0] is speaker.utterance and share >= 0.1
    own = ("could i ask you to", "your task :", "i'm going to need you to", "that's your spot", "little guy",
           "i wish you'd")  # words only the speaker model says
    assert sum(any(v in e.text for v in own) for e in build(3000, seed=3, speaker=True)) >= 15
    assert not any(any(v in e.text for v in own) for e in build(3000, seed=3))  # off: the corpus of the weights


def _cats(d: dict) -> list:
    return [(s["intent"], (s.get("target") or {}).get("category")) for s in d.get("steps", [])]


def test_the_learned_path_reads_each_enumerated_item_as_a_step(learned):
    d, _ = learned.parse_with_source("Leg one: the radiator. Leg two: the piano.")
    assert d["intent"] == "sequence" and _cats(d) == [("navigate", "radiator"), ("navigate", "piano")]
    d, _ = learned.parse_with_source("Stop one: the sink. Stop two: the oven.")
    assert d["intent"] == "sequence" and _cats(d) == [("navigate", "sink"), ("navigate", "oven")]
    d, _ = learned.parse_with_source("1) the dresser 2) the mirror 3) the door")
    assert [c for _, c in _cats(d)] == ["dresser", "mirror", "door"]
    d, _ = learned.parse_with_source("stop")  # a halt is never an enumeration
    assert d["intent"] == "stop"


def test_the_learned_path_drops_the_addressee_and_does_not_ask_about_an_indirect_request(learned):
    d, _ = learned.parse_with_source("take me to the bookshelf robot!!!")
    assert d["intent"] == "navigate" and d["target"]["category"] == "bookshelf"
    d, _ = learned.parse_with_source("Could I ask you to go over to the sofa, please?")
    assert d["intent"] == "navigate" and d["target"]["category"] == "sofa" and "ask" not in d


def test_a_room_word_before_a_thing_names_the_room_it_is_in():
    from agent.llm.rooms import FloorPlan
    plan = FloorPlan.from_json([{"name": "kitchen", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]},
                                {"name": "bathroom", "polygon": [[5, 0], [8, 0], [8, 4], [5, 4]]}])
    objects = [_obj("sink_k", "sink", 1.0, 1.0, 0.4, [0.6, 0.5, 0.8]),
               _obj("sink_b", "sink", 6.0, 1.0, 0.4, [0.5, 0.4, 0.8])]
    g = Grounder(LlmConfig())
    g.use_plan(plan)
    assert g.ground({"category": "bathroom sink"}, objects).object["id"] == "sink_b"
    assert g.ground({"category": "kitchen sink"}, objects).object["id"] == "sink_k"
    assert g.ground({"category": "sink"}, objects).status == "ambiguous"
    assert g.ground({"category": "bathroom sink"}, objects[:1]).status == "none"  # not the kitchen's instead


def test_the_door_in_a_room_is_the_one_opening_onto_that_room_alone():
    """Two doors border the hallway; one also opens onto the bedroom (the bedroom door): "the door in the
    hallway" is the other one, and with both opening onto a second room the robot still asks."""
    from agent.llm.rooms import FloorPlan
    plan = FloorPlan.from_json([{"name": "hallway", "polygon": [[0, 0], [6, 0], [6, 2], [0, 2]]},
                                {"name": "bedroom", "polygon": [[0, 2], [3, 2], [3, 5], [0, 5]]},
                                {"name": "kitchen", "polygon": [[3, 2], [6, 2], [6, 5], [3, 5]]}])
    bed_door = _obj("door_bed", "door", 1.5, 2.0, 1.0, [0.9, 0.1, 2.0])
    front = _obj("door_front", "door", 0.0, 1.0, 1.0, [0.1, 0.9, 2.0])  # the hallway's outer wall
    kitchen_door = _obj("door_kit", "door", 4.5, 2.0, 1.0, [0.9, 0.1, 2.0])
    g = Grounder(LlmConfig())
    g.use_plan(plan)
    assert g.ground({"category": "door", "room": "hallway"}, [bed_door, front]).object["id"] == "door_front"
    assert g.ground({"category": "door", "room": "bedroom"}, [bed_door, front]).object["id"] == "door_bed"
    assert g.ground({"category": "door", "room": "hallway"}, [bed_door, kitchen_door]).status == "ambiguous"
    assert g.ground({"category": "door"}, [bed_door, front]).status == "ambiguous"


def test_an_unseen_thing_with_a_two_word_name_is_searched_for_however_it_is_spelled():
    """nav-apartment-hard-12: step 3 "the trash_can", not seen yet, failed at once ("I don't know of any
    trash can here") instead of searching: two-word categories were not searchable."""
    for cat in ("trash can", "trash_can", "coffee table"):
        assert searchable({"intent": "navigate", "target": {"category": cat}}), cat
    assert not searchable({"intent": "navigate", "target": {"category": "zorblax"}})
