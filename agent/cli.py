"""The `nacbot` command line (DESIGN §4)."""
from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from typing import Any, Sequence

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


def _start(text: str) -> tuple[float, float, float]:
    try:
        x, y, yaw = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--start wants X,Y,YAW (metres, metres, radians), got {text!r}")
    return (x, y, yaw)


def _auth(text: str) -> tuple[str, str]:
    if ":" not in text:
        raise argparse.ArgumentTypeError("--auth wants user:password")
    user, pw = text.split(":", 1)
    return (user, pw)


class RegistryChoices:
    """argparse choices read from a registry (agent.config.CHOICES) when first checked, not at start-up."""

    def __init__(self, key: str):
        self.key = key

    def _names(self) -> tuple[str, ...]:
        from agent.config import CHOICES
        return CHOICES[self.key]()

    def __contains__(self, item: object) -> bool:
        return item in self._names()

    def __iter__(self):
        return iter(self._names())


LLM_CHOICES = RegistryChoices("system.llm")  # agent.llm.backends.BACKENDS


def _set_arg(sp: argparse.ArgumentParser) -> None:
    sp.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="set any config field, checked before anything starts: sections system, sim, ten "
                         "(ten.teb.horizon=2.5), vlm, llm, rag, page, record (agent.config.NacbotConfig)")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="nacbot", description="Language-grounded assistant robot in a simulated indoor world.")
    p.add_argument("-v", "--verbose", action="count", default=0, help="more logging (-vv for debug)")
    sub = p.add_subparsers(dest="cmd", required=True)

    def system_args(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("--scene", default="demo", help="scene name (see `nacbot scenes`) or gen:SEED")
        sp.add_argument("--bus", default="inproc", choices=RegistryChoices("system.bus"))
        sp.add_argument("--namespace", default="", help="ROS namespace (several robots on one graph)")
        sp.add_argument("--llm", default="learned", choices=LLM_CHOICES,
                        help="language backend (default learned: nacbot-nlu on this CPU; rules: the old grammar)")
        sp.add_argument("--perception", default="oracle", choices=RegistryChoices("system.perception"))
        sp.add_argument("--memory-dir", default=None, help="where object memory and the RAG store persist")
        _set_arg(sp)

    r = sub.add_parser("run", help="start the world, all nodes and the web page")
    system_args(r)
    r.add_argument("--host", default="127.0.0.1")
    r.add_argument("--port", type=int, default=7860)
    r.add_argument("--auth-file", default=None,
                   help="file whose first line is user:password for the page (or set NACBOT_AUTH=user:password)")
    r.add_argument("--auth", type=_auth, default=None,
                   help="user:password for the page (deprecated: visible in the process list; use --auth-file)")
    r.add_argument("--start", type=_start, default=None, help="X,Y,YAW start pose")
    r.add_argument("--record", default=None, help="record all topics to this MCAP file")
    r.add_argument("--no-memory", action="store_true",
                   help="keep nothing across restarts (default: object memory, RAG store and task log persist "
                        "under $XDG_STATE_HOME/nacbot or ~/.local/state/nacbot; --memory-dir overrides)")

    c = sub.add_parser("chat", help="headless: send utterances, print one JSON line each")
    system_args(c)
    c.add_argument("--start", type=_start, default=None, help="X,Y,YAW start pose")
    c.add_argument("--timeout", type=float, default=300.0, help="wall seconds to wait per utterance")
    c.add_argument("--conversation", action="store_true",
                   help='send each utterance with mode "conversation": answers only, the robot never moves')
    c.add_argument("utterance", nargs="+")

    pa = sub.add_parser("parse", help="print the directive for each utterance")
    pa.add_argument("--jsonl", default=None, help='file of {"text": ...} lines')
    pa.add_argument("--llm", default="learned", choices=LLM_CHOICES)
    pa.add_argument("utterance", nargs="*")

    rec = sub.add_parser("record", help="record all topics of a running ROS 2 robot to MCAP")
    rec.add_argument("rest", nargs=argparse.REMAINDER, help="FILE.mcap [--duration S] (see python -m agent.record -h)")

    sub.add_parser("scenes", help="list scene names")
    s = sub.add_parser("scene", help="scene commands")
    ssub = s.add_subparsers(dest="scene_cmd", required=True)
    sh = ssub.add_parser("show", help="print a scene's objects as JSON")
    sh.add_argument("name")

    b = sub.add_parser("bench", help="run evaluation episodes or component benchmarks")
    g = b.add_mutually_exclusive_group()
    g.add_argument("--suite", default=None)
    g.add_argument("--episodes", default=None, help="episode file (YAML or JSONL)")
    b.add_argument("--out", default="bench_out")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--jobs", type=int, default=1)
    b.add_argument("--ray", nargs="?", const="auto", default=None, metavar="auto|ADDRESS",
                   help="run the episodes on a Ray cluster (pip install 'nacbot[ray]'): auto starts a local one with"
                        " --jobs workers; ADDRESS (host:port) joins a running one (docs/RAY.md)")
    b.add_argument("--resume", action="store_true",
                   help="keep the episodes already in OUT/episodes.jsonl (an interrupted run) and run the rest")
    b.add_argument("--controller", default=None, choices=RegistryChoices("system.controller"))
    _set_arg(b)
    b.add_argument("--ten", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a TenConfig field for every episode (ablations), e.g. search_guidance=frontier")
    b.add_argument("--vlm", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a VlmConfig field for every episode (ablations), e.g. verify=false, use_masks=false")
    b.add_argument("--lang", action="append", default=[], metavar="FIELD=VALUE",
                   help="override an LlmConfig field for every episode (ablations), e.g. decompose=false")
    t = sub.add_parser("train", help="train a model of nacbot's own from generated data (not part of CI)")
    tsub = t.add_subparsers(dest="train_cmd", required=True)
    tl = tsub.add_parser("language", help="the nacbot-nlu parser (MiniLM + intent and slot heads)")
    tl.add_argument("--seed", type=int, default=0)
    tl.add_argument("--out", default=None, help="weights folder (default: the committed agent/llm/nlu/weights)")
    tl.add_argument("--n-train", type=int, default=None, help="generated training utterances")
    tl.add_argument("--epochs", type=int, default=None)
    tl.add_argument("--max-minutes", type=float, default=None, help="wall-clock budget")
    tl.add_argument("--steps", type=int, default=None, help="optimiser steps at most (default: the epochs decide)")
    tp = tsub.add_parser("perception", help="nacbot-vision (--perception learned) on rendered training scenes")
    tp.add_argument("--seed", type=int, default=0)
    tp.add_argument("--out", default=None, help="weights folder (default: the committed vlmnode/learn/weights)")
    tp.add_argument("--steps", type=int, default=None, help="optimiser steps (default: the committed run's)")
    tp.add_argument("--max-minutes", type=float, default=None, help="wall-clock safety stop")
    tp.add_argument("--stage", choices=("all", "network", "instances"), default="all",
                    help="network, the whole-instance classifier on the network's frozen features, or both")
    return p


def _train_config(cls: type, args: argparse.Namespace, keys: tuple[str, ...]) -> Any:
    """A trainer's config from the options given (None, said on stderr, when it rejects a value)."""
    try:
        return cls(**{k: getattr(args, k) for k in keys if getattr(args, k, None) is not None})
    except ValueError as e:
        print(f"nacbot train: {e}", file=sys.stderr)
        return None


def cmd_train_perception(args: argparse.Namespace) -> int:
    from vlmnode.learn.train import TrainConfig, train
    cfg = _train_config(TrainConfig, args, ("seed", "out", "steps", "max_minutes"))
    if cfg is None:
        return 2
    from agent.training.perception_render import render_dataset
    log = lambda m: print(m, file=sys.stderr, flush=True)  # noqa: E731
    res = {"out": cfg.out}
    if args.stage in ("all", "network"):
        meta = train(cfg, log=log, render=render_dataset)
        res.update(validation=meta["validation"], minutes=meta["total_minutes"])
    if args.stage in ("all", "instances"):
        from agent.training.perception_instances import train_instance_stage
        imeta = train_instance_stage(cfg, log=log)
        res["instances"] = {"validation": {k: v for k, v in imeta["validation"].items() if k != "by_category"},
                            "minutes": imeta["feature_minutes"] + imeta["fit_minutes"]}
    print(json.dumps(res))
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    if args.train_cmd == "perception":
        return cmd_train_perception(args)
    from agent.llm.nlu.train import TrainConfig, train
    cfg = _train_config(TrainConfig, args, ("seed", "out", "n_train", "epochs", "max_minutes", "steps"))
    if cfg is None:
        return 2
    meta = train(cfg, log=lambda m: print(m, file=sys.stderr, flush=True))
    from agent.llm.nlu.record import record
    meta = record(cfg.out)  # the check the weights test repeats, and the dev held-out figures
    print(json.dumps({"out": cfg.out, "validation": meta["validation"], "minutes": meta["train_minutes"],
                      "check": meta["check"], "dev_heldout": meta["dev_heldout"]}))
    return 0


def _scene_or_exit(name: str) -> Any:
    from sim.scene import SceneError, load_scene
    try:
        return load_scene(name)
    except SceneError as e:
        print(f"nacbot: {e}", file=sys.stderr)
        raise SystemExit(2)


def cmd_scenes(args: argparse.Namespace) -> int:
    from sim.scene import list_scenes
    for name in list_scenes():
        print(name)
    return 0


def cmd_scene_show(args: argparse.Namespace) -> int:
    print(json.dumps(_scene_or_exit(args.name).to_json()))
    return 0


def cmd_parse(args: argparse.Namespace) -> int:
    from agent.llm import parse
    texts: list[str] = []
    if args.jsonl:
        with open(args.jsonl, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    texts.append(str(json.loads(line)["text"]))
                except (ValueError, KeyError, TypeError) as e:
                    print(f"nacbot: {args.jsonl}:{n}: expected {{\"text\": ...}} ({e})", file=sys.stderr)
                    return 2
    texts.extend(args.utterance)
    if not texts:
        print("nacbot parse: give an UTTERANCE or --jsonl FILE", file=sys.stderr)
        return 2
    for t in texts:
        print(json.dumps(parse(t, backend=args.llm)), flush=True)
    return 0


def _system_config(args: argparse.Namespace, realtime: float | None) -> Any:
    """The SystemConfig of run/chat, its whole NacbotConfig checked first: a bad --set exits 2."""
    from agent.config import ConfigError, NacbotConfig, SystemConfig, parse_sets
    try:
        cfg = SystemConfig(scene=args.scene, start=getattr(args, "start", None), bus=args.bus,
                           namespace=args.namespace, llm=args.llm, perception=args.perception,
                           realtime_factor=realtime, memory_dir=args.memory_dir,
                           overrides=parse_sets(getattr(args, "set", []) or []))
        NacbotConfig.from_system(cfg).validate()
    except ConfigError as e:
        print(f"nacbot: {e}", file=sys.stderr)
        raise SystemExit(2)
    return cfg


def run_memory_dir(args: argparse.Namespace) -> str | None:
    """`nacbot run`'s memory: --no-memory -> None, --memory-dir DIR -> DIR, else the XDG state dir.
    (`chat` and the bench keep memory only when --memory-dir asks: their results stay reproducible.)"""
    if getattr(args, "no_memory", False):
        if args.memory_dir:
            raise SystemExit("nacbot: --memory-dir and --no-memory contradict each other")
        return None
    if args.memory_dir:
        return args.memory_dir
    from agent.config import default_state_dir
    return default_state_dir()


def cmd_chat(args: argparse.Namespace) -> int:
    from agent.client import RobotClient
    from agent.launcher import System
    _scene_or_exit(args.scene)
    system = System(_system_config(args, realtime=None)).build()
    client = RobotClient(system.bus, name="chat")
    system.start()
    try:
        if not client.wait_ready(timeout=args.timeout):
            print("nacbot: warning: no camera frame was processed yet", file=sys.stderr)
        for u in args.utterance:
            # an envelope with a fresh id per utterance; the reply is the one naming it (in_reply_to)
            r = client.ask(u, timeout=args.timeout, mode="conversation" if args.conversation else None)
            print(json.dumps(r.to_json()), flush=True)
    finally:
        system.shutdown()
    return 0


def page_auth(args: argparse.Namespace) -> tuple[str, str] | None:
    """The page's login: --auth-file, else --auth (kept, with a warning: argv is public), else NACBOT_AUTH."""
    from nacgui.security import parse_credentials, read_auth_file
    if getattr(args, "auth_file", None):
        return read_auth_file(args.auth_file)
    if getattr(args, "auth", None):
        print("nacbot: warning: --auth user:password is visible in the process list to every user of this "
              "machine; use --auth-file PATH or NACBOT_AUTH instead", file=sys.stderr, flush=True)
        return args.auth
    if os.environ.get("NACBOT_AUTH"):
        return parse_credentials(os.environ["NACBOT_AUTH"], "NACBOT_AUTH")
    return None


def cmd_run(args: argparse.Namespace) -> int:
    from agent.config import GuiConfig
    from agent.launcher import System, install_signal_handlers
    _scene_or_exit(args.scene)
    try:
        auth = page_auth(args)
    except ValueError as e:
        print(f"nacbot: {e}", file=sys.stderr)
        return 2
    args.memory_dir = run_memory_dir(args)
    print(f"nacbot: memory in {args.memory_dir}" if args.memory_dir else "nacbot: memory off (--no-memory)",
          file=sys.stderr, flush=True)
    system = System(_system_config(args, realtime=1.0)).build()
    done = install_signal_handlers(system)
    recorder = None
    try:
        if args.record:
            from agent.record.config import RecordConfig
            from agent.record.recorder import McapRecorder
            recorder = McapRecorder(system.bus, RecordConfig(path=args.record), namespace=args.namespace)
        from nacgui.app import launch
        system.start()
        page = launch(system, GuiConfig(host=args.host, port=args.port, auth=auth))
        print(f"nacbot: page at {page.url}  (Ctrl-C stops)", flush=True)   # --port 0: the port it bound
        while not done.wait(0.5):
            pass
    finally:
        if recorder is not None:
            counts = recorder.close()
            print(f"nacbot: recorded {sum(counts.values())} messages on {len(counts)} topics to {args.record}",
                  file=sys.stderr)
        system.shutdown()
    return 0


def cmd_record(args: argparse.Namespace) -> int:
    from agent.record.__main__ import main as record_main
    return int(record_main(args.rest) or 0)


def _bench_sets(args: argparse.Namespace) -> None:
    """`bench --set ten.x=V` is `--ten x=V` (vlm: --vlm, llm: --lang): the bench runs take those sections."""
    from agent.config import ConfigError, parse_sets
    flags = {"ten": "ten", "vlm": "vlm", "llm": "lang"}
    for key, value in parse_sets(getattr(args, "set", []) or []).items():
        section, path = key.split(".", 1)
        if section not in flags:
            raise ConfigError(f"bench --set takes sections {', '.join(flags)} (got {key!r}); "
                              "other sections are fixed for reproducible episodes")
        getattr(args, flags[section]).append(f"{path}={value}")


def cmd_bench(args: argparse.Namespace) -> int:
    from agent.bench.dispatch import run_bench
    from agent.config import ConfigError
    try:
        _bench_sets(args)
    except ConfigError as e:
        print(f"nacbot bench: {e}", file=sys.stderr)
        return 2
    return run_bench(args)


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    level = [logging.WARNING, logging.INFO, logging.DEBUG][min(args.verbose, 2)]
    logging.basicConfig(level=level, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    handlers = {"run": cmd_run, "chat": cmd_chat, "parse": cmd_parse, "scenes": cmd_scenes,
                "scene": cmd_scene_show, "bench": cmd_bench, "record": cmd_record, "train": cmd_train}
    try:
        return handlers[args.cmd](args)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
