"""Relevance of a detected object (one mask) to the search target: exact match high, related medium.

When the target names a room and a detection's room is known, the room decides first:
anything in another room scores 0, anything in the named room at least ``IN_ROOM``; with no
room named, anything in a room where the target usually is (``ROOM_PRIOR``) at least ``LIKELY_ROOM``.

Backends (``TenConfig.relevance_backend``): ``prior`` — a small co-occurrence table
("a box is often on a table, desk, shelf or cart") with no model; ``minilm`` — the
prior plus cosine similarity of the labels' all-MiniLM-L6-v2 embeddings
(``agent.core.embedder.get_embedder``) for labels the table does not know.
"""
from __future__ import annotations

from typing import Callable

from agent.core.wording import RELATIVE_SIZES, attribute_word  # one spelling per word: "wood" = "wooden"

SYNONYMS = {"couch": "sofa", "settee": "sofa", "refrigerator": "fridge", "television": "tv",
            "bookcase": "bookshelf", "package": "box", "parcel": "box", "crate": "box", "carton": "box",
            "screen": "monitor", "doorway": "door", "houseplant": "plant", "potted plant": "plant",
            "flower": "plant", "bin": "trash can", "garbage can": "trash can", "cupboard": "cabinet",
            "notebook": "laptop", "computer": "laptop", "mug": "cup", "trolley": "cart"}
# where things tend to be: target -> {related label: relevance in [0, 1]}
CO_OCCURRENCE: dict[str, dict[str, float]] = {
    "box": {"shelf": 0.6, "table": 0.5, "desk": 0.5, "cart": 0.55, "cabinet": 0.45, "counter": 0.4},
    "cup": {"table": 0.6, "desk": 0.55, "counter": 0.6, "sink": 0.5, "shelf": 0.4, "fridge": 0.4},
    "bottle": {"table": 0.5, "counter": 0.55, "fridge": 0.55, "desk": 0.4, "shelf": 0.4},
    "book": {"shelf": 0.65, "bookshelf": 0.7, "desk": 0.55, "table": 0.5},
    "laptop": {"desk": 0.65, "table": 0.55, "monitor": 0.5, "chair": 0.3},
    "monitor": {"desk": 0.65, "laptop": 0.5, "chair": 0.35},
    "chair": {"table": 0.55, "desk": 0.55, "sofa": 0.3},
    "table": {"chair": 0.55, "sofa": 0.35, "laptop": 0.4, "cup": 0.4},
    "desk": {"chair": 0.55, "monitor": 0.6, "laptop": 0.5, "shelf": 0.3},
    "sofa": {"table": 0.4, "tv": 0.5, "plant": 0.3},
    "bed": {"cabinet": 0.35, "lamp": 0.4},
    "shelf": {"box": 0.5, "book": 0.55, "cabinet": 0.4, "cart": 0.35},
    "cabinet": {"shelf": 0.4, "desk": 0.35, "counter": 0.4},
    "cart": {"shelf": 0.45, "box": 0.5},
    "plant": {"window": 0.3, "sofa": 0.25},
    "fridge": {"counter": 0.6, "sink": 0.5, "table": 0.3},
    "whiteboard": {"table": 0.45, "chair": 0.4},
}
# where things usually are (common sense, as one would ask a language model): target -> room-name words
ROOM_PRIOR: dict[str, tuple[str, ...]] = {
    "fridge": ("kitchen", "lounge", "break"), "sink": ("kitchen", "bathroom", "lab"),
    "counter": ("kitchen", "lounge"), "cup": ("kitchen", "lounge"), "bottle": ("kitchen", "lounge"),
    "bed": ("bedroom",), "sofa": ("living", "lounge"), "tv": ("living", "lounge", "bedroom"),
    "lamp": ("bedroom", "living"), "toilet": ("bathroom",), "desk": ("office", "study"),
    "monitor": ("office", "study"), "laptop": ("office", "conference", "meeting", "study"),
    "whiteboard": ("conference", "meeting", "office"), "book": ("office", "study", "library", "living"),
    "shelf": ("storage", "store", "library"), "cart": ("storage", "store", "lab"), "box": ("storage", "store"),
}
EXACT = 1.0          # label and all attributes match, verified
UNCERTAIN = 0.6      # label matches but perception is not sure
OTHER_ATTR = 0.35    # same category, other colour/material: such things are kept together
IN_ROOM = 0.4        # anything seen in the room the target names ("the window in the storeroom")
LIKELY_ROOM = 0.25   # anything seen in a room where the target usually is (no room named)
UNLIKELY_ROOM = -0.3  # room affinity of a room where the target is rarely (prior known, no room named)


def canonical(label: str | None) -> str:
    """Lower-case singular-ish label with synonyms mapped ("couch" -> "sofa")."""
    s = (label or "").strip().lower().replace("_", " ")  # "trash_can" as labels spell it = "trash can"
    return SYNONYMS.get(s, s)


def label_matches(label: str | None, category: str | None) -> bool:
    """True when a detected label names the target category (or a close synonym)."""
    if not category:
        return False
    a, b = canonical(label), canonical(category)
    return bool(a) and (a == b or a + "s" == b or b + "s" == a)


def is_match(obj: dict, target: dict) -> bool:
    """The verification rule: label matches, the target's attributes ⊆ the object's, not uncertain."""
    if obj.get("uncertain") or not label_matches(obj.get("label") or obj.get("category"), target.get("category")):
        return False
    # "the big box" is big beside the others (the LLMNode picks among those known), never a listed attribute
    want = {attribute_word(a) for a in target.get("attributes") or []} - RELATIVE_SIZES
    have = {attribute_word(a) for a in obj.get("attributes") or []}
    if in_target_room(obj, target) is False:  # "the chair in the kitchen": rooms must agree
        return False
    return want <= have


def _room_words(room: object) -> set[str]:
    return set(str(room or "").replace("_", " ").lower().split())


def in_target_room(obj: dict, target: dict) -> bool | None:
    """Is ``obj`` in the room the target names? None when the target names no room or obj's room is unknown.
    Rooms match by words: "the office" matches office_a and office_b; "office a" only office_a."""
    rel = target.get("relation") or {}
    if rel.get("type") != "in" or not obj.get("room"):
        return None
    want = _room_words((rel.get("anchor") or {}).get("category"))
    if not want:
        return None
    return want <= _room_words(obj["room"])


def room_affinity(obj: dict, target: dict) -> float:
    """How much ``obj``'s room says about where the target is: +1 the room it names, -1 another room;
    with no room named and a prior for the target (``ROOM_PRIOR``): +0.5 a room where such a target
    usually is, ``UNLIKELY_ROOM`` any other; else 0."""
    named = in_target_room(obj, target)
    if named is not None:
        return 1.0 if named else -1.0
    rel = target.get("relation") or {}
    if rel.get("type") == "in" or not obj.get("room"):
        return 0.0
    words = " ".join(sorted(_room_words(obj["room"])))
    likely = ROOM_PRIOR.get(canonical(target.get("category")), ())
    if not likely:
        return 0.0
    return 0.5 if any(w in words for w in likely) else UNLIKELY_ROOM


class Relevance:
    """Scores detections against one target; ``similarity`` is an optional label-label similarity."""

    def __init__(self, target: dict, similarity: Callable[[str, str], float] | None = None):
        self.target = target
        self.category = canonical(target.get("category"))
        self.similarity = similarity

    def score(self, det: dict) -> float:
        """Relevance in [0, 1] of one detected object to the target."""
        label = canonical(det.get("label") or det.get("category"))
        if not label or not self.category:
            return 0.0
        room = room_affinity(det, self.target)
        if room <= -1.0:
            return 0.0  # seen in another room than the one named: nothing there is worth a look
        if label_matches(label, self.category):
            if is_match(det, self.target):
                return EXACT
            return UNCERTAIN if det.get("uncertain") else OTHER_ATTR
        prior = CO_OCCURRENCE.get(self.category, {}).get(label, 0.0)
        if prior <= 0.0 and self.similarity is not None:
            sim = self.similarity(label, self.category)
            prior = max(0.0, min(0.5, (sim - 0.3) / 0.6 * 0.5))  # MiniLM cosine 0.3..0.9 -> 0..0.5
        conf = det.get("confidence")
        conf = 1.0 if conf is None else max(0.0, min(1.0, float(conf)))
        if room > 0:  # anything seen in the named (or a likely) room says: the target may be around here
            prior = max(prior, IN_ROOM if room >= 1.0 else LIKELY_ROOM)
        elif room < 0:  # a room where such things rarely are: its related objects say less
            prior *= 0.5
        return prior * (0.5 + 0.5 * conf)


def _minilm_similarity() -> Callable[[str, str], float]:
    from agent.core.embedder import get_embedder
    emb = get_embedder("minilm")
    cache: dict[str, object] = {}

    def sim(a: str, b: str) -> float:
        for w in (a, b):
            if w not in cache:
                cache[w] = emb.encode([f"a {w}"])[0]
        return float(cache[a] @ cache[b])
    return sim


RELEVANCE_BACKENDS: dict[str, Callable[[], Callable[[str, str], float] | None]] = {
    "prior": lambda: None,
    "minilm": _minilm_similarity,
}


def make_relevance(name: str, target: dict) -> Relevance:
    """A Relevance scorer for ``target`` with the named backend; unknown names list the choices."""
    if name not in RELEVANCE_BACKENDS:
        raise ValueError(f"unknown relevance backend {name!r}; choices: {', '.join(sorted(RELEVANCE_BACKENDS))}")
    return Relevance(target, RELEVANCE_BACKENDS[name]())
