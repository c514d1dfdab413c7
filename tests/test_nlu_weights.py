"""nacbot-nlu (issue L, in progress): the committed weights load and score what they recorded; the decoder
and the exact amount rules; the learned backend behind the rules' checks."""
from __future__ import annotations

import json
import random

import pytest

from agent.llm import schema
from agent.llm.nlu.amounts import amount_value
from agent.llm.nlu.corpus import build
from agent.llm.nlu.decode import decode
from agent.llm.nlu.parser import WEIGHTS
from decoder_checks import without_free_text

META = json.loads((WEIGHTS / "nlu.json").read_text())


def test_decoder_reproduces_the_generators_directives():
    """Given the generator's own classes and tags, the decoder builds the generator's directive (a consistency
    check of the two halves, true by construction when both are right; sequences are read step by step)."""
    for e in build(600, seed=11, typo_rate=0.0):
        if e.intent == "sequence":
            continue
        assert without_free_text(decode(e.words, e.intent, e.tags, e.text)) == without_free_text(e.directive), e.text


@pytest.mark.parametrize("amount,unit,kind,want", [
    ("two and a half", "metres", "forward", 2.5), ("half a", "meter", "forward", 0.5),
    ("a quarter", "turn", "rotate", 90.0), ("three quarters of a", "turn", "rotate", 270.0),
    ("a hundred and eighty", "degrees", "rotate", 180.0), ("twice", "", "rotate", 720.0),
    ("3", "feet", "backward", 0.914), ("forty-five", "deg", "rotate", 45.0), ("1.57", "radians", "rotate", 89.954),
])
def test_spoken_amounts_are_read_exactly(amount, unit, kind, want):
    assert amount_value(amount, unit, kind)[0] == pytest.approx(want, abs=1e-3)


def test_a_unit_of_the_wrong_kind_gives_no_amount():
    assert amount_value("2", "degrees", "forward") == (None, "m")


def test_committed_weights_load_and_match_their_recorded_check():
    """The first 300 utterances of the recorded validation split score what nlu.json says (1 torch thread)."""
    torch = pytest.importorskip("torch")
    from transformers import AutoTokenizer

    from agent.llm.nlu.model import encoder_path, load
    from agent.llm.nlu.train import TrainConfig, evaluate
    torch.set_num_threads(1)
    cfg = TrainConfig(**META["config"])
    data = build(cfg.n_train + cfg.n_val, seed=cfg.seed, speaker=cfg.speaker)
    random.Random(cfg.seed).shuffle(data)
    model, meta = load(WEIGHTS)
    got = evaluate(model, AutoTokenizer.from_pretrained(encoder_path()), data[:300])
    for k in ("intent_accuracy", "tag_accuracy", "directive_exact"):
        assert got[k] == pytest.approx(META["check"][k], abs=0.01), k
    assert got["intent_accuracy"] >= 0.97


def test_committed_weights_score_their_recorded_probe2_figures():
    """The model alone on the hand-written tuning set probe2 scores what nlu.json recorded, and at least the
    figures of the weights it replaced (task D: intent 0.9387, fields 0.8539, exact 0.8621)."""
    pytest.importorskip("torch")
    from agent.llm.nlu.evaluate import evaluate, parser_for
    from agent.llm.nlu.record import DATA
    items = [json.loads(line) for line in (DATA / "nlu_probe2.jsonl").read_text().splitlines() if line.strip()]
    got = evaluate(items, parser_for("learned"))
    for k in ("intent_accuracy", "field_accuracy", "exact_match"):
        assert got[k] == pytest.approx(META["probe2"]["model"][k], abs=0.01), k
    assert got["intent_accuracy"] >= 0.96 and got["field_accuracy"] >= 0.92 and got["exact_match"] >= 0.92


def test_learned_backend_answers_schema_valid_and_keeps_the_rules_refusals():
    from agent.llm.backends import make_backend
    from agent.llm.config import LlmConfig
    b = make_backend("learned", LlmConfig())
    d, src = b.parse_with_source("could you please head over to the kitchen")
    assert src == "learned" and not schema.errors(d) and d["intent"] == "navigate"
    d, src = b.parse_with_source("don't drive forward two metres")  # the speech-act guard still rules
    assert d["intent"] == "unknown" and "refused" in d
    d, _ = b.parse_with_source(None)  # bad input: the rules' clear error
    assert "error" in d
    for text in ("geh bitte zum tisch", "ga naar de tafel", "bitte dreh dich um"):  # no English word: never motion
        d, src = b.parse_with_source(text)
        assert d["intent"] == "unknown" and src == "rules", (text, d)
    d, _ = b.parse_with_source("ottoman")  # a bare name from the model's own vocabulary still counts
    assert d["intent"] in ("navigate", "find"), d


def test_weights_for_another_label_set_are_refused(tmp_path):
    pytest.importorskip("torch")
    from agent.llm.nlu.model import load
    meta = dict(META, tags=["O"])
    (tmp_path / "nlu.json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="another label set"):
        load(tmp_path)
