"""nacbot-nlu, task L6: verb-less goal lists, remarks around a request, goals named as goals, "{N}-wards",
telegraphic fragments (grammar), and the exact rules they touched (pi radians, 'next stop' as a noun,
plural compound names)."""
from __future__ import annotations

import random
import re

import pytest

from agent.llm.nlu import sequences, styles
from agent.llm.nlu.amounts import amount_value
from agent.llm.nlu.corpus import to_example
from agent.llm.nlu.decode import decode, split_steps
from agent.llm.nlu.phrase_repair import qualified
from agent.llm.rules import is_stop
from decoder_checks import assert_decoder_rebuilds

GENERATORS = [styles.goal_frame, styles.wards, styles.telegraphic, styles.asided, sequences.bare_list]


@pytest.mark.parametrize("gen", GENERATORS, ids=lambda g: g.__name__)
def test_decoder_reproduces_every_generated_directive(gen):
    """Given the generator's tags (and each step's class), the decoder builds the generator's directive."""
    assert_decoder_rebuilds(gen, seed=11, n=800)


def test_a_bare_list_has_one_step_per_item_and_every_item_is_a_goal():
    rng = random.Random(5)
    for _ in range(300):
        c = sequences.bare_list(rng)
        ex = to_example(c.segs, c.intent, c.directive, rng, 0.0)
        assert len(split_steps(ex.words, ex.tags)) == len(c.directive["steps"]) >= 2, ex.text
        assert all(s["intent"] == "navigate" for s in c.directive["steps"])


def test_a_remark_carries_no_slot():
    """The remark's words (the names in it too) are O: the tagged words are all the request's own."""
    rng = random.Random(2)
    from agent.llm.nlu import talk_frames as TF
    for _ in range(300):
        c = styles.asided(rng)
        remarks = [t for t, s in c.segs if s is None and any(t.startswith(a.split("{X}")[0]) and a.split("{X}")[0]
                                                             for a in TF.ASIDE_BEFORE + TF.ASIDE_AFTER)]
        assert remarks, c.segs  # a remark was said
        assert all(s is None for t, s in c.segs if t in remarks)
        ex = to_example(c.segs, c.intent, c.directive, rng, 0.0)
        name = re.split(r"[ -]", (c.directive.get("target") or {}).get("category") or "")[-1]
        if name and name != "room":
            assert any(w.startswith(name[:3]) for w, t in zip(ex.words, ex.tags) if t.endswith("TGT")), ex.text


@pytest.mark.parametrize("amount,want", [("pi", 180.0), ("pi/2", 90.0), ("pi over 4", 45.0), ("2 pi", 360.0),
                                         ("half pi", 90.0), ("3.14", 179.909)])
def test_radians_said_as_multiples_of_pi(amount, want):
    assert amount_value(amount, "radians", "rotate") == (want, "deg")


@pytest.mark.parametrize("text,want", [("your next stop is the laundry basket", False), ("stop is the sink", False),
                                       ("first stop the kitchen", False), ("next stop", True), ("stop", True),
                                       ("stop now", True)])
def test_stop_as_a_noun_is_not_a_halt(text, want):
    assert is_stop(text) is want


def test_a_plural_compound_name_keeps_its_first_word():
    assert qualified("side tables".split()) == ([], ["side", "tables"])
    assert qualified("east windows".split()) == (["east"], ["windows"])


def test_the_counted_thing_after_how_many_is_the_target_when_none_is_tagged():
    ws = "how many people are in the living room".split()
    d = decode(ws, "count", ["O", "O", "O", "O", "O", "O", "B-ROOM", "I-ROOM"], " ".join(ws))
    assert d["target"] == {"category": "person", "room": "living room"}
    ws = "how many are there".split()  # nothing named: still nothing to count
    assert decode(ws, "count", ["O"] * 4, " ".join(ws))["intent"] == "unknown"


def test_a_stop_tail_is_no_step_and_never_the_whole_reading():
    ws = "go to the sofa , then stop".split()
    tags = ["O", "O", "O", "B-TGT", "B-SEP", "I-SEP", "O"]
    reads = {("go", "to", "the", "sofa"): ("navigate", ["O", "O", "O", "B-TGT"]), ("stop",): ("stop", ["O"])}
    d = decode(ws, "sequence", tags, " ".join(ws), parse=lambda pieces: [reads[tuple(p)] for p in pieces])
    assert d["intent"] == "navigate" and d["target"]["category"] == "sofa"
    unread = {("go", "to", "the", "sofa"): ("chat", ["O"] * 4), ("stop",): ("stop", ["O"])}
    d = decode(ws, "sequence", tags, " ".join(ws), parse=lambda pieces: [unread[tuple(p)] for p in pieces])
    assert d["intent"] == "unknown"  # the steps were not made out: not a halt read from the tail
    ws = "turn left , stop".split()  # no 'and'/'then': the stop is said for itself
    tags = ["O", "B-DIR", "B-SEP", "O"]
    reads = {("turn", "left"): ("rotate", ["O", "B-DIR"]), ("stop",): ("stop", ["O"])}
    d = decode(ws, "sequence", tags, " ".join(ws), parse=lambda pieces: [reads[tuple(p)] for p in pieces])
    assert d["intent"] == "sequence" and d["steps"][-1]["intent"] == "stop"


def test_a_name_after_a_relation_phrase_is_its_anchor_once_the_thing_is_named():
    from agent.llm.nlu.parser import anchor_after_relation
    ws = "the lamp by the big armchair ; next the bookcase".split()
    got = anchor_after_relation(ws, ["O", "B-TGT", "B-REL", "O", "B-ATTR", "B-TGT", "B-SEP", "O", "O", "B-TGT"])
    assert got == ["O", "B-TGT", "B-REL", "O", "B-AATTR", "B-ANC", "B-SEP", "O", "O", "B-TGT"]
    ws = "go between the sofa and the table".split()  # 'between' keeps its own anchors
    tags = ["O", "B-REL", "O", "B-TGT", "O", "O", "B-TGT"]
    assert anchor_after_relation(ws, tags) == tags


def test_a_room_word_right_after_a_room_span_continues_the_room():
    from agent.llm.nlu.parser import room_continued
    ws = "take me to the upstairs lounge".split()
    assert room_continued(ws, ["O", "O", "O", "O", "B-ROOM", "B-TGT"])[-1] == "I-ROOM"
    ws = "the kitchen sink".split()  # a thing named after its room stays a thing
    assert room_continued(ws, ["O", "B-ROOM", "B-TGT"])[-1] == "B-TGT"
