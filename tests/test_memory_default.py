"""Issue K, memory by default: `nacbot run` persists under the XDG state dir; SIGKILL mid-task is
recorded as interrupted on the next start; times in memory are wall-clock."""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest

from agent.cli import build_parser, run_memory_dir

ROOT = str(Path(__file__).resolve().parents[1])


def test_run_memory_defaults_to_the_xdg_state_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    p = build_parser()
    assert run_memory_dir(p.parse_args(["run"])) == str(tmp_path / "state" / "nacbot")
    assert run_memory_dir(p.parse_args(["run", "--memory-dir", str(tmp_path / "m")])) == str(tmp_path / "m")
    assert run_memory_dir(p.parse_args(["run", "--no-memory"])) is None
    with pytest.raises(SystemExit):
        run_memory_dir(p.parse_args(["run", "--no-memory", "--memory-dir", str(tmp_path / "m")]))
    # chat (and the bench) keep their behaviour: nothing persists unless --memory-dir asks
    assert p.parse_args(["chat", "hello"]).memory_dir is None
    # no XDG_STATE_HOME (or a relative one, invalid per the spec): ~/.local/state/nacbot
    monkeypatch.setenv("XDG_STATE_HOME", "relative/dir")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert run_memory_dir(p.parse_args(["run"])) == str(tmp_path / "home" / ".local" / "state" / "nacbot")


def test_wall_clock_stamps_make_just_now_true_across_restarts(tmp_path):
    """Bus time restarts at 0 (and runs on its own clock): with wall-clock stamps an answer after a
    restart gives the wall time since a sighting (seconds here), whatever the new run's bus clock says;
    and the task log keeps a new run's task t1 next to the old run's t1."""
    from rag.answer import Answerer
    from rag.config import RagConfig
    from rag.store import RagStore
    cfg = RagConfig(store_dir=str(tmp_path / "rag"), docs_dir=None, wall_clock=True)
    a = Answerer(RagStore(cfg))
    a.log_observation({"id": "sofa_1", "label": "sofa", "position": [1.0, 2.0, 0.4], "room": "living_room"}, 5.0)
    a.log_task({"state": "succeeded", "goal": {"id": "t1", "target_id": "sofa_1"}}, 6.0)
    a.store.close()
    b = Answerer(RagStore(cfg))  # "restarted" a moment later; its bus clock says 11 hours
    r = b.answer("where is the sofa?", now=40000.0)
    assert "I last saw it" in r["text"] and "hour" not in r["text"], r["text"]  # bus time: "11 hours ago"
    b.log_task({"state": "failed", "goal": {"id": "t1", "target_id": "sofa_1"}, "message": "blocked"}, 40001.0)
    states = sorted(rec["meta"]["state"] for rec in b.store.records("tasks"))
    assert states == ["failed", "succeeded"]
    assert all(rec["meta"]["t"] > 1e9 for rec in b.store.records("tasks"))
    b.store.close()


def _child_env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ, XDG_STATE_HOME=str(tmp_path / "state"), HF_HUB_OFFLINE="1", TRANSFORMERS_OFFLINE="1")
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    return env


def test_sigkill_mid_task_is_recorded_as_interrupted_on_restart(tmp_path):
    """A real `nacbot run`-composed robot (child process, default memory dir), SIGKILLed by pid while it
    turns; the restarted one keeps objects and conversation and knows the task was interrupted."""
    from agent.bench.fault_restart import CHAT, TASK, measure_fault_restart
    r = measure_fault_restart(memory_dir=None, env=_child_env(tmp_path), cwd=ROOT)
    mem = tmp_path / "state" / "nacbot"
    assert r["memory_dir"] == str(mem)
    assert (mem / "objects.json").exists() and (mem / "rag" / "journal.jsonl").exists()
    assert r["killed_rc"] == -9 and r["task_running_at_kill"], r
    assert r["killed_state"] not in (None, "idle", "succeeded", "failed", "canceled"), r  # killed mid-task
    assert r["objects_before"] > 0 and r["objects_kept"] == r["objects_before"], r
    assert r["conversation_kept"], r
    assert r["task_interrupted"], r
    assert "interrupted" in r["interrupted_reply"] and TASK in r["interrupted_reply"], r["interrupted_reply"]
    tasks = [json.loads(line) for line in (mem / "rag" / "journal.jsonl").read_text().splitlines()]
    rec = [t for t in tasks if t["collection"] == "tasks" and t["meta"].get("state") == "interrupted"]
    assert len(rec) == 1 and rec[0]["meta"]["utterance"] == TASK
    assert abs(rec[0]["meta"]["t"] - time.time()) < 3600, "task times are wall-clock"
    convo = [t for t in tasks if t["collection"] == "conversation"]
    assert any(c["meta"]["user"] == CHAT for c in convo)
    # the journal of open tasks was emptied at the restart: a second restart reports nothing interrupted
    assert (mem / "rag" / "task_journal.jsonl").read_text().count('"open"') == 0


def test_no_memory_keeps_nothing(tmp_path):
    from agent.bench.fault_restart import CHAT, _Child
    c = _Child(["--no-memory"], _child_env(tmp_path), ROOT)
    try:
        built = c.expect("built", 300)
        assert built["memory_dir"] is None and built["objects"] == [] and built["conversation"] == []
        c.expect("ready", 300)
        c.send(op="ask", text=CHAT)
        assert c.expect("reply", 300)["text"]
    finally:
        c.quit()
    assert not (tmp_path / "state").exists() or not any((tmp_path / "state").rglob("*"))
