"""nacbot-nlu, task D: the grammar's request structures (styles.py), the decoder rules they need, the fused
inference encoder and the learned backend's reading of stairs and self-corrections."""
from __future__ import annotations

import json

import pytest

from agent.llm.nlu import styles
from agent.llm.nlu.decode import decode, motion_of, name_of, step_indices
from decoder_checks import assert_decoder_rebuilds


def test_decoder_reproduces_every_styles_directive():
    """Given the generator's tags (and each step's class), the decoder builds the generator's directive."""
    assert_decoder_rebuilds(styles.command, seed=7, n=1500)


def test_a_leading_before_puts_its_step_second_but_a_place_before_a_thing_does_not():
    ws = "before going to the garage , go to the kitchen".split()
    tags = ["O", "O", "O", "O", "B-ROOM", "B-SEP", "O", "O", "O", "B-ROOM"]
    assert [[ws[i] for i in s] for s in step_indices(ws, tags)][0] == ["go", "to", "the", "kitchen"]
    ws = "go to the chair before the window , then turn left".split()
    tags = ["O", "O", "O", "B-TGT", "B-REL", "O", "B-ANC", "B-SEP", "I-SEP", "O", "B-DIR"]
    assert [ws[i] for i in step_indices(ws, tags)[0]][:4] == ["go", "to", "the", "chair"]


def test_one_plural_anchor_of_between_stands_for_both():
    ws = "go between the two sofas".split()
    d = decode(ws, "navigate", ["O", "B-REL", "O", "O", "B-ANC"], " ".join(ws))
    assert d["target"] == {"category": None, "relation": {"type": "between", "anchors": [{"category": "sofa"},
                                                                                       {"category": "sofa"}]}}


@pytest.mark.parametrize("text,want", [("is the table wood or metal", "material"), ("is the fridge big", "size"),
                                       ("is the sofa red or blue", "colour")])
def test_a_yes_no_property_question_names_its_property_by_the_value(text, want):
    ws = text.split()
    tags = ["O", "O", "B-TGT"] + ["O"] * (len(ws) - 3)
    assert decode(ws, "property", tags, text)["property"] == want


def test_x_of_y_names_the_compound_and_fixed_turns_follow_the_labels():
    assert name_of("box of tissues") == "tissue box" and name_of("chest of drawers") == "chest of drawers"
    amounts = {t: motion_of("rotate", t.split(), [])["amount"] for t in
               ("spin round", "spin around", "turn round", "turn round to the left", "do a one eighty", "turn around")}
    assert amounts == {"spin round": 360.0, "spin around": 360.0, "turn round": 180.0, "turn round to the left": None,
                       "do a one eighty": 180.0, "turn around": 180.0}


def test_fused_encoder_gives_the_transformers_states():
    torch = pytest.importorskip("torch")
    from agent.llm.nlu.parser import WEIGHTS, LearnedParser, encode_words
    p = LearnedParser(WEIGHTS)
    model, tok = p._load()
    assert model.fast is not None
    enc, _ = encode_words(tok, [["go", "to", "the", "kitchen"], "could you please find the red mug on the desk".split()])
    with torch.inference_mode():
        fast = model.fast(enc["input_ids"], enc["attention_mask"])
        ref = model.encoder(input_ids=enc["input_ids"], attention_mask=enc["attention_mask"]).last_hidden_state
    real = enc["attention_mask"].bool()
    assert (fast - ref)[real].abs().max().item() < 1e-4


def test_stairs_on_this_floor_are_a_place_and_a_floor_change_stays_a_route():
    from agent.llm.backends import make_backend
    from agent.llm.config import LlmConfig
    b = make_backend("learned", LlmConfig())
    d = b.parse("go to the stairs")
    assert d["intent"] == "navigate" and d["target"]["category"] == "stairs"
    assert b.parse("take the lift up to the second floor")["intent"] == "route"


def test_evaluate_reads_a_data_path(tmp_path, capsys):
    from agent.llm.nlu.evaluate import main
    f = tmp_path / "set.jsonl"
    f.write_text(json.dumps({"text": "stop", "directive": {"intent": "stop"}}) + "\n")
    assert main(["--data", str(f)]) == 0
    assert json.loads(capsys.readouterr().out.split("\n}\n")[0] + "}")["n"] == 1
