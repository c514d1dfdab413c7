"""Typed configuration of the retrieval store and answerer (issue F)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

KB_DIR = str(Path(__file__).resolve().parent / "kb")  # the shipped docs corpus (installed with the package)
COLLECTIONS = ("docs", "observations", "tasks", "conversation")


@dataclass
class RagConfig:
    """Where the store lives, which embedder it uses and when it answers "I don't know"."""

    store_dir: str | None = None          # directory for journal + snapshot; None = in-memory only
    wall_clock: bool = False              # stamp live logs with Unix time, s (persistent memory: bus time restarts at 0)
    docs_dir: str | None = KB_DIR         # markdown corpus ingested into `docs`; None = no docs
    top_k: int = 3                        # passages retrieved per question
    score_threshold: float = 0.40         # cosine similarity; best hit below it -> "I don't know"
    approx_index_threshold: int = 20_000  # passages per collection; above it HNSW (flat 10k: 0.6 ms, 50k: 4-14 ms)
    embedder: str = "minilm"              # embedder backend name (see agent.core.embedder.EMBEDDERS)
    embed_threads: int = 0                # torch intra-op threads set when the model loads (process-wide!); 0 = leave
    device: str = "cpu"                   # torch device for the embedder
    snapshot_every: int = 200             # journal records between index snapshots
    fsync: bool = True                    # fsync the journal on every add (durability vs. speed)
    defer_batch: int = 8                  # live sightings embedded together (add_deferred): 8 cost ~half of 8 singles
    faiss_threads: int = 1                # OpenMP threads for FAISS; 1 avoids 15 ms barrier stalls on busy CPUs (0 = leave)
    hnsw_m: int = 32                      # HNSW graph degree
    hnsw_ef_construction: int = 80        # HNSW build beam width
    hnsw_ef_search: int = 64              # HNSW query beam width
    max_chunk_chars: int = 900            # characters per docs passage before a paragraph split
    rerank_depth: int = 20                # vector hits re-ranked with the lexical bonus
    lexical_weight: float = 0.30          # cosine units added when every query term occurs in the passage
    self_doc_bonus: float = 0.08          # cosine units for robot docs when a question says "you/your"
    define_bonus: float = 0.05            # cosine units for a doc's first section on "what is ..." questions
    second_sentence_gap: float = 0.20     # score gap within which a second sentence joins the answer
    answer_sentences: int = 2             # sentences stitched into an extractive answer
    answer_max_chars: int = 420           # characters of an extractive answer
    obs_min_move: float = 0.5             # m; an object moved further than this is logged again
    obs_min_interval: float = 60.0        # s (bus time); re-log an unchanged object at most this often
    conversation_keep_chars: int = 600    # characters of a conversation turn stored
    capabilities: str = field(default=(
        "I can go to objects I see (\"go to the chair near the window\"), search for things, "
        "turn or drive a given distance, follow hallway directions, stop, describe what I see, "
        "tell you where things are, report what I did, and answer questions about myself and robotics."))

    def validate(self) -> "RagConfig":
        """Raise ValueError naming the first bad field; returns self."""
        for name in ("top_k", "snapshot_every", "defer_batch", "hnsw_m", "hnsw_ef_construction", "hnsw_ef_search",
                     "max_chunk_chars", "rerank_depth", "answer_sentences", "answer_max_chars", "approx_index_threshold"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"RagConfig.{name} must be an int >= 1, got {v!r}")
        if self.rerank_depth < self.top_k:
            raise ValueError(f"RagConfig.rerank_depth ({self.rerank_depth}) must be >= top_k ({self.top_k})")
        return self
