"""Every backend's reading passes the rules' checker: a command verb or a function word is never an object."""
from __future__ import annotations

import pytest

from agent.llm.backends import RulesBackend
from agent.llm.checker import bad_category
from agent.llm.config import LlmConfig


@pytest.mark.parametrize("d,word", [
    ({"intent": "navigate", "target": {"category": "stand"}}, "stand"),
    ({"intent": "find", "target": {"category": "mug", "relation": {"type": "on", "anchor": {"category": "to"}}}}, "to"),
    ({"intent": "sequence", "steps": [{"intent": "move", "motion": {}},
                                      {"intent": "navigate", "target": {"category": "put"}}]}, "put"),
    ({"intent": "navigate", "target": {"category": "chair", "superlative": {"kind": "closest",
                                                                            "anchor": {"category": "on"}}}}, "on"),
    ({"intent": "navigate", "target": {"category": "coat rack"}}, None),
    ({"intent": "navigate", "target": {"category": None, "relation": {"type": "between", "anchors": [
        {"category": "sofa"}, {"category": "lamp"}]}}}, None),
])
def test_bad_category_finds_verbs_and_function_words(d, word):
    assert bad_category(d) == word


def test_the_checker_turns_such_a_reading_into_a_clear_unknown():
    rules = RulesBackend(LlmConfig(use_embeddings=False))
    d = rules.check({"intent": "navigate", "target": {"category": "find"}, "utterance": "go find"}, "go find")
    assert d["intent"] == "unknown" and "find" in d["reason"]
    ok = {"intent": "navigate", "target": {"category": "fridge"}, "utterance": "go to the fridge"}
    assert rules.check(dict(ok), "go to the fridge")["intent"] == "navigate"
