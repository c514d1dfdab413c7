"""One collection's vectors, records and FAISS index: exact flat IP when small, HNSW past a size."""
from __future__ import annotations

import faiss
import numpy as np


class VectorIndex:
    """Growing (n, d) unit-vector matrix with records, searchable by inner product (= cosine)."""

    def __init__(self, dim: int, approx_threshold: int, hnsw_m: int = 32, ef_construction: int = 80,
                 ef_search: int = 64):
        self.dim = dim
        self.approx_threshold = approx_threshold
        self.hnsw_m, self.ef_construction, self.ef_search = hnsw_m, ef_construction, ef_search
        self.records: list[dict] = []
        self._vecs = np.zeros((0, dim), np.float32)
        self._n = 0
        self.index: faiss.Index = faiss.IndexFlatIP(dim)

    @property
    def approx(self) -> bool:
        return isinstance(self.index, faiss.IndexHNSWFlat)

    @property
    def vectors(self) -> np.ndarray:
        return self._vecs[: self._n]

    def __len__(self) -> int:
        return self._n

    def _make_hnsw(self) -> faiss.Index:
        idx = faiss.IndexHNSWFlat(self.dim, self.hnsw_m, faiss.METRIC_INNER_PRODUCT)
        idx.hnsw.efConstruction = self.ef_construction
        idx.hnsw.efSearch = self.ef_search
        return idx

    def add(self, vecs: np.ndarray, records: list[dict]) -> None:
        """Append vectors and their records; switch to HNSW when the size passes the threshold."""
        vecs = np.ascontiguousarray(vecs, dtype=np.float32).reshape(-1, self.dim)
        if len(vecs) != len(records):
            raise ValueError(f"{len(vecs)} vectors for {len(records)} records")
        need = self._n + len(vecs)
        if need > len(self._vecs):
            grown = np.zeros((max(need, 2 * len(self._vecs), 64), self.dim), np.float32)
            grown[: self._n] = self._vecs[: self._n]
            self._vecs = grown
        self._vecs[self._n:need] = vecs
        self._n = need
        self.records.extend(records)
        if not self.approx and self._n > self.approx_threshold:
            self.rebuild()
        else:
            self.index.add(vecs)

    def rebuild(self) -> None:
        """Recreate the FAISS index from the stored vectors (after deletions or a threshold crossing)."""
        self.index = self._make_hnsw() if self._n > self.approx_threshold else faiss.IndexFlatIP(self.dim)
        if self._n:
            self.index.add(self.vectors)

    def keep(self, mask: np.ndarray) -> None:
        """Drop records whose mask entry is False and rebuild the index."""
        mask = np.asarray(mask, bool)
        self._vecs = np.ascontiguousarray(self.vectors[mask])
        self._n = len(self._vecs)
        self.records = [r for r, m in zip(self.records, mask) if m]
        self.rebuild()

    def search(self, q: np.ndarray, k: int) -> list[tuple[float, dict]]:
        """Top-k (score, record) pairs for one query vector, best first."""
        if self._n == 0 or k <= 0:
            return []
        d, i = self.index.search(np.ascontiguousarray(q, np.float32).reshape(1, self.dim), min(k, self._n))
        return [(float(s), self.records[j]) for s, j in zip(d[0], i[0]) if j >= 0]

    def serialized(self) -> np.ndarray | None:
        """The HNSW graph as bytes for the snapshot (flat indexes are rebuilt from vectors instead)."""
        return faiss.serialize_index(self.index) if self.approx else None

    def load(self, vecs: np.ndarray, records: list[dict], index_bytes: np.ndarray | None) -> None:
        """Restore from a snapshot; a stored HNSW graph is reused when it matches the vectors."""
        self._vecs = np.ascontiguousarray(vecs, np.float32).reshape(-1, self.dim).copy()
        self._n = len(self._vecs)
        self.records = list(records)
        if index_bytes is not None and self._n > self.approx_threshold:
            idx = faiss.deserialize_index(np.asarray(index_bytes, np.uint8))
            if idx.ntotal == self._n:
                idx.hnsw.efSearch = self.ef_search
                self.index = idx
                return
        self.rebuild()
