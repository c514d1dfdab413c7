"""QA benchmark: recall@3, answer accuracy, "I don't know" accuracy, latency at 10k passages, flat vs HNSW."""
from __future__ import annotations

import json
import os
import random
import statistics
import time
from dataclasses import replace
from pathlib import Path

import faiss
import numpy as np

from rag.answer import Answerer
from rag.config import RagConfig
from rag.store import RagStore

DEFAULT_QA = Path(__file__).resolve().parents[1] / "tests" / "data" / "qa.jsonl"
LEVEL = {"docs": "chat", "observations": "locate", "tasks": "chat", "idk": "chat"}


def load_qa(path: str | Path | None = None) -> tuple[list[dict], list[dict]]:
    """(log events, questions) of a qa JSONL file; bad lines raise ValueError naming the line."""
    path = Path(path or DEFAULT_QA)
    if not path.exists():
        raise FileNotFoundError(f"qa set {path} not found (pass path=...)")
    logs, qs = [], []
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        try:
            d = json.loads(line)
        except ValueError as e:
            raise ValueError(f"{path}:{n}: not JSON ({e})") from e
        if "log" in d:
            if d["log"] not in ("observation", "task", "conversation"):
                raise ValueError(f"{path}:{n}: unknown log kind {d['log']!r}; choices: observation, task, conversation")
            logs.append(d)
        elif isinstance(d.get("q"), str):
            qs.append(d)
        else:
            raise ValueError(f"{path}:{n}: a line needs 'log' or 'q'")
    return logs, qs


def replay_logs(answerer: Answerer, logs: list[dict]) -> None:
    """Feed a qa set's observation/task/conversation events into the answerer, as the LLMNode would live."""
    for e in logs:
        if e["log"] == "observation":
            answerer.log_observation(e["obj"], e["t"])
        elif e["log"] == "task":
            answerer.log_task(e["status"], e["t"])
        else:
            answerer.log_conversation(e["user"], e["reply"], e["t"])


def judge(item: dict, reply: dict) -> tuple[bool, bool]:
    """(retrieved: an expected source among the cited top 3, correct: keywords present / I-don't-know as expected)."""
    if not item.get("answerable", True):
        ok = (not reply["known"]) and reply["text"].lower().startswith("i don't know")
        return ok, ok
    want = {(s["collection"], s["doc"]) for s in item.get("sources", [])}
    got = [(s["collection"], s["doc"]) for s in reply["sources"][:3]]
    retrieved = bool(want & set(got)) if want else True
    text = reply["text"].lower()
    correct = reply["known"] and all(k.lower() in text for k in item.get("keywords", []))
    return retrieved, correct


def score_qa(answerer: Answerer, questions: list[dict]) -> tuple[dict, list[dict]]:
    """Summary and per-question episodes of a qa set against one answerer."""
    eps = []
    for i, item in enumerate(questions):
        t0 = time.perf_counter()
        reply = answerer.answer(item["q"], now=item.get("now"))
        ms = (time.perf_counter() - t0) * 1000
        retrieved, correct = judge(item, reply)
        kind = item.get("kind", "docs" if item.get("answerable", True) else "idk")
        eps.append({"id": item.get("id", f"qa-{i:03d}"), "level": LEVEL.get(kind, "chat"), "kind": kind, "scene": "qa",
                    "success": correct, "recall_at_3": retrieved, "question": item["q"], "answer": reply["text"],
                    "known": reply["known"], "sources": reply["sources"], "answer_ms": round(ms, 1)})
    ans = [e for e in eps if e["kind"] != "idk"]
    idk = [e for e in eps if e["kind"] == "idk"]
    mean = lambda xs: round(sum(xs) / len(xs), 4) if xs else None  # noqa: E731
    by_kind = {k: {"n": len(v), "answer_accuracy": mean([e["success"] for e in v]),
                   "recall_at_3": mean([e["recall_at_3"] for e in v])}
               for k in sorted({e["kind"] for e in eps}) for v in [[e for e in eps if e["kind"] == k]]}
    summary = {"n_questions": len(eps), "recall_at_3": mean([e["recall_at_3"] for e in ans]),
               "answer_accuracy": mean([e["success"] for e in ans]), "idk_accuracy": mean([e["success"] for e in idk]),
               "false_idk_rate": mean([not e["known"] for e in ans]),
               "answer_ms_p50": round(statistics.median(e["answer_ms"] for e in eps), 1) if eps else None,
               "by_kind": by_kind}
    return summary, eps


def _filler(n: int, seed: int = 0) -> list[tuple[str, str, dict]]:
    """n varied log passages (collection, text, meta) to grow a store to benchmark size."""
    rng = random.Random(seed)
    cats = "chair table sofa bed desk lamp plant box cup mug book bottle shelf door window cabinet tv rug bin bag".split()
    cols = "red blue green white black grey wooden metal yellow brown".split()
    rooms = ["kitchen", "living room", "bedroom", "office", "hallway", "bathroom", "dining room"]
    out = []
    for i in range(n):
        c, a, r, t = rng.choice(cats), rng.choice(cols), rng.choice(rooms), rng.uniform(0, 86400)
        k = i % 3
        if k == 0:
            out.append(("observations", f"At t={t:.0f} s I saw a {a} {c} ({c}_{i}) near the {rng.choice(cats)} in the {r} "
                        f"at map position ({rng.uniform(-8, 8):.2f}, {rng.uniform(-8, 8):.2f}, {rng.uniform(0, 1.5):.2f}) m, "
                        f"confidence {rng.uniform(0.5, 1):.2f}.", {"t": t}))
        elif k == 1:
            st = rng.choice(["succeeded", "failed", "canceled"])
            out.append(("tasks", f"At t={t:.0f} s task {i} (go to the {c} ({c}_{i})) {st}, ending near map position "
                        f"({rng.uniform(-8, 8):.2f}, {rng.uniform(-8, 8):.2f}). The request was \"go to the {a} {c} in "
                        f"the {r}\".", {"t": t}))
        else:
            out.append(("conversation", f"At t={t:.0f} s you said: \"is the {a} {c} still in the {r}?\" and I replied: "
                        f"\"I last saw the {c} near the {rng.choice(cats)} in the {r}.\"", {"t": t}))
    return out


def build_store(n_passages: int, store_dir: str | None, cfg: RagConfig | None = None) -> RagStore:
    """A store with the docs plus filler logs up to n_passages (persisted in store_dir, so reruns are fast)."""
    cfg = replace(cfg or RagConfig(), store_dir=store_dir, snapshot_every=10**9)
    store = RagStore(cfg)
    need = n_passages - store.count()
    if need > 0:
        fill = _filler(need, seed=store.count())
        for col in ("observations", "tasks", "conversation"):
            part = [f for f in fill if f[0] == col]
            for j in range(0, len(part), 512):
                chunk = part[j:j + 512]
                store.add_many(col, [t for _, t, _ in chunk], [m for _, _, m in chunk])
        store.snapshot()
    return store


def query_latency(store: RagStore, queries: list[str], repeats: int = 2) -> dict:
    """p50/p95 ms of search() including the query embedding."""
    for q in queries[:5]:
        store.search(q, 3)
    ts = []
    for _ in range(repeats):
        for q in queries:
            t0 = time.perf_counter()
            store.search(q, 3)
            ts.append((time.perf_counter() - t0) * 1000)
    import torch
    return {"p50": round(float(np.percentile(ts, 50)), 2), "p95": round(float(np.percentile(ts, 95)), 2),
            "n": len(ts), "passages": store.count(), "torch_threads": torch.get_num_threads()}


def _grow(base: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """n unit vectors: the real ones, then random mixes of two real vectors (distinct points, realistic spread)."""
    if n <= len(base):
        return np.ascontiguousarray(base[:n])
    k = n - len(base)
    i, j = rng.integers(0, len(base), k), rng.integers(0, len(base), k)
    a = rng.uniform(0.3, 1.0, (k, 1)).astype(np.float32)
    extra = a * base[i] + (1 - a) * base[j] + rng.normal(0, 0.02, (k, base.shape[1])).astype(np.float32)
    extra /= np.linalg.norm(extra, axis=1, keepdims=True)
    return np.ascontiguousarray(np.concatenate([base, extra]), dtype=np.float32)


def index_timing(base: np.ndarray, sizes=(10_000, 50_000, 100_000), n_queries: int = 100, m: int = 32,
                 ef_construction: int = 80, ef_search: int = 64, efs=(32, 64, 128), seed: int = 0) -> list[dict]:
    """Flat vs HNSW single-query search time and HNSW recall@3 (vs exact) at several sizes and efSearch values."""
    rng = np.random.default_rng(seed)
    rows = []
    for n in sizes:
        x = _grow(base, n, rng)
        qs = x[rng.choice(n, n_queries, replace=False)] + rng.normal(0, 0.03, (n_queries, x.shape[1])).astype(np.float32)
        qs = np.ascontiguousarray(qs / np.linalg.norm(qs, axis=1, keepdims=True), dtype=np.float32)
        flat = faiss.IndexFlatIP(x.shape[1])
        flat.add(x)
        t0 = time.perf_counter()
        hnsw = faiss.IndexHNSWFlat(x.shape[1], m, faiss.METRIC_INNER_PRODUCT)
        hnsw.hnsw.efConstruction = ef_construction
        hnsw.add(x)
        build_s = time.perf_counter() - t0
        ft, exact = [], []
        for q in qs:
            t0 = time.perf_counter()
            _, fi = flat.search(q.reshape(1, -1), 3)
            ft.append(time.perf_counter() - t0)
            exact.append(set(fi[0]))
        row = {"n": n, "flat_ms": round(1000 * statistics.median(ft), 3), "hnsw_build_s": round(build_s, 2), "by_ef": {}}
        for ef in sorted(set(efs) | {ef_search}):
            hnsw.hnsw.efSearch = ef
            ht, hits = [], 0
            for q, ex in zip(qs, exact):
                t0 = time.perf_counter()
                _, hi = hnsw.search(q.reshape(1, -1), 3)
                ht.append(time.perf_counter() - t0)
                hits += len(ex & set(hi[0]))
            row["by_ef"][ef] = {"ms": round(1000 * statistics.median(ht), 3), "recall_at_3": round(hits / (3 * n_queries), 4)}
        row["hnsw_ms"] = row["by_ef"][ef_search]["ms"]
        row["hnsw_recall_at_3"] = row["by_ef"][ef_search]["recall_at_3"]
        rows.append(row)
    return rows


def run_qa_bench(path: str | Path | None = None, **kw) -> dict:
    """The qa suite's summary (recall_at_3, answer_accuracy, idk_accuracy, latency_ms, index_timing, ...)."""
    return run_qa_report(path, **kw)["summary"]


def run_qa_report(path: str | Path | None = None, n_passages: int = 10_000, store_dir: str | None = None,
                  index_sizes=(10_000, 50_000, 100_000), cfg: RagConfig | None = None) -> dict:
    """Score the qa set and time retrieval; returns the report.json shape {"suite","episodes","summary"}."""
    cfg = cfg or RagConfig()
    logs, qs = load_qa(path)
    store = RagStore(replace(cfg, store_dir=None))
    answerer = Answerer(store)
    answerer.warm()
    replay_logs(answerer, logs)
    summary, eps = score_qa(answerer, qs)
    store.close()
    bench_dir = store_dir or os.path.join(os.path.expanduser("~"), ".cache", "nacbot", f"rag_bench_{n_passages}")
    big = build_store(n_passages, bench_dir, cfg)
    queries = [q["q"] for q in qs]
    summary["latency_ms"] = query_latency(big, queries)
    import torch
    threads = torch.get_num_threads()
    if threads != 1:  # single-thread embedding is far steadier on a busy CPU; measure it too
        torch.set_num_threads(1)
        summary["latency_ms_1_thread"] = query_latency(big, queries)
        torch.set_num_threads(threads)
    big_ans = Answerer(big)
    big_ans.warm()  # as the LLMNode does at start
    t = []
    for q in queries[:30]:
        t0 = time.perf_counter()
        big_ans.answer(q)
        t.append((time.perf_counter() - t0) * 1000)
    summary["answer_latency_ms_at_size"] = {"p50": round(float(np.percentile(t, 50)), 1),
                                            "p95": round(float(np.percentile(t, 95)), 1)}
    base = np.concatenate([big._cols[c].vectors for c in ("docs", "observations", "tasks", "conversation")])
    big.close()
    summary["index_timing"] = index_timing(base, index_sizes, m=cfg.hnsw_m, ef_construction=cfg.hnsw_ef_construction,
                                           ef_search=cfg.hnsw_ef_search) if index_sizes else []
    summary["approx_index_threshold"] = cfg.approx_index_threshold
    return {"suite": "qa", "episodes": eps, "summary": summary}


def report_md(report: dict) -> str:
    """A short markdown rendering of a qa report for report.md."""
    s = report["summary"]
    lines = ["# QA benchmark", "", f"- questions: {s['n_questions']}", f"- recall@3: {s['recall_at_3']}",
             f"- answer accuracy: {s['answer_accuracy']}", f"- I-don't-know accuracy: {s['idk_accuracy']}",
             f"- query latency at {s.get('latency_ms', {}).get('passages')} passages: {s.get('latency_ms')}", "",
             "| n | flat ms | HNSW ms | HNSW recall@3 | HNSW build s |", "|---|---|---|---|---|"]
    lines += [f"| {r['n']} | {r['flat_ms']} | {r['hnsw_ms']} | {r['hnsw_recall_at_3']} | {r['hnsw_build_s']} |"
              for r in s.get("index_timing", [])]
    fails = [e for e in report["episodes"] if not e["success"]]
    if fails:
        lines += ["", "## Failures", ""] + [f"- `{e['question']}` -> {e['answer'][:160]}" for e in fails]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    rep = run_qa_report()
    print(json.dumps(rep["summary"], indent=1))
