"""`nacbot bench`: dispatch a suite by name and write report.json / report.md.

Component suites (sim, planner, perception, language, qa) call their package's
benchmark function; episode suites run through the real system (see agent.bench).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any, Callable


def _sim(args: argparse.Namespace) -> dict:
    from sim.bench import run_sim_bench
    return run_sim_bench()


def _planner(args: argparse.Namespace) -> dict:
    from ten.bench import run_planner_bench
    return run_planner_bench(seed=args.seed)


def _perception(args: argparse.Namespace) -> dict:
    """`--vlm FIELD=VALUE` applies here too: `--vlm verify=false` / `--vlm use_masks=false` are the
    thesis Table 5.1 ablations (no verification / boxes instead of masks)."""
    from agent.bench import EpisodeError, _kv
    from agent.launcher import _override
    from agent.bench.perception import run_perception_bench
    from vlmnode.config import VlmConfig
    try:
        over = _kv(getattr(args, "vlm", []) or [], "--vlm")
        cfg = _override(VlmConfig(), over)
    except (EpisodeError, ValueError) as e:
        print(f"nacbot bench: {e}", file=sys.stderr)
        raise SystemExit(2)
    rep = run_perception_bench(cfg=cfg)
    rep["ablation"] = over
    return rep


def _language(args: argparse.Namespace) -> dict:
    """Training-style and held-out sets for `--lang backend=NAME` (default learned), plus the hand-written
    dev held-out set of issue L scored for the rules and the learned parser side by side."""
    from agent.bench import EpisodeError, _kv
    from agent.launcher import _override
    from agent.llm.bench import run_language_bench
    from agent.llm.config import LlmConfig
    from agent.llm.nlu.evaluate import DEV, evaluate, parser_for
    try:
        cfg = _override(LlmConfig(), _kv(getattr(args, "lang", []) or [], "--lang"))
    except (EpisodeError, ValueError) as e:
        print(f"nacbot bench: {e}", file=sys.stderr)
        raise SystemExit(2)
    rep = run_language_bench(backend=cfg.backend, cfg=cfg)
    rep["backend"] = cfg.backend
    with open(DEV, encoding="utf-8") as f:
        items = [json.loads(line) for line in f if line.strip()]
    rep["dev_heldout"] = {}
    for name in ("rules", "learned", "learned-backend"):  # learned: the model alone; -backend: as the robot reads
        try:
            r = evaluate(items, parser_for(name))
        except Exception as e:  # e.g. no trained weights: say so instead of a number
            rep["dev_heldout"][name] = {"error": f"{type(e).__name__}: {e}"}
            continue
        r.pop("failures")
        rep["dev_heldout"][name] = r
    return rep


def _hostile(args: argparse.Namespace) -> dict:
    from agent.llm.hostile import run_hostile_bench
    return run_hostile_bench(seed=args.seed)


def _qa(args: argparse.Namespace) -> dict:
    from rag.bench import run_qa_bench
    return run_qa_bench()


def _faults(args: argparse.Namespace) -> dict:
    from agent.bench.suite_faults import run_faults_bench
    return run_faults_bench()


COMPONENT_SUITES: dict[str, Callable[[argparse.Namespace], dict]] = {
    "sim": _sim, "planner": _planner, "perception": _perception, "language": _language, "qa": _qa,
    "hostile": _hostile,
    "faults": _faults,
}


def write_report(out: str, suite: str, summary: dict, episodes: list[dict] | None = None) -> str:
    """Write report.json and a readable report.md; returns the json path."""
    os.makedirs(out, exist_ok=True)
    report = {"suite": suite, "episodes": episodes or [], "summary": summary}
    path = os.path.join(out, "report.json")
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump(report, f, indent=2, default=float)
    os.replace(path + ".tmp", path)
    lines = [f"# nacbot bench: {suite}", "", "| metric | value |", "|---|---|"]
    for k, v in summary.items():
        if not isinstance(v, (dict, list)):
            lines.append(f"| {k} | {v:.4g} |" if isinstance(v, float) else f"| {k} | {v} |")
    for k, v in summary.items():
        if isinstance(v, dict):
            lines += ["", f"## {k}", "", "```json", json.dumps(v, indent=2, default=float), "```"]
    with open(os.path.join(out, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    return path


def run_bench(args: argparse.Namespace) -> int:
    if args.episodes or (args.suite and args.suite not in COMPONENT_SUITES):
        try:
            from agent.bench import run_episode_bench, EPISODE_SUITES
        except ImportError:
            EPISODE_SUITES = {}
            run_episode_bench = None
        if args.episodes or args.suite in EPISODE_SUITES:
            return run_episode_bench(args)
        known = sorted(set(COMPONENT_SUITES) | set(EPISODE_SUITES))
        print(f"nacbot bench: unknown suite {args.suite!r}; known: {', '.join(known)}", file=sys.stderr)
        return 2
    if not args.suite:
        print("nacbot bench: give --suite NAME or --episodes FILE", file=sys.stderr)
        return 2
    if getattr(args, "ray", None):
        print(f"nacbot bench: --ray runs episode suites; {args.suite!r} is a component suite (run it without --ray)",
              file=sys.stderr)
        return 2
    summary = COMPONENT_SUITES[args.suite](args)
    write_report(args.out, args.suite, summary)
    print(json.dumps({"suite": args.suite, "summary": summary}, indent=2, default=float))
    return 0
