"""nacbot-nlu training is deterministic for a seed: two tiny runs (a few steps) give identical weights."""
from __future__ import annotations

import hashlib

import pytest


def _digest(path) -> str:
    return hashlib.sha256((path / "nlu.safetensors").read_bytes()).hexdigest()


def test_the_same_seed_gives_the_same_weights_and_another_seed_does_not(tmp_path):
    pytest.importorskip("torch")
    from agent.llm.nlu.train import TrainConfig, train

    def run(name: str, seed: int):
        cfg = TrainConfig(seed=seed, n_train=48, n_val=8, epochs=1, batch=16, steps=2, threads=1,
                          out=str(tmp_path / name))
        meta = train(cfg, log=lambda *_: None)
        assert meta["steps"] == 2 and not meta["stopped_early"]
        return _digest(tmp_path / name)

    a, b, c = run("a", 3), run("b", 3), run("c", 4)
    assert a == b
    assert a != c


def test_a_negative_step_cap_is_refused():
    from agent.llm.nlu.train import TrainConfig
    with pytest.raises(ValueError, match="steps"):
        TrainConfig(steps=-1)
