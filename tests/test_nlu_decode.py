"""The decoder's exact bookkeeping on tagged words (no model): spelling of names, rooms versus things,
attribute words inside a name, and route plans read after the rules' cleaning."""
from __future__ import annotations

from agent.llm.nlu.decode import decode, is_room_name, route_plan, spelled


def _d(text: str, intent: str, tags: str) -> dict:
    ws = text.split()
    d = decode(ws, intent, tags.split(), text)
    d.pop("utterance", None)
    return d


def test_misspelt_names_take_the_vocabulary_spelling_and_real_words_stay():
    assert [spelled(w) for w in ("coffe", "kitchn", "tabel", "chare", "windo")] == \
        ["coffee", "kitchen", "table", "chair", "window"]
    assert [spelled(w) for w in ("gray", "wait", "stand", "chairs", "boxes", "printer")] == \
        ["gray", "wait", "stand", "chairs", "boxes", "printer"]  # as said: a colour, verbs, plurals, known names


def test_a_room_span_that_names_no_room_is_a_thing():
    assert [is_room_name(n) for n in ("office c", "lab 4b", "storage room 2", "room 12", "kitchen", "garden")] == \
        [True] * 6
    assert not is_room_name("cupboard") and not is_room_name("entrance")
    got = _d("how many cups are in the cupboard", "count", "O O B-TGT O O O B-ROOM")
    assert got["target"] == {"category": "cup", "relation": {"type": "in", "anchor": {"category": "cupboard"}}}
    got = _d("go to the entrance", "navigate", "O O O B-ROOM")
    assert got["target"] == {"category": "entrance"}  # not a room goal
    got = _d("go to office C", "navigate", "O O B-ROOM I-ROOM")
    assert got["target"] == {"category": "room", "room": "office c"}


def test_attribute_words_tagged_inside_a_name_are_attributes():
    got = _d("drive to the blew box", "navigate", "O O O B-TGT I-TGT")
    assert got["target"] == {"category": "box", "attributes": ["blue"]}
    got = _d("go to the water bottle", "navigate", "O O O B-TGT I-TGT")
    assert got["target"] == {"category": "water bottle"}  # a name the vocabulary knows stays whole


def test_route_plans_are_read_after_cleaning():
    assert route_plan("go strait down the hal and take a rite".split()) == ["forward", "int-R", "right", "?"]


def test_speech_slips_that_the_next_word_makes_certain_are_fixed_before_the_model_reads():
    from agent.llm.nlu.parser import heard
    assert heard("go two the door".split()) == "go to the door".split()
    assert heard("the sofa bye the plant".split()) == "the sofa by the plant".split()
    assert heard("turn lift".split()) == ["turn", "left"]
    assert heard("move two meters".split()) == ["move", "two", "meters"]  # a number stays a number
    assert heard("take the lift up".split()) == ["take", "the", "lift", "up"]  # a lift stays a lift


def test_a_sure_step_head_decodes_a_sequence_from_one_pass_and_an_unsure_one_reads_again():
    from agent.llm.nlu.parser import parse_words, step_spans
    ws = "go to the door then turn left".split()
    tags = "O O O B-TGT B-SEP O B-DIR".split()
    # sub-words: [CLS]=0, one per word (1..6), [SEP]=7
    assert step_spans(ws, tags, list(range(1, 7)), 8) == [(1, 5), (6, 7)]

    def never(_):
        raise AssertionError("read again although every step was sure")
    sure = ("sequence", tags, 0.99, [("navigate", 0.99), ("rotate", 0.95)])
    d = parse_words(ws, sure, " ".join(ws), never)
    assert [s["intent"] for s in d["steps"]] == ["navigate", "move"]
    assert d["steps"][0]["target"] == {"category": "door"}
    assert d["steps"][1]["motion"]["direction"] == "left"
    asked = []

    def again(pieces):
        asked.append(pieces)
        return [("find", ["O", "O", "O", "B-TGT"]), ("rotate", ["O", "B-DIR"])]
    unsure = ("sequence", tags, 0.99, [("navigate", 0.99), ("rotate", 0.6)])
    d = parse_words(ws, unsure, " ".join(ws), again)
    assert asked == [[["go", "to", "the", "door"], ["turn", "left"]]] and d["steps"][0]["intent"] == "find"


def test_a_thing_tagged_as_a_room_after_by_is_an_anchor_near_it_and_a_letter_joins_its_room_word():
    """The tagger read "the telly" as a room: after "by" it is what the couch is near, not a room the couch is
    in; a room word tagged apart from its letter ("office|ANC B|ROOM") is one room's name."""
    got = _d("hop over to the couch by the telly", "navigate", "O O O O B-TGT O O B-ROOM")
    assert got["target"] == {"category": "couch", "relation": {"type": "near", "anchor": {"category": "telly"}}}
    got = _d("go to the lamp by the kitchen", "navigate", "O O O B-TGT O O B-ROOM")
    assert got["target"].get("room") == "kitchen"  # a room stays a room
    got = _d("what is on the desk in office b", "placement", "O O B-REL O B-ANC O B-ANC B-ROOM")
    assert got["target"]["room"] == "office b" and got["target"]["relation"]["anchor"] == {"category": "desk"}
    got = _d("where is the tv at the staff room number five", "where", "O O O B-TGT O O B-ROOM I-ROOM I-ROOM I-ROOM")
    assert "relation" not in got["target"] or got["target"]["relation"]["type"] == "in"


def test_which_thing_with_a_superlative_and_no_property_word_asks_where_it_is():
    got = _d("which chair is nearest the window", "property", "O B-TGT O B-SUP O B-ANC")
    assert got["question"] == "where" and "property" not in got
    assert got["target"]["superlative"]["kind"] == "closest"
    got = _d("what colour is the chair nearest the window", "property", "O B-PROP O O B-TGT B-SUP O B-ANC")
    assert got["question"] == "property" and got["property"] == "colour"
