"""Ingestion: markdown docs chunked by heading/paragraph, and the text form of observations and tasks."""
from __future__ import annotations

import hashlib
import logging
import math
import re
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rag.store import RagStore

log = logging.getLogger("nacbot.rag")

CHUNKER_VERSION = "md-heading-v1"  # bump when chunking changes: forces re-ingestion of the docs


def docs_fingerprint(docs_dir: str | Path, max_chunk_chars: int) -> str:
    """Hash of the document set (names + bytes) and chunker settings; a change triggers re-ingestion."""
    h = hashlib.sha256(f"{CHUNKER_VERSION}:{max_chunk_chars}".encode())
    root = Path(docs_dir)
    for p in sorted(root.rglob("*.md")):
        h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


def _split_long(body: str, max_chars: int) -> list[str]:
    """Split a section body on paragraph boundaries so each piece stays under max_chars."""
    paras = [p.strip() for p in re.split(r"\n\s*\n", body) if p.strip()]
    out, cur = [], ""
    for p in paras:
        if cur and len(cur) + len(p) + 2 > max_chars:
            out.append(cur)
            cur = p
        else:
            cur = f"{cur}\n\n{p}" if cur else p
    if cur:
        out.append(cur)
    return out


def chunk_markdown(text: str, doc: str, max_chars: int = 900) -> list[dict]:
    """Passages of one markdown file: one per section (split by paragraph when long), heading path as passage."""
    title, path, body, sections = doc, [], [], []

    def flush():
        b = "\n".join(body).strip()
        if b:
            sections.append((" > ".join(path) if path else title, b))
        body.clear()

    for line in text.splitlines():
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            flush()
            level, head = len(m.group(1)), m.group(2).strip()
            if level == 1:
                title, path = head, []
            else:
                path = path[: level - 2] + [head]
        else:
            body.append(line)
    flush()
    out = []
    for k, (passage, b) in enumerate(sections):
        pieces = _split_long(b, max_chars)
        for i, piece in enumerate(pieces):
            name = passage if len(pieces) == 1 else f"{passage} ({i + 1})"
            heading = title if passage == title else f"{title}: {passage}"
            out.append({"doc": doc, "passage": name, "text": piece, "embed": f"{heading}. {piece}",
                        "meta": {"title": title, "section": k}})
    return out


def load_docs(docs_dir: str | Path, max_chars: int = 900) -> list[dict]:
    """All passages of the markdown files under docs_dir (document name = path without .md)."""
    root = Path(docs_dir)
    if not root.is_dir():
        raise FileNotFoundError(f"docs folder {root} does not exist")
    recs = []
    for p in sorted(root.rglob("*.md")):
        doc = str(p.relative_to(root).with_suffix(""))
        recs.extend(chunk_markdown(p.read_text(encoding="utf-8"), doc, max_chars))
    return recs


def sync_docs(store: "RagStore", docs_dir: str | Path) -> bool:
    """Ingest the docs folder into `docs` unless the stored set is already current; True when re-ingested."""
    fp = docs_fingerprint(docs_dir, store.cfg.max_chunk_chars) if Path(docs_dir).is_dir() else None
    if fp is None:
        log.warning("rag docs folder %s missing; the docs collection stays as it is", docs_dir)
        return False
    if fp == store.docs_fingerprint and store.count("docs") > 0:
        return False
    store.replace_docs(load_docs(docs_dir, store.cfg.max_chunk_chars), fp)
    store.stats["docs_ingested"] = store.count("docs")
    return True


# ------------------------------------------------------------------ live logs
def _num(v, default=None):
    try:
        f = float(v)
        return f if math.isfinite(f) else default
    except (TypeError, ValueError):
        return default


def when_text(t: float) -> str:
    """'At t=12 s' for bus time, 'At 2026-12-17 09:12:30 UTC' for a wall-clock (Unix) stamp."""
    t = float(t)
    if t >= 1e9:  # Unix time (persistent memory stamps wall-clock time; bus time starts at 0)
        return "At " + time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(t))
    return f"At t={t:.0f} s"


def category_of(object_id: str) -> str:
    """Category word from an object id such as 'coffee_table_2' -> 'coffee table'."""
    return re.sub(r"[_\s]+\d+$", "", str(object_id)).replace("_", " ").strip()


def observation_text(obj: dict, t: float, near: str | None = None) -> str:
    """One sentence describing an object seen by the VLMNode: what, where (room/landmark/map), when."""
    if not isinstance(obj, dict):
        raise TypeError(f"observation must be a dict, not {type(obj).__name__}")
    label = str(obj.get("label") or obj.get("category") or category_of(obj.get("id", "object")))
    attrs = [str(a) for a in (obj.get("attributes") or []) if str(a).strip()]
    what = " ".join(attrs + [label])
    parts = [f"{when_text(t)} I saw a {what}"]
    if obj.get("id"):
        parts.append(f" ({obj['id']})")
    if near:
        parts.append(f" {near}")
    if obj.get("room"):
        parts.append(f" in the {str(obj['room']).replace('_', ' ')}")
    pos = obj.get("position")
    if isinstance(pos, (list, tuple)) and len(pos) >= 2 and all(_num(p) is not None for p in pos[:3]):
        parts.append(" at map position (" + ", ".join(f"{float(p):.2f}" for p in pos[:3]) + ") m")
    conf = _num(obj.get("confidence"))
    if conf is not None:
        parts.append(f", confidence {conf:.2f}")
    return "".join(parts) + "."


def task_words(meta: dict) -> str:
    """What a task was, in words: 'go to the sofa (sofa_1)', 'rotate left 90 deg', or the request."""
    intent = meta.get("intent") or ""
    tid = meta.get("target_id")
    if tid:
        return f"go to the {meta.get('target') or category_of(tid)} ({tid})"
    motion = meta.get("motion")
    if isinstance(motion, dict) and motion.get("kind"):
        bits = [motion.get("kind"), motion.get("direction"), motion.get("amount"), motion.get("unit")]
        return " ".join(str(b) for b in bits if b not in (None, ""))
    if meta.get("utterance"):
        return f"\"{meta['utterance']}\""
    return intent or "a task"


def task_text(status: dict, t: float) -> str:
    """One sentence for a TEN status: which task, what it was, the result and when."""
    if not isinstance(status, dict):
        raise TypeError(f"status must be a dict, not {type(status).__name__}")
    meta = task_meta(status, t)
    s = f"{when_text(t)} task {meta['task_id']} ({task_words(meta)}) {meta['state']}"
    pose = meta.get("pose")
    if pose:
        s += f", ending near map position ({pose[0]:.2f}, {pose[1]:.2f})"
    if meta.get("message"):
        s += f": {meta['message']}"
    if meta.get("utterance"):
        s += f". The request was \"{meta['utterance']}\""
    return s + "."


def task_meta(status: dict, t: float) -> dict:
    """Flat metadata of a status dict (DESIGN /ten/status plus optional utterance/intent/target/motion)."""
    goal = status.get("goal") if isinstance(status.get("goal"), dict) else {}
    pose = goal.get("pose")
    pose = [float(p) for p in pose[:3]] if isinstance(pose, (list, tuple)) and len(pose) >= 2 and all(
        _num(p) is not None for p in pose[:3]) else None
    tid = goal.get("target_id") or status.get("target_id")
    return {"task_id": goal.get("id", status.get("id", "?")), "state": str(status.get("state", "unknown")),
            "target_id": tid, "target": status.get("target") if isinstance(status.get("target"), str) else None,
            "pose": pose, "message": str(status.get("message") or ""), "utterance": status.get("utterance"),
            "intent": status.get("intent"), "motion": status.get("motion"), "t": float(t)}
