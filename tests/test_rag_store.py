"""RagStore: search, persistence (journal + snapshot), SIGKILL safety, rebuilds on docs/embedder change."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from rag.config import RagConfig
from agent.core.embedder import get_embedder
from rag.ingest import chunk_markdown
from rag.store import JOURNAL, SNAPSHOT, RagStore

ROOT = Path(__file__).resolve().parents[1]


def cfg(tmp_path, **kw) -> RagConfig:
    kw.setdefault("embedder", "hash")
    kw.setdefault("docs_dir", None)
    return RagConfig(store_dir=str(tmp_path / "store"), **kw)


def test_add_search_count_and_errors():
    s = RagStore(RagConfig(embedder="hash", docs_dir=None))
    rid = s.add("observations", "I saw a red box on the kitchen table", {"t": 3}, doc="box_1")
    s.add("tasks", "task 1 went to the sofa and succeeded")
    hits = s.search("red box kitchen", k=2)
    assert hits[0].id == rid and hits[0].collection == "observations" and hits[0].doc == "box_1"
    assert hits[0].meta == {"t": 3} and hits[0].score > hits[1].score
    assert [h.collection for h in s.search("sofa", k=3, collections=["tasks"])] == ["tasks"]
    assert s.count() == 2 and s.count("tasks") == 1 and s.count("docs") == 0
    with pytest.raises(ValueError, match="choices: docs, observations, tasks, conversation"):
        s.add("nope", "x")
    with pytest.raises(ValueError, match="non-empty"):
        s.add("tasks", "   ")
    with pytest.raises(TypeError):
        s.search(None)
    assert s.search("") == []


def test_reopen_restores_everything(tmp_path):
    with RagStore(cfg(tmp_path)) as s:
        ids = [s.add("conversation", f"user said hello number {i}") for i in range(5)]
    s2 = RagStore(cfg(tmp_path))
    assert s2.stats["snapshot_loaded"] and s2.stats["replayed"] == 0
    assert [r["id"] for r in s2.records("conversation")] == ids
    assert s2.search("hello number 3", k=1)[0].id == ids[3]
    assert s2.add("conversation", "after reopen") not in ids  # ids keep increasing


def test_deferred_adds_are_batched_yet_always_searchable(tmp_path):
    s = RagStore(cfg(tmp_path, defer_batch=3))
    a = s.add_deferred("observations", "a red box near the sofa", {"t": 1}, doc="box_1")
    b = s.add_deferred("observations", "a green plant by the window", {"t": 2}, doc="plant_1")
    assert len(s._pending) == 2 and a != b                       # waiting, ids already given out
    assert s.search("red box", k=1)[0].id == a and not s._pending  # a read flushes first
    c = s.add_deferred("observations", "a blue chair at the desk", doc="chair_1")
    t = s.add("tasks", "task 1 went to the chair and succeeded")  # an add flushes first: journal in order
    assert not s._pending and int(c.split("-")[1]) < int(t.split("-")[1])
    for i in range(3):                                            # the third fills a batch
        s.add_deferred("observations", f"a yellow cup number {i}")
    assert not s._pending
    with pytest.raises(ValueError, match="non-empty"):
        s.add_deferred("observations", " ")
    s.add_deferred("observations", "a white door to the hall", doc="door_1")
    s.close()                                                     # closing flushes too
    s2 = RagStore(cfg(tmp_path))
    assert [r["doc"] for r in s2.records("observations")][-1] == "door_1" and s2.count("observations") == 7


def test_unclosed_store_replays_journal_tail(tmp_path):
    s = RagStore(cfg(tmp_path, snapshot_every=3))
    for i in range(7):
        s.add("tasks", f"task {i} done")
    # no close(): the snapshot holds 6, the journal 7
    s2 = RagStore(cfg(tmp_path, snapshot_every=3))
    assert s2.count("tasks") == 7 and s2.stats["replayed"] == 1


KILL_SCRIPT = textwrap.dedent("""
    import sys
    sys.path.insert(0, {root!r})
    from rag.config import RagConfig
    from rag.store import RagStore
    s = RagStore(RagConfig(store_dir={store!r}, embedder="hash", docs_dir=None, snapshot_every=25))
    i = 0
    while True:
        rid = s.add("observations", f"observation number {{i}} of a chair", {{"i": i}})
        print(rid, i, flush=True)
        i += 1
""")


def test_sigkill_during_writes_loses_nothing(tmp_path):
    store = str(tmp_path / "store")
    proc = subprocess.Popen([sys.executable, "-c", KILL_SCRIPT.format(root=str(ROOT), store=store)],
                            stdout=subprocess.PIPE, text=True)
    acked = {}
    try:
        for line in proc.stdout:
            rid, i = line.split()
            acked[rid] = int(i)
            if len(acked) >= 140:  # several snapshots have happened (every 25 adds)
                break
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL and len(acked) >= 140
    s = RagStore(RagConfig(store_dir=store, embedder="hash", docs_dir=None))
    have = {r["id"]: r["meta"]["i"] for r in s.records("observations")}
    assert all(have.get(rid) == i for rid, i in acked.items()), "an acknowledged add was lost"
    assert len(set(have)) == len(have)  # nothing duplicated by the replay
    assert not list(Path(store).glob("*.tmp"))


def test_torn_journal_line_and_corrupt_snapshot(tmp_path):
    with RagStore(cfg(tmp_path)) as s:
        for i in range(4):
            s.add("tasks", f"task {i}")
    d = tmp_path / "store"
    with open(d / JOURNAL, "ab") as f:
        f.write(b'{"seq": 99, "id": "tas-99", "coll')  # killed mid-write
    (d / SNAPSHOT).write_bytes(b"garbage")
    s2 = RagStore(cfg(tmp_path))
    assert s2.stats["torn_tail"] and "unreadable" in s2.stats["rebuilt"]
    assert s2.count("tasks") == 4
    s2.add("tasks", "task 5")  # appends cleanly after the cut
    s2.close()
    assert RagStore(cfg(tmp_path)).count("tasks") == 5


def test_docs_reingested_only_when_changed(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "a.md").write_text("# Alpha\n\n## One\nThe alpha robot likes apples.\n\n## Two\nIt hates rain.\n")
    c = cfg(tmp_path, docs_dir=str(docs))
    with RagStore(c) as s:
        assert s.count("docs") == 2 and s.stats.get("docs_ingested") == 2
        s.add("tasks", "task 1 succeeded")
    s = RagStore(c)
    assert "docs_ingested" not in s.stats and s.count("docs") == 2  # unchanged: loaded from the snapshot
    s.close()
    (docs / "a.md").write_text("# Alpha\n\n## One\nThe alpha robot likes bananas.\n")
    (docs / "b.md").write_text("# Beta\nBeta robots swim in lakes.\n")
    s = RagStore(c)
    assert s.stats.get("docs_ingested") == 2 and s.count("tasks") == 1
    texts = [r["text"] for r in s.records("docs")]
    assert not any("apples" in t for t in texts) and any("bananas" in t for t in texts)
    assert s.search("swim in lakes", k=1, collections=["docs"])[0].doc == "b"


def test_rebuild_when_embedder_changes(tmp_path):
    with RagStore(cfg(tmp_path)) as s:
        s.add("observations", "I saw a sofa in the living room")
        s.add("observations", "I saw a refrigerator in the kitchen")
    s2 = RagStore(cfg(tmp_path, embedder="minilm"))
    assert "embedder changed" in s2.stats["rebuilt"] and s2.count("observations") == 2
    hit = s2.search("where is the fridge", k=1)[0]  # semantic match only the real model can make
    assert "refrigerator" in hit.text and hit.score > 0.3


def test_hnsw_index_past_threshold_and_persisted(tmp_path):
    c = cfg(tmp_path, approx_index_threshold=50)
    with RagStore(c) as s:
        for i in range(40):
            s.add("conversation", f"message {i} about topic {i * 7}")
        assert not s.is_approx("conversation")
        s.add_many("conversation", [f"message {i} about topic {i * 7}" for i in range(40, 80)])
        assert s.is_approx("conversation") and not s.is_approx("tasks")
        assert s.search("message 63 about topic 441", k=1)[0].text == "message 63 about topic 441"
    s2 = RagStore(c)
    assert s2.is_approx("conversation") and s2.count("conversation") == 80
    assert s2.search("message 12 about topic 84", k=1)[0].text == "message 12 about topic 84"


def test_embedder_shared_and_normalised():
    e = get_embedder("minilm")
    assert get_embedder("minilm") is e
    v = e.encode(["what is a lidar?", "explain artificial intelligence"])
    assert v.shape == (2, 384) and v.dtype == np.float32
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-4)
    with pytest.raises(ValueError, match="choices: hash, minilm"):
        get_embedder("word2vec")


def test_one_minilm_per_process_for_rag_and_the_llm():
    """RAG's embedder and the LLMNode's word similarity hold the same loaded model (issue O)."""
    from agent.llm.embed import get_embedder as llm_embedder
    rag, llm = get_embedder("minilm"), llm_embedder()
    words = ["a mug on the desk", "lidar"]
    assert np.array_equal(rag.encode(words), llm.encode(words))
    assert rag._load() is llm._load()


def test_markdown_chunking_by_heading():
    md = "# Lidar\nIntro text.\n\n## Range\nFrom 0.12 m to 3.5 m.\n\n### Notes\nGlass is hard.\n"
    ch = chunk_markdown(md, "lidar")
    assert [c["passage"] for c in ch] == ["Lidar", "Range", "Range > Notes"]
    assert ch[1]["text"] == "From 0.12 m to 3.5 m." and ch[1]["embed"].startswith("Lidar: Range.")
    long = "# T\n\n## S\n" + "\n\n".join(f"Paragraph {i} " + "x" * 300 for i in range(5))
    parts = chunk_markdown(long, "t", max_chars=700)
    assert len(parts) >= 3 and all(len(p["text"]) <= 700 for p in parts)
