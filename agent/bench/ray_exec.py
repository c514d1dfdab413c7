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
CODE_SUFFIXES = (".py", ".yaml", ".json", ".safetensors", ".txt")
PINNED = ("numpy", "scipy", "sapien", "torch", "numba")                # versions that can change an outcome


class RayBenchError(RuntimeError):
    """The cluster cannot run this bench (Ray missing, unreachable, or a worker with other code)."""


@dataclass
class RayOptions:
    """How `nacbot bench --ray` uses the cluster."""
    address: str = "auto"          # "auto": start a local cluster on 127.0.0.1; else host:port of a running one
    workers: int = 0               # actors, 1 CPU each; 0 = one per CPU the cluster has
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
        ray.init(address="local", num_cpus=n, include_dashboard=False, _temp_dir=os.path.abspath(tmp),
                 _node_ip_address="127.0.0.1", object_store_memory=opts.object_store_mb * 2 ** 20, **kw)
        return ray, n, True
    try:
        ray.init(address=opts.address, **kw)
    except Exception as e:  # ConnectionError, or Ray's own error types
        raise RayBenchError(f"cannot join the Ray cluster at {opts.address}: {type(e).__name__}: {e}") from None
    n = opts.workers or (jobs if jobs > 1 else int(ray.cluster_resources().get("CPU", 1)))
    return ray, max(1, n), False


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


def run_on_ray(work: list[tuple[dict, dict]], opts: RayOptions, jobs: int,
               record: Callable[[dict, str], None], log: Callable[[str], None]) -> dict:
    """Run every item of ``work`` on the cluster; ``record(result, busy)`` is called once per episode on
    this thread. Returns run statistics for report.json's summary.run."""
    ray, n, started = connect(opts, jobs)
    from ray.exceptions import RayActorError, RayTaskError, WorkerCrashedError
    try:
        mine = code_fingerprint()
        actor_cls = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(EpisodeWorker)
        pending = _order(work)
        attempts: dict[str, int] = {}
        slots: dict[int, dict] = {}         # slot -> {"actor", "pid", "warm": scenes, "busy": ref | None}
        inflight: dict[Any, tuple[str, int, Any, float]] = {}   # ref -> (kind, slot, item, t sent)
        stats = {"deaths": 0, "reruns": 0, "overhead_s": []}
        next_slot = [0]

        def spawn() -> None:
            s = next_slot[0]
            next_slot[0] += 1
            a = actor_cls.remote()
            slots[s] = {"actor": a, "pid": None, "warm": set(), "busy": None}
            inflight[a.hello.remote()] = ("hello", s, None, time.monotonic())

        def busy() -> str:
            k = sum(1 for s in slots.values() if s["busy"] is not None)
            return f"busy {k}/{len(slots)} workers"

        def dispatch() -> None:
            for s, st in slots.items():
                if not pending:
                    return
                if st["pid"] is None or st["busy"] is not None:
                    continue
                item = _take(pending, st["warm"])
                ref = st["actor"].run.remote(item)
                st["busy"] = ref
                st["warm"].add(item[0]["scene"])
                inflight[ref] = ("run", s, item, time.monotonic())
                log(f"episode {item[0]['id']} started on worker pid {st['pid']} ({busy()})")

        for _ in range(min(n, max(1, len(pending)))):
            spawn()
        log(f"ray: {len(slots)} workers on {'a local cluster' if started else opts.address}")
        while inflight:
            ready, _ = ray.wait(list(inflight), num_returns=1)
            ref = ready[0]
            kind, s, item, t_sent = inflight.pop(ref)
            st = slots[s]
            try:
                out = ray.get(ref)
            except (RayActorError, WorkerCrashedError) as e:
                why = type(e).__name__
                del slots[s]
                stats["deaths"] += 1
                if kind == "run":
                    ep = item[0]
                    attempts[ep["id"]] = attempts.get(ep["id"], 0) + 1
                    if attempts[ep["id"]] < opts.max_attempts:
                        stats["reruns"] += 1
                        pending.appendleft(item)  # next free worker takes it: rerun elsewhere
                        log(f"worker pid {st['pid']} died during episode {ep['id']} ({why}); rerunning it")
                    else:
                        record(_died(ep, attempts[ep["id"]], why), busy())
                else:
                    log(f"a worker died while starting ({why})")
                if stats["deaths"] > opts.max_attempts * max(n, len(work)):
                    raise RayBenchError(f"workers keep dying ({stats['deaths']} deaths); last: {e}") from None
                if pending:
                    spawn()
                dispatch()
                continue
            except RayTaskError as e:  # _worker raised (run_episode catches episode errors itself)
                if kind == "hello":
                    raise RayBenchError(f"a worker cannot start: {e}") from None
                st["busy"] = None
                ep = item[0]
                record({"id": ep["id"], "level": ep["level"], "scene": ep["scene"], "success": False,
                        "goal": ep.get("goal"), "error": f"worker error: {str(e).splitlines()[-1][:300]}"}, busy())
                dispatch()
                continue
            if kind == "hello":
                if out["fingerprint"] != mine:
                    raise RayBenchError(
                        f"the worker on {out['host']} (pid {out['pid']}) runs other nacbot code or libraries "
                        f"(fingerprint {out['fingerprint']}, driver {mine}): install the same commit with the "
                        "same two commands on every node (docs/RAY.md)")
                st["pid"] = out["pid"]
            else:
                st["busy"] = None
                stats["overhead_s"].append(max(0.0, time.monotonic() - t_sent - out["worker_wall_s"]))
                record(out["result"], busy())
            dispatch()
        ov = stats["overhead_s"]
        return {"executor": "ray", "address": "auto" if started else opts.address, "workers": n,
                "worker_deaths": stats["deaths"], "reruns": stats["reruns"],
                "ray_overhead_s_per_episode": round(sum(ov) / len(ov), 3) if ov else None}
    finally:
        try:
            ray.shutdown()  # the driver's actors go with it; a cluster we started stops
        except Exception as e:  # never hide the run's own error behind a shutdown one
            print(f"nacbot bench: ray.shutdown failed: {e}", file=sys.stderr)
