"""Episode benchmarks: `nacbot bench --suite NAME | --episodes FILE` (DESIGN §6)."""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import time

from agent.bench.episodes import Episode, EpisodeError, load_episodes
from agent.bench.suites import EPISODE_SUITES

import importlib as _importlib

for _mod in ("agent.bench.suite_route", "agent.bench.suite_search", "agent.bench.suite_dialogue", "agent.bench.suite_faults"):
    try:  # suites that live beside their capability register themselves on import
        _importlib.import_module(_mod)
    except ModuleNotFoundError as _e:
        if _e.name != _mod:
            raise


def _kv(items: list[str], flag: str) -> dict:
    out = {}
    for it in items:
        if "=" not in it:
            raise EpisodeError(f"{flag} wants FIELD=VALUE, got {it!r}")
        k, v = it.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def _check_overrides(opts: dict) -> None:
    """Apply the --ten/--vlm/--lang overrides to default configs once and validate the whole tree
    (values, ranges, choices, the TEN within the base's limits): a bad value fails before any episode."""
    from agent.config import NacbotConfig, SystemConfig
    from agent.launcher import _override
    from agent.llm.config import LlmConfig
    from ten.config import TenConfig
    from vlmnode.config import VlmConfig
    _override(TenConfig(), dict(opts["ten_overrides"]))
    _override(VlmConfig(), dict(opts["vlm_overrides"]))
    _override(LlmConfig(), dict(opts["llm_overrides"]))
    sys_cfg = SystemConfig(perception=opts.get("perception", "oracle"), llm=opts.get("llm", "learned"),
                           ten_overrides=dict(opts["ten_overrides"]), vlm_overrides=dict(opts["vlm_overrides"]),
                           llm_overrides=dict(opts["llm_overrides"]))
    NacbotConfig.from_system(sys_cfg).validate()


def _worker(args: tuple[dict, dict]) -> dict:
    from agent.bench.runner import RunOptions, run_episode
    ep_json, opts = args
    d = dict(ep_json)
    known = {"id", "scene", "start", "turns", "level", "goal", "time_limit"}
    ep = Episode(id=d["id"], scene=d["scene"], start=d.get("start"), turns=d["turns"], level=d["level"],
                 goal=d["goal"], time_limit=d.get("time_limit", 300.0),
                 extra={k: v for k, v in d.items() if k not in known})
    arm = ep.extra.get("ten")
    if isinstance(arm, dict):  # an ablation arm's TEN settings (suite search-arms) win over --ten for its episode
        opts = {**opts, "ten_overrides": {**dict(opts.get("ten_overrides") or {}), **{str(k): str(v) for k, v in arm.items()}}}
    r = run_episode(ep, RunOptions(**opts))
    r["goal"] = ep.goal
    for k, v in ep.extra.items():  # e.g. route_class: kept for by_class tables
        r.setdefault(k, v)
    return r


def run_episode_bench(args: argparse.Namespace) -> int:
    from agent.bench.report import full_summary, write_episode_report
    from sim.scene import SceneError, load_scene
    try:
        if args.episodes:
            eps, suite = load_episodes(args.episodes), args.episodes
        else:
            eps, suite = EPISODE_SUITES[args.suite](args.seed), args.suite
        checked: set[str] = set()
        for e in eps:  # each scene parsed once here (a gen: scene takes ~0.1 s; 207 episodes use 6)
            if e.scene in checked:
                continue
            try:
                load_scene(e.scene)
            except SceneError as err:
                raise EpisodeError(f"episode {e.id}: field 'scene': {err}") from None
            checked.add(e.scene)
        opts = {"controller": getattr(args, "controller", None),
                "ten_overrides": _kv(getattr(args, "ten", []) or [], "--ten"),
                "vlm_overrides": _kv(getattr(args, "vlm", []) or [], "--vlm"),
                "llm_overrides": _kv(getattr(args, "lang", []) or [], "--lang")}
        _check_overrides(opts)
    except (EpisodeError, ValueError) as e:
        print(f"nacbot bench: {e}", file=sys.stderr)
        return 2
    jobs = max(1, int(args.jobs))
    ray_opts = None
    if getattr(args, "ray", None):
        from agent.bench.ray_exec import RayOptions
        try:
            ray_opts = RayOptions(address=args.ray, workers=jobs)
        except ValueError as e:
            print(f"nacbot bench: {e}", file=sys.stderr)
            return 2
    os.makedirs(args.out, exist_ok=True)
    stream = os.path.join(args.out, "episodes.jsonl")  # one line per finished episode: nothing lost on a stop
    results: list[dict] = []
    if getattr(args, "resume", False) and os.path.exists(stream):
        want = {e.id for e in eps}
        with open(stream, encoding="utf-8") as f:
            for line in f:
                try:
                    r = json.loads(line)
                except ValueError:
                    continue  # a line cut by the interruption
                if r.get("id") in want and r["id"] not in {x["id"] for x in results}:
                    results.append(r)
    with open(stream, "w", encoding="utf-8") as f:  # rewritten whole: a line cut by the stop is dropped
        f.writelines(json.dumps(r, default=float) + "\n" for r in results)
    done_ids = {r["id"] for r in results}
    work = [(e.to_json(), opts) for e in eps if e.id not in done_ids]
    n_total = len(eps)
    t0 = time.monotonic()

    def progress(r: dict, busy: str | None = None) -> None:
        if r["id"] in {x["id"] for x in results}:
            return  # every episode recorded once
        results.append(r)
        with open(stream, "a", encoding="utf-8") as f:
            f.write(json.dumps(r, default=float) + "\n")
        done, n = len(results), n_total
        bar = "#" * int(30 * done / n)
        sr = sum(1 for x in results if x.get("success")) / done
        print(f"\r[{bar:<30}] {done}/{n}  SR so far {sr:.2f}  {time.monotonic() - t0:.0f}s  last {r['id']}"
              f" {'ok' if r.get('success') else 'FAIL'}" + (f"  {busy}" if busy else "") + "   ",
              end="" if busy is None or sys.stderr.isatty() else "\n", file=sys.stderr, flush=True)

    run_info: dict = {"executor": "local"}
    if ray_opts is not None:
        from agent.bench.ray_exec import RayBenchError, run_on_ray
        try:
            if work:
                run_info = run_on_ray(work, ray_opts, jobs, progress, lambda m: print(m, file=sys.stderr, flush=True))
        except RayBenchError as e:
            print(f"\nnacbot bench: {e}", file=sys.stderr)
            return 2
    elif jobs == 1:
        for w in work:
            progress(_worker(w))
    else:
        # longest first (by time limit; suite order within one): no long episode left alone at the end
        work.sort(key=lambda w: -float(w[0].get("time_limit") or 0.0))
        ctx = mp.get_context("spawn")
        with ctx.Pool(jobs) as pool:  # a worker keeps its worlds and compiled code: ~25 s saved per episode it reuses them for
            for r in pool.imap_unordered(_worker, work):
                progress(r)
    print(file=sys.stderr)
    order = {e.id: i for i, e in enumerate(eps)}
    results.sort(key=lambda r: order.get(r["id"], 0))
    summary = full_summary(results)
    summary["run"] = {"wall_s": round(time.monotonic() - t0, 1), "jobs": jobs, "resumed": n_total - len(work)}
    ran = [r for r in results if r["id"] in {w[0]["id"] for w in work}]
    cpu = [r["cpu_s"] for r in ran if r.get("cpu_s") is not None]
    if cpu:  # one worker would need about the CPU time of the episodes: an estimate, labelled so in report.md
        summary["run"]["cpu_s_per_episode"] = round(sum(cpu) / len(cpu), 2)
        summary["run"]["speedup_est"] = round(sum(cpu) / max(summary["run"]["wall_s"], 1e-6), 2)
        summary["run"]["busy_workers_mean"] = round(sum(r.get("wall_time") or 0.0 for r in ran)
                                                    / max(summary["run"]["wall_s"], 1e-6), 2)
    summary["run"].update(run_info)
    write_episode_report(args.out, suite, results, summary)
    print(json.dumps({"suite": suite, "summary": {k: v for k, v in summary.items() if k != "by_scene"}},
                     indent=1, default=float))
    return 0


__all__ = ["run_episode_bench", "EPISODE_SUITES", "load_episodes", "EpisodeError"]
