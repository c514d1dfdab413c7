"""nacbot-nlu training grammar and decoder halves (issue L): compound commands split into their steps
in the order they are to be done; the checker never lets a verb or a function word be an object."""
from __future__ import annotations

from agent.llm.nlu.corpus import build
from agent.llm.nlu.decode import NOT_A_NAME, decode, name_of, split_steps
from agent.llm.nlu.tags import words


def test_generated_sequences_split_into_as_many_steps_as_they_have():
    seqs = [e for e in build(3000, seed=21, typo_rate=0.0) if e.intent == "sequence"]
    assert len(seqs) > 150
    for e in seqs:
        assert len(split_steps(e.words, e.tags)) == len(e.directive["steps"]), e.text


def test_but_first_puts_the_next_step_first():
    ws = words("go to the kitchen but first turn left")
    tags = ["O", "O", "O", "B-TGT", "B-SEP", "I-SEP", "O", "B-DIR"]
    pieces = [" ".join(w) for w, _ in split_steps(ws, tags)]
    assert pieces == ["turn left", "go to the kitchen"]
    ws = words("turn right, then go forward, and then describe")
    tags = ["O", "B-DIR", "B-SEP", "I-SEP", "O", "O", "B-SEP", "I-SEP", "I-SEP", "O"]
    assert [" ".join(w) for w, _ in split_steps(ws, tags)] == ["turn right", "go forward", "describe"]


def test_a_sequence_decodes_its_steps_in_order_from_one_batched_read():
    ws = words("turn left and then go to the red door")
    tags = ["O", "B-DIR", "B-SEP", "I-SEP", "O", "O", "O", "B-ATTR", "B-TGT"]
    calls = []

    def read(many):
        calls.append(many)
        return [("rotate", ["O", "B-DIR"]), ("navigate", ["O", "O", "O", "B-ATTR", "B-TGT"])]
    d = decode(ws, "sequence", tags, "turn left and then go to the red door", parse=read)
    assert len(calls) == 1 and [s["intent"] for s in d["steps"]] == ["move", "navigate"]
    assert d["steps"][0]["motion"]["direction"] == "left"
    assert d["steps"][1]["target"] == {"category": "door", "attributes": ["red"]}


def test_verbs_and_function_words_are_never_object_names():
    for w in ("stand", "find", "on", "to", "wait", "put"):
        assert w in NOT_A_NAME and name_of(w) is None
    assert name_of("the coat racks") == "coat rack" and name_of("scissors") == "scissors"


def test_talk_about_things_is_chat_with_no_slots():
    talk = [e for e in build(3000, seed=22, typo_rate=0.0) if e.intent == "chat"]
    assert talk and all(set(e.tags) == {"O"} for e in talk)
