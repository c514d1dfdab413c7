"""Record what a trained nacbot-nlu scores into its nlu.json: the check the weights test repeats (first 300
of the validation split, 1 torch thread) and the dev held-out figures (measured, never tuned on).

`python -m agent.llm.nlu.record [DIR]` (run by `nacbot train language` after training).
"""
from __future__ import annotations

import json
import random
import sys
from pathlib import Path

from agent.llm.nlu.parser import WEIGHTS


def record(model_dir: str | Path = WEIGHTS) -> dict:
    import torch
    from transformers import AutoTokenizer

    from agent.llm.nlu.corpus import build
    from agent.llm.nlu.evaluate import DEV, evaluate as dev_evaluate, parser_for
    from agent.llm.nlu.model import encoder_path, load
    from agent.llm.nlu.train import TrainConfig, evaluate
    d = Path(model_dir)
    meta = json.loads((d / "nlu.json").read_text())
    torch.set_num_threads(1)
    cfg = TrainConfig(**{**meta["config"], "out": str(d)})
    data = build(cfg.n_train + cfg.n_val, seed=cfg.seed)
    random.Random(cfg.seed).shuffle(data)
    model, _ = load(d)
    check = evaluate(model, AutoTokenizer.from_pretrained(encoder_path()), data[:300])
    meta["check"] = {**check, "what": "first 300 of the validation split, 1 torch thread (tests/test_nlu_weights.py)"}
    items = [json.loads(line) for line in DEV.read_text(encoding="utf-8").splitlines() if line.strip()]
    meta["dev_heldout"] = {"file": "tests/data/nlu_dev_heldout.jsonl",
                           "what": "hand-written dev held-out set, never trained or tuned on; 'model' = raw model "
                                   "output, 'backend' = the whole --llm learned path (python -m agent.llm.nlu.evaluate)"}
    for name, key in (("learned", "model"), ("learned-backend", "backend")):
        if name == "learned-backend" and d.resolve() != WEIGHTS.resolve():
            continue  # the backend loads the packaged weights only
        r = dev_evaluate(items, parser_for(name, str(d)))
        meta["dev_heldout"][key] = {k: r[k] for k in ("n", "intent_accuracy", "class_accuracy", "field_accuracy",
                                                      "exact_match", "latency_ms")}
    (d / "nlu.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta


if __name__ == "__main__":
    m = record(sys.argv[1] if len(sys.argv) > 1 else WEIGHTS)
    print(json.dumps({"check": m["check"], "dev_heldout": m["dev_heldout"]}, indent=1))
