"""RagStore: collections of embedded passages, searchable, durable (fsync'ed journal + atomic snapshots)."""
from __future__ import annotations

import io
import json
import logging
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import faiss
import numpy as np

from rag.config import COLLECTIONS, RagConfig
from agent.core.embedder import get_embedder
from rag.index import VectorIndex

log = logging.getLogger("nacbot.rag")

SNAPSHOT_VERSION = 1
JOURNAL = "journal.jsonl"
SNAPSHOT = "snapshot.npz"


@dataclass
class Hit:
    """One retrieved passage: cosine score, where it came from, and its text."""

    score: float
    collection: str
    doc: str
    passage: str
    text: str
    meta: dict = field(default_factory=dict)
    id: str = ""

    def source(self) -> dict:
        """The citation form used in replies."""
        return {"collection": self.collection, "doc": self.doc, "passage": self.passage,
                "score": round(self.score, 3)}


def _check_collection(name: str) -> str:
    if name not in COLLECTIONS:
        raise ValueError(f"unknown collection {name!r}; choices: {', '.join(COLLECTIONS)}")
    return name


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(str(path), os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory fds
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class RagStore:
    """Vector store over the four collections; live adds are durable once `add` returns (`add_deferred`: once
    its batch is flushed)."""

    def __init__(self, cfg: RagConfig | None = None, ingest_docs: bool = True):
        self.cfg = cfg or RagConfig()
        self.embedder = get_embedder(self.cfg.embedder, self.cfg.device)
        if self.cfg.embed_threads > 0:  # process-wide torch setting: 1 halves query latency on a busy 2-core CPU
            import torch
            torch.set_num_threads(self.cfg.embed_threads)
        if self.cfg.faiss_threads > 0:  # single queries: multi-thread OpenMP only adds barrier waits
            faiss.omp_set_num_threads(self.cfg.faiss_threads)
        self._lock = threading.RLock()
        self._cols = {c: self._new_index() for c in COLLECTIONS}
        self._seq = 0                 # last journal sequence number used
        self._snap_seq = 0            # journal sequence covered by the snapshot on disk
        self._since_snapshot = 0
        self._pending: list[dict] = []  # add_deferred records not embedded yet (ids and seqs already taken)
        self.docs_fingerprint = ""
        self.stats: dict = {"replayed": 0, "rebuilt": None, "snapshot_loaded": False, "torn_tail": False}
        self._journal = None
        self.dir = Path(self.cfg.store_dir) if self.cfg.store_dir else None
        if self.dir is not None:
            self.dir.mkdir(parents=True, exist_ok=True)
            self._open()
        if ingest_docs and self.cfg.docs_dir:
            from rag.ingest import sync_docs
            sync_docs(self, self.cfg.docs_dir)

    # ---------------------------------------------------------------- public API
    def add(self, collection: str, text: str, meta: dict | None = None, doc: str = "") -> str:
        """Embed and store one passage; returns its id once it is on disk (journal fsync'ed)."""
        return self.add_many(collection, [text], [meta], [doc])[0]

    def add_many(self, collection: str, texts: list[str], metas: list[dict | None] | None = None,
                 docs: list[str] | None = None) -> list[str]:
        """Batch form of `add`: one embedding call and one fsync for all texts."""
        texts, metas, docs = self._checked(collection, texts, metas, docs)
        vecs = self.embedder.encode(texts)
        with self._lock:
            self._flush()  # deferred passages first: the journal stays in sequence order
            recs = [self._record(collection, text, meta, doc) for text, meta, doc in zip(texts, metas, docs)]
            self._store(recs, vecs)
        return [r["id"] for r in recs]

    def add_deferred(self, collection: str, text: str, meta: dict | None = None, doc: str = "") -> str:
        """As `add`, but embedded and journaled with others: when ``defer_batch`` are waiting, or before the
        next read or `add` (so every search still sees it). For the live sighting log, where one embedding
        per sighting was the robot's largest memory cost; a crash loses at most the waiting batch."""
        texts, metas, docs = self._checked(collection, [text], [meta], [doc])
        with self._lock:
            rec = self._record(collection, texts[0], metas[0], docs[0])
            self._pending.append(rec)
            if len(self._pending) >= max(1, self.cfg.defer_batch):
                self._flush()
        return rec["id"]

    def flush(self) -> None:
        """Embed and journal the deferred passages now."""
        with self._lock:
            self._flush()

    @staticmethod
    def _checked(collection, texts, metas, docs) -> tuple[list[str], list, list]:
        _check_collection(collection)
        texts = list(texts)
        if not all(isinstance(t, str) and t.strip() for t in texts):
            raise ValueError("every text must be a non-empty string")
        metas = list(metas) if metas is not None else [None] * len(texts)
        docs = list(docs) if docs is not None else [""] * len(texts)
        if not (len(metas) == len(docs) == len(texts)):
            raise ValueError("texts, metas and docs must have the same length")
        for m in metas:
            if m is not None and not isinstance(m, dict):
                raise TypeError(f"meta must be a dict or None, not {type(m).__name__}")
        return texts, metas, docs

    def _record(self, collection: str, text: str, meta: dict | None, doc: str) -> dict:
        """A new journal record with the next sequence number (caller holds the lock)."""
        self._seq += 1
        rid = f"{collection[:3]}-{self._seq}"
        return {"seq": self._seq, "id": rid, "collection": collection, "doc": str(doc or rid),
                "passage": rid, "text": text, "meta": json.loads(json.dumps(meta or {}, default=str)),
                "t_added": time.time()}

    def _store(self, recs: list[dict], vecs: np.ndarray) -> None:
        """Journal records (in sequence order) and add them to their collections (caller holds the lock)."""
        self._journal_write(recs)
        for c in dict.fromkeys(r["collection"] for r in recs):
            idx = [i for i, r in enumerate(recs) if r["collection"] == c]
            self._cols[c].add(vecs[idx], [recs[i] for i in idx])
        self._since_snapshot += len(recs)
        if self.dir is not None and self._since_snapshot >= self.cfg.snapshot_every:
            self.snapshot()

    def _flush(self) -> None:
        if self._pending:
            recs, self._pending = self._pending, []
            self._store(recs, self.embedder.encode([r["text"] for r in recs]))

    def search(self, query: str, k: int = 3, collections: list[str] | tuple[str, ...] | None = None) -> list[Hit]:
        """Top-k passages over the given collections (all by default), best first."""
        if not isinstance(query, str):
            raise TypeError(f"query must be a string, not {type(query).__name__}")
        if not query.strip():
            return []
        q = self.embedder.encode([query])[0]
        return self.search_vector(q, k, collections)

    def search_vector(self, q: np.ndarray, k: int = 3, collections=None) -> list[Hit]:
        """Top-k passages for an already embedded query."""
        cols = [_check_collection(c) for c in (collections or COLLECTIONS)]
        with self._lock:
            self._flush()
            pairs = [(s, r) for c in cols for s, r in self._cols[c].search(q, k)]
        pairs.sort(key=lambda p: -p[0])
        return [Hit(s, r["collection"], r["doc"], r["passage"], r["text"], r.get("meta", {}), r["id"])
                for s, r in pairs[:k]]

    def count(self, collection: str | None = None) -> int:
        """Passages in one collection, or in all of them."""
        with self._lock:
            self._flush()
            if collection is None:
                return sum(len(c) for c in self._cols.values())
            return len(self._cols[_check_collection(collection)])

    def records(self, collection: str) -> list[dict]:
        """All stored records of a collection, oldest first (copies of the dicts)."""
        with self._lock:
            self._flush()
            return [dict(r) for r in self._cols[_check_collection(collection)].records]

    def score_ids(self, q: np.ndarray, collection: str, ids: list[str]) -> list[Hit]:
        """Cosine of a query vector against chosen records (for hybrid re-ranking of lexical candidates)."""
        with self._lock:
            self._flush()
            col = self._cols[_check_collection(collection)]
            rows = {r["id"]: i for i, r in enumerate(col.records)}
            out = []
            for rid in ids:
                if rid in rows:
                    r = col.records[rows[rid]]
                    out.append(Hit(float(col.vectors[rows[rid]] @ q), collection, r["doc"], r["passage"], r["text"],
                                   r.get("meta", {}), rid))
            return out

    def is_approx(self, collection: str) -> bool:
        """Whether a collection currently uses the approximate (HNSW) index."""
        return self._cols[_check_collection(collection)].approx

    def close(self) -> None:
        """Snapshot if anything changed and release the journal."""
        with self._lock:
            self._flush()
            if self.dir is not None and self._journal is not None:
                if self._since_snapshot or self._snap_seq != self._seq:
                    self.snapshot()
                self._journal.close()
                self._journal = None

    def __enter__(self) -> "RagStore":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------ docs (ingest)
    def replace_docs(self, records: list[dict], fingerprint: str) -> None:
        """Swap the shipped-docs passages (records with text/doc/passage/meta) for a new set."""
        texts = [r.get("embed") or r["text"] for r in records]
        vecs = self.embedder.encode(texts) if texts else np.zeros((0, self.embedder.dim), np.float32)
        with self._lock:
            col = self._cols["docs"]
            col.keep(np.array([not r.get("kb") for r in col.records], bool))
            recs = [{"id": f"kb:{r['doc']}#{i}", "collection": "docs", "doc": r["doc"], "passage": r["passage"],
                     "text": r["text"], "meta": r.get("meta", {}), "kb": True} for i, r in enumerate(records)]
            col.add(vecs, recs)
            self.docs_fingerprint = fingerprint
            if self.dir is not None:
                self.snapshot()

    # ------------------------------------------------------------ persistence
    def _new_index(self) -> VectorIndex:
        c = self.cfg
        return VectorIndex(self.embedder.dim, c.approx_index_threshold, c.hnsw_m, c.hnsw_ef_construction,
                           c.hnsw_ef_search)

    def _journal_write(self, recs: list[dict]) -> None:
        if self._journal is None:
            return
        data = "".join(json.dumps(r, ensure_ascii=False, separators=(",", ":")) + "\n" for r in recs)
        self._journal.write(data.encode("utf-8"))
        self._journal.flush()
        if self.cfg.fsync:
            os.fsync(self._journal.fileno())

    def _read_journal(self, path: Path) -> list[dict]:
        """Journal records; a torn last line (killed mid-write) is cut off, corrupt lines skipped."""
        if not path.exists():
            return []
        raw = path.read_bytes()
        end = raw.rfind(b"\n") + 1
        if end != len(raw):
            self.stats["torn_tail"] = True
            with open(path, "r+b") as f:
                f.truncate(end)
                f.flush()
                os.fsync(f.fileno())
        recs = []
        for n, line in enumerate(raw[:end].splitlines()):
            if not line.strip():
                continue
            try:
                r = json.loads(line)
                _check_collection(r["collection"])
                recs.append(r)
            except (ValueError, KeyError, TypeError) as e:
                log.warning("rag journal line %d unreadable, skipped: %s", n + 1, e)
        return recs

    def _load_snapshot(self, path: Path) -> dict | None:
        if not path.exists():
            return None
        try:
            with np.load(path, allow_pickle=False) as z:
                manifest = json.loads(bytes(z["manifest"]).decode())
                if manifest.get("version") != SNAPSHOT_VERSION or manifest.get("embedder") != self.embedder.fingerprint:
                    self.stats["rebuilt"] = f"embedder changed ({manifest.get('embedder')} -> {self.embedder.fingerprint})"
                    return None
                cols = {}
                for c in COLLECTIONS:
                    recs = json.loads(bytes(z[f"{c}__recs"]).decode())
                    vecs = z[f"{c}__vecs"]
                    idx = z[f"{c}__index"] if f"{c}__index" in z.files else None
                    if len(recs) != len(vecs):
                        raise ValueError(f"{c}: {len(recs)} records but {len(vecs)} vectors")
                    cols[c] = (vecs, recs, idx)
            return {"manifest": manifest, "cols": cols}
        except Exception as e:  # a damaged snapshot is rebuilt from the journal, never fatal
            log.warning("rag snapshot %s unreadable (%s); rebuilding from the journal", path, e)
            self.stats["rebuilt"] = f"snapshot unreadable: {e}"
            return None

    def _open(self) -> None:
        jpath, spath = self.dir / JOURNAL, self.dir / SNAPSHOT
        for stale in self.dir.glob(f".{SNAPSHOT}.*.tmp"):  # left by a process killed mid-snapshot
            stale.unlink(missing_ok=True)
        journal = self._read_journal(jpath)
        snap = self._load_snapshot(spath)
        if snap is not None:
            m = snap["manifest"]
            for c, (vecs, recs, idx) in snap["cols"].items():
                self._cols[c].load(vecs, recs, idx)
            self._snap_seq = int(m.get("journal_seq", 0))
            self.docs_fingerprint = m.get("docs_fingerprint", "")
            self.stats["snapshot_loaded"] = True
        tail = [r for r in journal if int(r.get("seq", 0)) > self._snap_seq]
        for c in COLLECTIONS:
            part = [r for r in tail if r["collection"] == c]
            if part:
                self._cols[c].add(self.embedder.encode([r["text"] for r in part]), part)
        self._seq = max([self._snap_seq] + [int(r.get("seq", 0)) for r in journal])
        self.stats["replayed"] = len(tail)
        self._journal = open(jpath, "ab")
        if tail or snap is None:
            self.snapshot()

    def snapshot(self) -> None:
        """Write every collection (vectors, records, HNSW graph) to a temp file and os.replace it in."""
        if self.dir is None:
            return
        with self._lock:
            self._flush()  # the snapshot claims every sequence number up to _seq
            arrays: dict[str, np.ndarray] = {}
            manifest = {"version": SNAPSHOT_VERSION, "embedder": self.embedder.fingerprint, "dim": self.embedder.dim,
                        "docs_fingerprint": self.docs_fingerprint, "journal_seq": self._seq,
                        "counts": {c: len(v) for c, v in self._cols.items()}, "written": time.time()}
            arrays["manifest"] = np.frombuffer(json.dumps(manifest).encode(), np.uint8)
            for c, col in self._cols.items():
                arrays[f"{c}__vecs"] = col.vectors
                arrays[f"{c}__recs"] = np.frombuffer(json.dumps(col.records, ensure_ascii=False).encode(), np.uint8)
                ser = col.serialized()
                if ser is not None:
                    arrays[f"{c}__index"] = ser
            buf = io.BytesIO()
            np.savez(buf, **arrays)
            tmp = self.dir / f".{SNAPSHOT}.{os.getpid()}.tmp"
            with open(tmp, "wb") as f:
                f.write(buf.getbuffer())
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.dir / SNAPSHOT)
            _fsync_dir(self.dir)
            self._snap_seq = self._seq
            self._since_snapshot = 0
