"""Fault: SIGKILL mid-task and restart, with persistent memory (issue K, the `faults` suite).

`measure_fault_restart()` starts the robot the way `nacbot run` builds it (same argument parsing, same
memory-dir resolution, real time; only the web page is left out) in a child process, has a short
conversation, gives it a motion task, SIGKILLs it by pid while the task runs, starts it again on the
same memory and reports what survived:

    {"objects_before", "objects_after", "objects_kept", "conversation_kept", "task_interrupted",
     "interrupted_reply", "ready_s", "ready_after_restart_s", "memory_dir", ...}

Run alone: ``python -m agent.bench.fault_restart [--memory-dir DIR]`` prints that dict as JSON.
The child side is ``python -m agent.bench.fault_restart child [run options]``: it prints one
``@@ {json}`` line per event on stdout and takes one JSON command per line on stdin.
"""
from __future__ import annotations

import argparse
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any, Sequence

PREFIX = "@@ "
CHAT = "hello robot, my name is Ada"  # the conversation turn that must survive
TASK = "turn around"  # the motion task that is killed mid-way


# ----------------------------------------------------------------------------- child
def _emit(event: str, **kw: Any) -> None:
    sys.stdout.write(PREFIX + json.dumps({"event": event, **kw}, default=str) + "\n")
    sys.stdout.flush()


def _wait(pred, timeout: float) -> bool:
    """Poll a condition of the running system (wall clock; the child runs in real time)."""
    end = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > end:
            return bool(pred())
        time.sleep(0.02)
    return True


def child_main(argv: Sequence[str]) -> int:
    """The robot as `nacbot run` composes it, driven over stdin/stdout."""
    import logging
    from agent.cli import _system_config, build_parser, run_memory_dir
    from agent.client import RobotClient
    from agent.launcher import System
    from vlmnode.node import VLMNode
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    args = build_parser().parse_args(["run", *argv])
    args.memory_dir = run_memory_dir(args)
    t0 = time.monotonic()
    system = System(_system_config(args, realtime=1.0)).build()
    vlm = next(n for n in system.nodes if isinstance(n, VLMNode))
    ans = getattr(system, "_answerer", None)
    store = getattr(ans, "store", None)
    _emit("built", memory_dir=args.memory_dir, objects=sorted(vlm.memory.objects),
          conversation=[r["meta"].get("user") for r in store.records("conversation")] if store else [],
          interrupted=[m.get("utterance") for m in getattr(ans, "interrupted", [])],
          built_s=round(time.monotonic() - t0, 3))
    client = RobotClient(system.bus, name="fault_restart")
    system.start()
    ok = client.wait_ready(timeout=300)
    _emit("ready", ok=ok, ready_s=round(time.monotonic() - t0, 3))
    journal = Path(args.memory_dir) / "rag" / "task_journal.jsonl" if args.memory_dir else None
    objects_file = Path(args.memory_dir) / "objects.json" if args.memory_dir else None
    try:
        for line in sys.stdin:
            cmd = json.loads(line)
            if cmd["op"] == "ask":
                r = client.ask(cmd["text"], timeout=float(cmd.get("timeout", 120)))
                _emit("reply", text=r.reply, status=r.status)
            elif cmd["op"] == "start":  # start a task; report once it runs and is journaled
                client.send(cmd["text"])
                running = _wait(lambda: journal is not None and journal.exists() and b'"open"' in journal.read_bytes()
                                and (objects_file is None or objects_file.exists()), float(cmd.get("timeout", 60)))
                opened = [json.loads(x) for x in journal.read_bytes().splitlines() if b'"open"' in x] if running else []
                _emit("started", ok=running, state=opened[-1].get("state") if opened else None,
                      task_id=opened[-1].get("task_id") if opened else None, objects=sorted(list(vlm.memory.objects)))
            elif cmd["op"] == "quit":
                break
    finally:
        system.shutdown()
    return 0


# ----------------------------------------------------------------------------- parent
class _Child:
    """One child robot process and its event stream."""

    def __init__(self, run_args: list[str], env: dict[str, str] | None, cwd: str | None):
        self.t0 = time.monotonic()
        self.p = subprocess.Popen([sys.executable, "-m", "agent.bench.fault_restart", "child", *run_args],
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True, env=env, cwd=cwd, bufsize=1)
        self.events: queue.Queue = queue.Queue()
        self.stderr: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=self._read_err, daemon=True).start()

    def _read(self) -> None:
        for line in self.p.stdout:
            if line.startswith(PREFIX):
                self.events.put(json.loads(line[len(PREFIX):]))
        self.events.put({"event": "exit"})

    def _read_err(self) -> None:
        for line in self.p.stderr:
            self.stderr.append(line)
            del self.stderr[:-200]

    def expect(self, event: str, timeout: float) -> dict:
        """The next event, which must be `event` (the child's stderr tail is in the error otherwise)."""
        try:
            e = self.events.get(timeout=timeout)
        except queue.Empty:
            e = {"event": "timeout"}
        if e.get("event") != event:
            raise RuntimeError(f"expected {event!r} from the robot, got {e}; stderr:\n{''.join(self.stderr[-40:])}")
        e["_t"] = time.monotonic() - self.t0
        return e

    def send(self, **cmd: Any) -> None:
        self.p.stdin.write(json.dumps(cmd) + "\n")
        self.p.stdin.flush()

    def kill(self) -> int:
        os.kill(self.p.pid, signal.SIGKILL)
        return self.p.wait(timeout=60)

    def quit(self) -> None:
        if self.p.poll() is None:
            try:
                self.send(op="quit")
                self.p.wait(timeout=120)
            except (OSError, subprocess.TimeoutExpired):
                self.kill()


def measure_fault_restart(memory_dir: str | None = None, scene: str = "demo", env: dict[str, str] | None = None,
                          timeout: float = 300.0, cwd: str | None = None) -> dict:
    """SIGKILL the robot mid-task and restart it on the same memory; returns what survived and how long
    the restart took to be ready (wall seconds from process start to the first processed camera frame).

    ``memory_dir=None`` uses `nacbot run`'s default (the XDG state dir of ``env``)."""
    run_args = ["--scene", scene] + (["--memory-dir", memory_dir] if memory_dir else [])
    env = dict(os.environ if env is None else env)
    env.setdefault("HF_HUB_OFFLINE", "1")
    env.setdefault("TRANSFORMERS_OFFLINE", "1")
    a = _Child(run_args, env, cwd)
    try:
        built = a.expect("built", timeout)
        ready = a.expect("ready", timeout)
        a.send(op="ask", text=CHAT)
        chat = a.expect("reply", timeout)
        a.send(op="start", text=TASK)
        started = a.expect("started", timeout)
        t_kill = time.monotonic()
        rc = a.kill()
    except BaseException:
        a.quit() if a.p.poll() is None else None
        raise
    b = _Child(run_args, env, cwd)
    try:
        built2 = b.expect("built", timeout)
        ready2 = b.expect("ready", timeout)
        b.send(op="ask", text="what were you doing?")
        doing = b.expect("reply", timeout)
    finally:
        b.quit()
    before, after = set(started["objects"]), set(built2["objects"])
    return {
        "memory_dir": built["memory_dir"], "killed_rc": rc, "killed_state": started.get("state"),
        "task_running_at_kill": bool(started["ok"]), "objects_before": len(before), "objects_after": len(after),
        "objects_kept": len(before & after), "conversation_kept": CHAT in (built2["conversation"] or []),
        "chat_reply": chat["text"], "task_interrupted": TASK in (built2["interrupted"] or []),
        "interrupted_reply": doing["text"], "ready_s": round(ready["_t"], 2),
        "ready_after_restart_s": round(ready2["_t"], 2), "built_after_restart_s": built2["built_s"],
        "restart_after_kill_s": round(time.monotonic() - t_kill, 2), "first_start_objects": len(built["objects"]),
    }


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["child"]:
        return child_main(argv[1:])
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--memory-dir", default=None, help="default: nacbot run's (the XDG state dir)")
    p.add_argument("--scene", default="demo")
    a = p.parse_args(argv)
    print(json.dumps(measure_fault_restart(a.memory_dir, a.scene)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
