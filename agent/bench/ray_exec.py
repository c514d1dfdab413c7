"""`nacbot bench --ray`: episodes on a Ray cluster, as the local `--jobs` workers run them.

One actor per worker (1 CPU each) runs `agent.bench._worker` — the very function a local pool worker runs —
so it keeps one SAPIEN world per scene warm and resets the same state per episode. The driver alone records
results (through the caller's `record`, which appends to episodes.jsonl), reruns an episode whose worker
died on a fresh worker, and records every episode exactly once.
"""
from __future__ import annotations

import hashlib
import importlib.metadata
import importlib.util
import os
import socket
import sys
import tempfile
import time
from collections import deque
from dataclasses import dataclass
from typing import Any, Callable

CODE_PACKAGES = ("agent", "sim", "ten", "vlmnode", "rag", "nacgui")   # what every worker must run identically
CODE_SUFFIXES = (".py", ".yaml", ".json", ".safetensors", ".txt", ".md")  # .md: the RAG corpus rag/kb
PINNED = ("numpy", "scipy", "sapien", "torch", "numba")                # versions that can change an outcome
WAIT_LOG_S = 60.0  # s without any result or worker start before the driver says what it is waiting for


class RayBenchError(RuntimeError):
    """The cluster cannot run this bench (Ray missing, unreachable, or a worker with other code)."""


@dataclass
class RayOptions:
    """How `nacbot bench --ray` uses the cluster."""
    address: str = "auto"          # "auto": start a local cluster for the run; else host:port of a running one
    workers: int = 0               # actors, 1 CPU each; 0 = --jobs
    max_attempts: int = 3          # runs of one episode whose worker died before it is recorded as failed
    temp_dir: str | None = None    # auto only: Ray's session and log dir (None = a new dir under the temp dir)
    object_store_mb: int = 128     # MiB, auto only: results are small JSON, the default (30 % of RAM) is waste

    def __post_init__(self) -> None:
        if not isinstance(self.address, str) or not self.address.strip():
            raise ValueError("RayOptions.address must be 'auto' or host:port")
        if self.address != "auto" and ":" not in self.address and not self.address.startswith("ray://"):
            raise ValueError(f"--ray wants auto or host:port (or ray://host:port), got {self.address!r}")
        if not isinstance(self.workers, int) or self.workers < 0:
            raise ValueError(f"RayOptions.workers must be an int >= 0, got {self.workers!r}")
        if not isinstance(self.max_attempts, int) or self.max_attempts < 1:
            raise ValueError(f"RayOptions.max_attempts must be an int >= 1, got {self.max_attempts!r}")
        if not isinstance(self.object_store_mb, int) or self.object_store_mb < 64:
            raise ValueError(f"RayOptions.object_store_mb must be an int >= 64 (MiB), got {self.object_store_mb!r}")


def code_fingerprint() -> str:
    """A hash of nacbot's source, scenes and weights plus pinned library versions: equal on two machines
    means an episode runs the same code on both (an outcome must not depend on where it ran)."""
    h = hashlib.sha256()
    for pkg in CODE_PACKAGES:
        spec = importlib.util.find_spec(pkg)
        if spec is None or not spec.submodule_search_locations:
            h.update(f"{pkg}:missing".encode())
            continue
        root = list(spec.submodule_search_locations)[0]
        for d, dirs, files in os.walk(root):
            dirs[:] = sorted(x for x in dirs if x != "__pycache__")
            for fn in sorted(files):
                if fn.endswith(CODE_SUFFIXES):
                    p = os.path.join(d, fn)
                    h.update(os.path.relpath(p, os.path.dirname(root)).encode())
                    with open(p, "rb") as f:
                        h.update(hashlib.sha256(f.read()).digest())
    for dist in PINNED:
        try:
            h.update(f"{dist}=={importlib.metadata.version(dist)}".encode())
        except importlib.metadata.PackageNotFoundError:
            h.update(f"{dist}:missing".encode())
    return h.hexdigest()[:16]


class EpisodeWorker:
    """A Ray actor: runs episodes one at a time in a long-lived process (worlds per scene stay warm)."""

    def __init__(self) -> None:
        self.fingerprint = code_fingerprint()

    def hello(self) -> dict:
        return {"pid": os.getpid(), "host": socket.gethostname(), "fingerprint": self.fingerprint}

    def run(self, item: tuple[dict, dict]) -> dict:
        from agent.bench import _worker
        t0 = time.monotonic()
        r = _worker(item)
        return {"result": r, "pid": os.getpid(), "worker_wall_s": time.monotonic() - t0}


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise RayBenchError("--ray needs Ray: pip install 'nacbot[ray]' (on the driver and every worker)") from None
    return ray


def connect(opts: RayOptions, jobs: int) -> tuple[Any, int, bool]:
    """ray.init for `opts`; returns (ray, workers to start, whether we started the cluster)."""
    ray = _import_ray()
    kw: dict = {"log_to_driver": False, "logging_level": "warning", "namespace": "nacbot-bench"}
    if opts.address == "auto":
        n = opts.workers or max(1, jobs)
        tmp = opts.temp_dir or tempfile.mkdtemp(prefix="nbray-")
        opts.temp_dir = tmp
        # Ray advertises the node's reachable IP even when given 127.0.0.1 (it maps localhost away) and
        # guards a local cluster with its token authentication (on by default for local clusters since 2.59)
        ray.init(address="local", num_cpus=n, include_dashboard=False, _temp_dir=os.path.abspath(tmp),
                 object_store_memory=opts.object_store_mb * 2 ** 20, **kw)
        return ray, n, True
    try:
        ray.init(address=opts.address, **kw)
    except Exception as e:  # ConnectionError, or Ray's own error types
        raise RayBenchError(f"cannot join the Ray cluster at {opts.address}: {type(e).__name__}: {e}") from None
    return ray, max(1, opts.workers or jobs), False


def _order(work: list[tuple[dict, dict]]) -> deque:
    """Longest first (by time limit), as the local pool: no long episode is left alone at the end."""
    return deque(sorted(work, key=lambda w: -float(w[0].get("time_limit") or 0.0)))


def _take(pending: deque, warm: set[str]) -> tuple[dict, dict]:
    """The next episode for a worker: among those with the longest time limit, one whose scene it has warm."""
    head_limit = float(pending[0][0].get("time_limit") or 0.0)
    for i, w in enumerate(pending):
        if float(w[0].get("time_limit") or 0.0) != head_limit:
            break
        if w[0]["scene"] in warm:
            del pending[i]
            return w
    return pending.popleft()


def _died(ep: dict, attempts: int, why: str) -> dict:
    """The record of an episode whose worker died on every attempt (scored as a failure, like any error)."""
    return {"id": ep["id"], "level": ep["level"], "scene": ep["scene"], "success": False, "goal": ep.get("goal"),
            "error": f"worker died {attempts} times running this episode (last: {why})", "reason": "worker died"}


class _Pool:
    """The driver's view of its workers: who is up, who runs what, and what is still queued."""

    def __init__(self, ray: Any, work: list[tuple[dict, dict]], opts: RayOptions, n: int,
                 record: Callable[[dict, str], None], log: Callable[[str], None]):
        self.ray, self.opts, self.n, self.record, self.log = ray, opts, n, record, log
        self.actor_cls = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(EpisodeWorker)
        self.mine = code_fingerprint()
        self.pending = _order(work)
        self.n_work = len(work)
        self.attempts: dict[str, int] = {}
        self.slots: dict[int, dict] = {}  # slot -> {"actor", "pid", "warm": scenes, "busy": bool}
        self.inflight: dict[Any, tuple[str, int, Any, float]] = {}  # ref -> (kind, slot, item, t sent)
        self.deaths = self.reruns = 0
        self.overhead_s: list[float] = []
        self.up_s: list[float] = []
        self._next = 0
        self._warned = False

    def spawn(self) -> None:
        a = self.actor_cls.remote()
        self.slots[self._next] = {"actor": a, "pid": None, "warm": set(), "busy": False}
        self.inflight[a.hello.remote()] = ("hello", self._next, None, time.monotonic())
        self._next += 1

    def busy(self) -> str:
        return f"busy {sum(1 for s in self.slots.values() if s['busy'])}/{len(self.slots)} workers"

    def dispatch(self) -> None:
        for s, st in self.slots.items():
            if not self.pending:
                return
            if st["pid"] is None or st["busy"]:
                continue
            item = _take(self.pending, st["warm"])
            st["busy"] = True
            st["warm"].add(item[0]["scene"])
            self.inflight[st["actor"].run.remote(item)] = ("run", s, item, time.monotonic())
            self.log(f"episode {item[0]['id']} started on worker pid {st['pid']} ({self.busy()})")

    def running(self) -> bool:
        return bool(self.pending) or any(v[0] == "run" for v in self.inflight.values())

    def step(self) -> None:
        """Wait for one result (or a worker up, or dead) and act on it."""
        from ray.exceptions import RayActorError, RayTaskError, WorkerCrashedError
        ready, _ = self.ray.wait(list(self.inflight), num_returns=1, timeout=WAIT_LOG_S)
        if not ready:  # e.g. more workers asked for than the cluster has CPUs: say so, keep going
            up = sum(1 for st in self.slots.values() if st["pid"] is not None)
            self.log(f"ray: waiting; {up}/{len(self.slots)} workers up, {len(self.pending)} episodes queued")
            return
        kind, s, item, t_sent = self.inflight.pop(ready[0])
        st = self.slots[s]
        try:
            out = self.ray.get(ready[0])
        except (RayActorError, WorkerCrashedError) as e:
            self._died(kind, s, item, e)
        except RayTaskError as e:  # _worker raised (run_episode catches an episode's own errors)
            if kind == "hello":
                raise RayBenchError(f"a worker cannot start: {e}") from None
            st["busy"] = False
            ep = item[0]
            self.record({"id": ep["id"], "level": ep["level"], "scene": ep["scene"], "success": False,
                         "goal": ep.get("goal"), "error": f"worker error: {str(e).splitlines()[-1][:300]}"},
                        self.busy())
        else:
            if kind == "hello":
                if out["fingerprint"] != self.mine:
                    self._other_code(out)
                st["pid"] = out["pid"]
                self.up_s.append(time.monotonic() - t_sent)
            else:
                st["busy"] = False
                self.overhead_s.append(max(0.0, time.monotonic() - t_sent - out["worker_wall_s"]))
                self.record(out["result"], self.busy())
        self.dispatch()

    def _other_code(self, out: dict) -> None:
        """Another machine with other code or libraries stops the run; on the driver's own machine the files
        were edited during the run (a worker imports them as it starts, as a local --jobs worker does)."""
        where = f"the worker on {out['host']} (pid {out['pid']})"
        if out["host"] != socket.gethostname():
            raise RayBenchError(
                f"{where} runs other nacbot code or libraries (fingerprint {out['fingerprint']}, driver "
                f"{self.mine}): install the same commit with the same commands on every node (docs/RAY.md)")
        if not self._warned:
            self.log(f"ray: warning: nacbot's files changed during the run ({where} sees fingerprint "
                     f"{out['fingerprint']}, the driver saw {self.mine}): were they edited?")
            self._warned = True

    def _died(self, kind: str, s: int, item: Any, e: Exception) -> None:
        """A worker process is gone: requeue its episode first in line (or give up on it), start another."""
        st = self.slots.pop(s)
        self.deaths += 1
        why = type(e).__name__
        if kind == "run":
            ep = item[0]
            k = self.attempts[ep["id"]] = self.attempts.get(ep["id"], 0) + 1
            if k < self.opts.max_attempts:
                self.reruns += 1
                self.pending.appendleft(item)  # the next free worker takes it: rerun elsewhere
                self.log(f"worker pid {st['pid']} died during episode {ep['id']} ({why}); rerunning it")
            else:
                self.record(_died(ep, k, why), self.busy())
        else:
            self.log(f"a worker died while starting ({why})")
        if self.deaths > self.opts.max_attempts * max(self.n, self.n_work):
            raise RayBenchError(f"workers keep dying ({self.deaths} deaths); last: {e}")
        if self.pending:
            self.spawn()


def run_on_ray(work: list[tuple[dict, dict]], opts: RayOptions, jobs: int,
               record: Callable[[dict, str], None], log: Callable[[str], None]) -> dict:
    """Run every item of ``work`` on the cluster; ``record(result, busy)`` is called once per episode on
    this thread. Returns run statistics for report.json's summary.run."""
    t0 = time.monotonic()
    ray, n, started = connect(opts, jobs)
    t_init = time.monotonic() - t0
    try:
        pool = _Pool(ray, work, opts, n, record, log)
        for _ in range(min(n, max(1, len(work)))):
            pool.spawn()
        log(f"ray: {len(pool.slots)} workers on {'a local cluster' if started else opts.address}")
        while pool.running():
            pool.step()
        ov = pool.overhead_s
        return {"executor": "ray", "address": "auto" if started else opts.address, "workers": n,
                "worker_deaths": pool.deaths, "reruns": pool.reruns,
                "ray_overhead_s_per_episode": round(sum(ov) / len(ov), 3) if ov else None,
                "ray_init_s": round(t_init, 2),   # once per run: ray.init (a local cluster starts here)
                "worker_start_s": round(max(pool.up_s), 2) if pool.up_s else None}  # the slowest worker up
    finally:
        try:
            ray.shutdown()  # the driver's actors go with it; a cluster we started stops
        except Exception as e:  # never hide the run's own error behind a shutdown one
            print(f"nacbot bench: ray.shutdown failed: {e}", file=sys.stderr)
        if started:
            log(f"ray: the local cluster's logs are in {opts.temp_dir} (Ray session files; safe to delete)")
