"""Record what a trained nacbot-nlu scores into its nlu.json: the check the weights test repeats (first 300
of the validation split, 1 torch thread) and the development sets' figures (tests/data/nlu_probe*.jsonl).

`python -m agent.llm.nlu.record [DIR]` (run by `nacbot train language` after training). The dev held-out
figures are not measured here, so that no decision about a training run can lean on them: they are measured
once, when a run is kept, by `python -m agent.llm.nlu.evaluate [--backend learned-backend] --record DIR`.
"""
from __future__ import annotations

import json
import random
import sys
from pathlib import Path

from agent.llm.nlu.parser import WEIGHTS

DATA = Path(__file__).resolve().parents[3] / "tests" / "data"
PROBES = {"probe": ("nlu_probe.jsonl", "engineer L's hand-written GPSR-style and everyday set"),
          "probe2": ("nlu_probe2.jsonl", "helper D's hand-written set of voices and structures the grammar lacked"),
          "probe3": ("nlu_probe3.jsonl", "helper L's hand-written set of multi-sentence turns, verb-less goal lists, "
                                         "remarks around requests and goals named as goals")}
HELDOUT_WHAT = ("hand-written dev held-out set, never trained or tuned on; 'model' = raw model output, 'backend' = "
                "the whole --llm learned path (python -m agent.llm.nlu.evaluate [--backend learned-backend]); "
                "measured once per kept run, not by training")


def record(model_dir: str | Path = WEIGHTS) -> dict:
    import torch
    from transformers import AutoTokenizer

    from agent.llm.nlu.corpus import build
    from agent.llm.nlu.evaluate import evaluate as dev_evaluate, parser_for
    from agent.llm.nlu.model import encoder_path, load
    from agent.llm.nlu.train import TrainConfig, evaluate
    d = Path(model_dir)
    meta = json.loads((d / "nlu.json").read_text())
    torch.set_num_threads(1)
    cfg = TrainConfig(**{**meta["config"], "out": str(d)})
    data = build(cfg.n_train + cfg.n_val, seed=cfg.seed, speaker=cfg.speaker)
    random.Random(cfg.seed).shuffle(data)
    model, _ = load(d)
    check = evaluate(model, AutoTokenizer.from_pretrained(encoder_path()), data[:300])
    meta["check"] = {**check, "what": "first 300 of the validation split, 1 torch thread (tests/test_nlu_weights.py)"}
    meta.setdefault("dev_heldout", {"file": "tests/data/nlu_dev_heldout.jsonl", "what": HELDOUT_WHAT})
    for set_name, (file, what) in PROBES.items():
        path = DATA / file
        if not path.exists():
            continue
        items = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
        meta[set_name] = {"file": f"tests/data/{file}", "what": f"{what}: a development set (its failures guided "
                                                                 "the grammar), not held out"}
        for name, key in (("learned", "model"), ("learned-backend", "backend")):
            if name == "learned-backend" and d.resolve() != WEIGHTS.resolve():
                continue  # the backend loads the packaged weights only
            r = dev_evaluate(items, parser_for(name, str(d)))
            meta[set_name][key] = scores(r)
    (d / "nlu.json").write_text(json.dumps(meta, indent=1) + "\n")
    return meta


def scores(r: dict) -> dict:
    """The figures of an evaluation kept in nlu.json."""
    return {k: r[k] for k in ("n", "intent_accuracy", "class_accuracy", "field_accuracy", "exact_match",
                              "latency_ms")}


def record_heldout(model_dir: str | Path, key: str, r: dict) -> None:
    """One dev held-out evaluation ('model' or 'backend') into nlu.json, as measured."""
    f = Path(model_dir) / "nlu.json"
    meta = json.loads(f.read_text())
    meta["dev_heldout"] = {**meta.get("dev_heldout", {}), "file": "tests/data/nlu_dev_heldout.jsonl",
                           "what": HELDOUT_WHAT, key: scores(r)}
    f.write_text(json.dumps(meta, indent=1) + "\n")


if __name__ == "__main__":
    m = record(sys.argv[1] if len(sys.argv) > 1 else WEIGHTS)
    print(json.dumps({k: m[k] for k in ("check", *PROBES) if k in m}, indent=1))
