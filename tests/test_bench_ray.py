"""`nacbot bench --ray` (issue P) on a two-CPU Ray cluster started here: with a worker killed mid-episode the
report still equals the `--jobs 1` report episode by episode (every episode recorded once), and a killed
driver's run continues with `--resume`. Episodes: two easy ones on the demo scene, describe, a question (a cold
worker costs ~30 CPU-s, mostly imports and the first render, so the tests start as few as they can)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
from collections import deque

import pytest

from agent.bench.ray_exec import RayOptions, _take, code_fingerprint

NACBOT = [sys.executable, "-m", "agent.cli", "bench", "--lang", "backend=rules"]
TIMING = {"wall_time", "setup_wall_s", "cpu_s", "latency_ms", "bus_profile"}  # wall-clock fields differ run to run


def _strip(x):
    if isinstance(x, dict):
        return {k: _strip(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [_strip(v) for v in x]
    return x


def _episodes(out) -> dict[str, dict]:
    return {e["id"]: _strip(e) for e in json.loads((out / "report.json").read_text())["episodes"]}


def _stream_ids(out) -> list[str]:
    return [json.loads(x)["id"] for x in (out / "episodes.jsonl").read_text().splitlines() if x.strip()]


@pytest.fixture(scope="module")
def episodes_file(tmp_path_factory):
    from agent.bench.suites import _nav_episodes, smoke_suite
    # two easy nav episodes first (longest time limit): the resume test kills the driver while the second runs
    eps = _nav_episodes("demo", "easy", 2, 0, "ray") + [e for e in smoke_suite(0) if e.level in ("describe", "chat")]
    p = tmp_path_factory.mktemp("eps") / "eps.jsonl"
    p.write_text("".join(json.dumps(e.to_json()) + "\n" for e in eps))
    return p


@pytest.fixture(scope="module")
def reference(episodes_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    r = subprocess.run(NACBOT + ["--episodes", str(episodes_file), "--out", str(out), "--jobs", "1"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    return _episodes(out)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A two-CPU local Ray cluster, dashboard off, its files under this test's tmp dir. (Ray 2.60 advertises the
    node's own IP even when asked for 127.0.0.1; the cluster is token-authenticated, Ray's default here.)"""
    ray = pytest.importorskip("ray")
    ray.init(address="local", num_cpus=2, include_dashboard=False,
             _temp_dir=str(tmp_path_factory.mktemp("ray")), object_store_memory=128 * 2 ** 20,
             log_to_driver=False, logging_level="warning")
    try:
        yield ray.get_runtime_context().gcs_address   # ray.init returns once the cluster is up
    finally:
        ray.shutdown()


class Driver:
    """A `nacbot bench` process whose stderr lines are read as they come (its events are the readiness signal)."""

    def __init__(self, args: list[str], out):
        self.out = out
        self._stdout = open(out / "stdout.txt", "w")
        self.proc = subprocess.Popen(NACBOT + args + ["--out", str(out)], stdout=self._stdout,
                                     stderr=subprocess.PIPE, text=True)
        self._guard = threading.Timer(900, self.proc.kill)  # a safety net against a hung run, not a timing
        self._guard.start()
        self.lines: list[str] = []

    def until(self, pred) -> str:
        """Read stderr up to the first line for which pred holds (or EOF: then fail)."""
        for line in self.proc.stderr:
            self.lines.append(line)
            if pred(line):
                return line
        raise AssertionError("driver ended before the awaited line:\n" + "".join(self.lines)[-3000:])

    def finish(self) -> int:
        self.lines += list(self.proc.stderr)
        rc = self.proc.wait()
        self._guard.cancel()
        self._stdout.close()
        return rc


def test_options_and_scheduling_are_checked():
    with pytest.raises(ValueError, match="auto or host:port"):
        RayOptions(address="cluster")
    with pytest.raises(ValueError, match="max_attempts"):
        RayOptions(max_attempts=0)
    assert code_fingerprint() == code_fingerprint() and len(code_fingerprint()) == 16
    a = ({"id": "a", "scene": "office", "time_limit": 240.0}, {})
    b = ({"id": "b", "scene": "lab", "time_limit": 240.0}, {})
    c = ({"id": "c", "scene": "lab", "time_limit": 150.0}, {})
    q = deque([a, b, c])
    assert _take(q, {"lab"})[0]["id"] == "b"      # a warm scene among the longest episodes first
    assert _take(q, {"lab"})[0]["id"] == "a"      # never a shorter one before a longer one
    assert _take(q, set())[0]["id"] == "c"


def test_bad_ray_address_or_component_suite_exits_2(episodes_file, tmp_path):
    r = subprocess.run(NACBOT + ["--episodes", str(episodes_file), "--out", str(tmp_path), "--ray", "nowhere"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "auto or host:port" in r.stderr
    r = subprocess.run(NACBOT + ["--suite", "planner", "--out", str(tmp_path), "--ray", "auto"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "component suite" in r.stderr   # refused, not silently run here


@pytest.mark.slow
def test_ray_run_equals_jobs1_run_with_a_worker_killed_mid_episode(cluster, episodes_file, reference, tmp_path):
    """Two workers; the first to start an episode is killed by its pid: the episode is rerun on another
    worker, every episode is recorded once, and the report equals the --jobs 1 report episode by episode."""
    d = Driver(["--episodes", str(episodes_file), "--ray", cluster, "--jobs", "2"], tmp_path)
    line = d.until(lambda x: " started on worker pid " in x)
    ep, pid = line.split()[1], int(line.split(" started on worker pid ")[1].split()[0])
    os.kill(pid, signal.SIGKILL)           # the worker process running `ep`
    assert d.finish() == 0, "".join(d.lines)[-3000:]
    assert any(f"worker pid {pid} died during episode {ep}" in x for x in d.lines)
    ids = _stream_ids(tmp_path)
    assert sorted(ids) == sorted(reference) and len(ids) == len(set(ids))   # every episode once
    assert _episodes(tmp_path) == reference                                 # where it ran changes nothing
    run = json.loads((tmp_path / "report.json").read_text())["summary"]["run"]
    assert run["executor"] == "ray" and run["workers"] == 2
    assert run["worker_deaths"] == 1 and run["reruns"] == 1
    assert run["cpu_s_per_episode"] > 0 and run["ray_overhead_s_per_episode"] >= 0
    assert any("SR so far" in x and "busy" in x and "workers" in x for x in d.lines)   # progress shows the pool
    md = (tmp_path / "report.md").read_text()
    assert "CPU-s per episode" in md and "speed-up over one worker" in md and "Ray overhead per episode" in md


@pytest.mark.slow
def test_driver_killed_then_resume_completes(cluster, episodes_file, reference, tmp_path):
    d = Driver(["--episodes", str(episodes_file), "--ray", cluster, "--jobs", "1"], tmp_path)
    d.until(lambda x: f" 1/{len(reference)} " in x and "SR so far" in x)   # one in episodes.jsonl, one running
    d.proc.send_signal(signal.SIGKILL)
    d.finish()
    kept = _stream_ids(tmp_path)
    assert 1 <= len(kept) < len(reference)
    r = Driver(["--episodes", str(episodes_file), "--ray", cluster, "--jobs", "1", "--resume"], tmp_path)
    assert r.finish() == 0, "".join(r.lines)[-3000:]
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["summary"]["run"]["resumed"] == len(kept)
    ids = _stream_ids(tmp_path)
    assert sorted(ids) == sorted(reference) and len(ids) == len(set(ids))
    assert _episodes(tmp_path) == reference
