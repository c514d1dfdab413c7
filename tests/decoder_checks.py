"""Shared NLU test checks: the decoder, given a generator's own tags and step classes, rebuilds its directive
(one copy of the check that several grammar tests make of their generators)."""
from __future__ import annotations

import random
from typing import Any, Callable

from agent.llm.nlu.corpus import to_example
from agent.llm.nlu.decode import decode, split_steps
from agent.llm.nlu.grammar import Clause
from agent.llm.nlu.train import step_class


def without_free_text(d: Any) -> Any:
    """The directive without its free text ("utterance", "text"), as the generators' and the decoder's compare."""
    if isinstance(d, dict):
        return {k: without_free_text(v) for k, v in d.items() if k not in ("utterance", "text")}
    if isinstance(d, list):
        return [without_free_text(x) for x in d]
    return d


def assert_decoder_rebuilds(gen: Callable[[random.Random], Clause], seed: int, n: int) -> None:
    """Given the generator's tags (and each step's class), the decoder builds the generator's directive, for
    `n` clauses drawn from `gen` with random seed `seed`."""
    rng = random.Random(seed)
    for _ in range(n):
        c = gen(rng)
        ex = to_example(c.segs, c.intent, c.directive, rng, 0.0)
        parse = None
        if ex.intent == "sequence":
            gold = [step_class(s) for s in ex.directive["steps"]]
            parse = lambda pieces, ex=ex, gold=gold: [(g, t) for g, (_, t) in zip(gold, split_steps(ex.words, ex.tags))]
        got = decode(ex.words, ex.intent, ex.tags, ex.text, parse=parse)
        assert without_free_text(got) == without_free_text(ex.directive), ex.text
