"""The floor plan the LLMNode is given on ``/map/rooms``: room words -> rooms, point in room, a free goal inside.

Room words match robustly: case, "the", a "room" suffix, number words ("two" -> 2), letters ("office c"),
a few everyday synonyms ("lounge" ~ "living room") and, when the shared MiniLM is there, embeddings.
"""
from __future__ import annotations

import json
import logging
import math
import re
from dataclasses import dataclass, field

import numpy as np

from agent.core.geometry import point_in_polygon

log = logging.getLogger("nacbot.llm.rooms")

_NUMBERS = {"one": "1", "two": "2", "three": "3", "four": "4", "five": "5", "six": "6", "seven": "7",
            "eight": "8", "nine": "9", "ten": "10", "first": "1", "second": "2", "third": "3", "fourth": "4",
            "fifth": "5"}
_ARTICLES = {"the", "a", "an", "my", "our", "this", "that"}
_DROP = {"the", "number", "no", "no.", "#", "area"}
_GENERIC = {"room"}  # "storage room" ~ "storage", "conference room" ~ "conference"
# everyday names of the same kind of room (base words, without identifiers)
_SYNONYMS = [{"lounge", "living", "living room", "sitting", "sitting room", "family room", "den"},
             {"bathroom", "restroom", "toilet", "toilets", "washroom", "wc", "lavatory", "loo"},
             {"hallway", "corridor", "hall", "passage"},
             {"storage", "storeroom", "store", "storage room", "supply", "supply room", "stockroom"},
             {"meeting", "meeting room", "conference", "conference room", "boardroom"},
             {"kitchen", "kitchenette", "pantry"},
             {"bedroom", "bed room", "sleeping room"},
             {"office", "study", "workroom"},
             {"lab", "laboratory", "labs", "lab room"},
             {"porch", "veranda", "verandah", "stoop"},
             {"entrance", "entrance hall", "entryway", "foyer", "lobby", "vestibule", "reception"}]
# where a room is in the building, not what kind it is: "the upstairs lounge" is the lounge when the plan has
# one lounge (and no room named with another of these words)
PLACE_WORDS = {"upstairs", "downstairs", "main", "front", "back", "rear", "north", "south", "east", "west",
               "big", "small", "little", "large", "old", "new", "ground", "first", "top", "bottom", "far", "near"}
WALL_WORDS = {"wall", "walls"}
# cosine a room word needs to take a room by MiniLM alone: room names sit close together in its space
# ("bathroom" ~ "hallway" 0.60, "sitting room" ~ "bedroom" 0.66, "kitchenette" ~ "kitchen" 0.72,
# "toilet" ~ "bathroom" 0.79), so a wrong room is worse than asking
ROOM_MIN_SIM = 0.7


def _ident(w: str) -> bool:
    """A room identifier: a number or a single letter ("2", "c")."""
    return w.isdigit() or (len(w) == 1 and w.isalpha())


def _codes(w: str) -> list[str]:
    """A room code in its parts: '3b' -> ['3', 'b'], 'b12' -> ['b', '12'], '214' -> ['214']; a word stays."""
    if any(c.isdigit() for c in w) and w.isalnum() and len(w) <= 6:
        return re.findall(r"\d+|[a-z]+", w)
    return [w]


def words_of(text: object) -> tuple[list[str], list[str]]:
    """(base words, identifiers) of a room phrase: 'Storage Room two' -> (['storage'], ['2'])."""
    ws = [w.strip(".,!?") for w in str(text or "").replace("_", " ").replace("-", " ").lower().split()]
    while ws and ws[0] in _ARTICLES and len(ws) > 1:  # "a kitchen", but "office a" keeps its letter
        ws = ws[1:]
    ws = [c for w in ws if w and w not in _DROP for c in _codes(_NUMBERS.get(w, w))]
    base = [w for w in ws if not _ident(w) and w not in _GENERIC] or [w for w in ws if not _ident(w)]
    return base, [w for w in ws if _ident(w)]


@dataclass
class Room:
    """One room of the floor plan (polygon in the map frame, metres)."""
    name: str
    polygon: np.ndarray
    id: str = ""
    doors: list[dict] = field(default_factory=list)
    windows: list[dict] = field(default_factory=list)

    def contains(self, x: float, y: float) -> bool:
        return point_in_polygon(x, y, self.polygon)

    def edges(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        p = self.polygon
        return [(tuple(p[i]), tuple(p[(i + 1) % len(p)])) for i in range(len(p))]

    def area(self) -> float:
        x, y = self.polygon[:, 0], self.polygon[:, 1]
        return float(abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))) / 2.0)


@dataclass
class RoomMatch:
    """Rooms a phrase names: one (found), several (ambiguous) or none; ``how`` says by what."""
    rooms: list[Room]
    how: str = ""


def seg_dist(px: float, py: float, a, b) -> float:
    """Distance (m) from a point to a segment."""
    ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / L2))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


class FloorPlan:
    """The rooms of ``/map/rooms``; empty until the layer arrives."""

    def __init__(self, rooms: list[Room] | None = None, embedder=None, min_sim: float = ROOM_MIN_SIM):
        self.rooms = rooms or []
        self.embedder = embedder
        self.min_sim = min_sim

    @classmethod
    def from_json(cls, data: str | list, embedder=None, min_sim: float = ROOM_MIN_SIM) -> "FloorPlan":
        """Parse the layer; malformed entries are skipped (logged), never fatal."""
        doc = json.loads(data) if isinstance(data, str) else data
        rooms = []
        for e in doc if isinstance(doc, list) else []:
            try:
                poly = np.asarray(e["polygon"], dtype=float)
                if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.isfinite(poly).all():
                    raise ValueError("polygon must be >= 3 finite [x, y] points")
                rooms.append(Room(str(e["name"]), poly, str(e.get("id") or e["name"]),
                                  list(e.get("doors") or []), list(e.get("windows") or [])))
            except (KeyError, TypeError, ValueError) as err:
                log.warning("skipping a malformed /map/rooms entry: %s", err)
        return cls(rooms, embedder, min_sim)

    def __bool__(self) -> bool:
        return bool(self.rooms)

    def names(self) -> list[str]:
        return [r.name for r in self.rooms]

    def at(self, x: float, y: float) -> Room | None:
        return next((r for r in self.rooms if r.contains(x, y)), None)

    def of(self, obj: dict) -> Room | None:
        """The room an object's position lies in."""
        p = obj.get("position") or []
        return self.at(float(p[0]), float(p[1])) if len(p) >= 2 else None

    # ------------------------------------------------------------ words -> rooms
    def match(self, phrase: object, fuzzy: bool = True) -> RoomMatch:
        """The rooms a phrase names ('office C', 'storage room two', 'the lounge')."""
        base, idents = words_of(phrase)
        if not base and not idents:
            return RoomMatch([])
        keyed = [(r, *words_of(r.name)) for r in self.rooms]
        if idents:
            keyed = [k for k in keyed if k[2] == idents]
            if base in ([], ["room"]) and keyed:  # "room 214": the room numbered 214, whatever its kind
                return RoomMatch([r for r, _b, _i in keyed], "number")
        placed = [w for w in base if w in PLACE_WORDS]
        if placed and len(placed) < len(base):  # "the upstairs lounge": the lounge, unless a room is named so
            got = self.match(" ".join([w for w in base if w not in PLACE_WORDS] + idents), fuzzy)
            own = [r for r in got.rooms if not set(words_of(r.name)[0]) & PLACE_WORDS - set(placed)]
            if own and not any(b == base for _r, b, _i in keyed):
                return RoomMatch(own, got.how + "+place")
        exact = [r for r, b, _ in keyed if b == base]
        if exact:
            return RoomMatch(exact, "name")
        syn = [r for r, b, _ in keyed if _same_kind(base, b)]
        if syn:
            return RoomMatch(syn, "synonym")
        part = [r for r, b, _ in keyed if base and set(base) <= set(b)]
        if part:
            return RoomMatch(part, "words")
        # "the west wing" is not the east wing, however close their words sit: a room named with a place word
        # other than the phrase's is never a fuzzy match
        keyed = [k for k in keyed if not (set(k[1]) & PLACE_WORDS) - set(base)]
        if fuzzy and self.embedder is not None and base and keyed:
            try:
                labels = [" ".join(b) or r.name for r, b, _ in keyed]
                sims = self.embedder.similarity(" ".join(base), labels)
                best = max(range(len(keyed)), key=lambda i: sims[i])
                if float(sims[best]) >= self.min_sim:
                    lab = labels[best]
                    return RoomMatch([r for (r, _b, _i), l in zip(keyed, labels) if l == lab], "embedding")
            except Exception as e:  # no embeddings: the exact matches stand
                log.warning("room embedding unavailable: %s", e)
        return RoomMatch([])

    def named_in(self, text: object) -> list[Room]:
        """Rooms whose whole name appears in a sentence ('go to storage room two' -> storage room 2)."""
        ws = [_NUMBERS.get(w, w) for w in
              (w.strip(".,!?") for w in str(text or "").replace("_", " ").replace("-", " ").lower().split()) if w]
        hits = []
        for r in self.rooms:
            name = [_NUMBERS.get(w, w) for w in r.name.lower().replace("_", " ").split()]
            n = len(name)
            if any(ws[i:i + n] == name for i in range(len(ws) - n + 1)):
                hits.append(r)
        longest = max((len(r.name) for r in hits), default=0)
        return [r for r in hits if len(r.name) == longest]

    def is_room_word(self, phrase: object) -> bool:
        """Whether a phrase names a room of this floor plan without fuzzy matching."""
        return bool(self.rooms) and bool(self.match(phrase, fuzzy=False).rooms)

    # ------------------------------------------------------------ structure
    def walls(self) -> list[tuple]:
        """Room outlines as wall segments (doors left in: a door is in a wall)."""
        return [e for r in self.rooms for e in r.edges()]

    def openings(self, kind: str) -> list[dict]:
        """Doors or windows as objects ({"id","label","position","size"}), one per id."""
        seen, out = set(), []
        for r in self.rooms:
            for o in r.doors if kind == "door" else r.windows:
                seg = o.get("segment") or []
                if o.get("id") in seen or len(seg) != 2:
                    continue
                seen.add(o.get("id"))
                (x0, y0), (x1, y1) = seg
                out.append({"id": str(o.get("id")), "label": kind, "attributes": [], "floor_plan": True,
                            "position": [(x0 + x1) / 2, (y0 + y1) / 2, 1.0 if kind == "door" else 1.4],
                            "size": [max(abs(x1 - x0), 0.1), max(abs(y1 - y0), 0.1), 2.0 if kind == "door" else 1.2],
                            "room": r.id})
        return out


def _kind(ws: list[str]) -> int | None:
    j = " ".join(ws)
    return next((i for i, s in enumerate(_SYNONYMS) if j in s), None)


def _same_kind(a: list[str], b: list[str]) -> bool:
    """Two base phrases name the same kind of room ('lounge', 'living room')."""
    k = _kind(a)
    return k is not None and k == _kind(b)


def goal_point(room: Room, objects: list[dict], grid=None, robot_radius: float = 0.25,
               step: float = 0.2) -> tuple[float, float] | None:
    """A free point well inside the room: the most clearance from its walls, known objects and occupied
    map cells (``grid``: (occupied bool array, origin xy, resolution) or None), seen free cells first."""
    p = room.polygon
    xs = np.arange(p[:, 0].min() + step / 2, p[:, 0].max(), step)
    ys = np.arange(p[:, 1].min() + step / 2, p[:, 1].max(), step)
    pts = [(float(x), float(y)) for x in xs for y in ys if room.contains(x, y)]
    if not pts:
        return None
    P = np.asarray(pts)
    clear = np.full(len(P), np.inf)
    for a, b in room.edges():
        clear = np.minimum(clear, [seg_dist(x, y, a, b) for x, y in P])
    for o in objects:
        pos, size = o.get("position") or [], o.get("size") or [0.4, 0.4, 0.4]
        if len(pos) < 2 or (len(pos) > 2 and float(pos[2]) - float(size[2]) / 2 > 0.5):
            continue  # things up on tables or on walls do not block the base
        r = 0.5 * math.hypot(float(size[0]), float(size[1]))
        clear = np.minimum(clear, np.hypot(P[:, 0] - float(pos[0]), P[:, 1] - float(pos[1])) - r)
    known = np.zeros(len(P), bool)
    if grid is not None:
        occ, free, origin, res = grid
        cols = ((P[:, 0] - origin[0]) / res).astype(int)
        rows = ((P[:, 1] - origin[1]) / res).astype(int)
        ok = (rows >= 0) & (rows < occ.shape[0]) & (cols >= 0) & (cols < occ.shape[1])
        oy, ox = np.nonzero(occ)
        x0, y0, x1, y1 = p[:, 0].min() - 1.0, p[:, 1].min() - 1.0, p[:, 0].max() + 1.0, p[:, 1].max() + 1.0
        wx, wy = origin[0] + (ox + 0.5) * res, origin[1] + (oy + 0.5) * res
        keep = (wx >= x0) & (wx <= x1) & (wy >= y0) & (wy <= y1)
        ox, oy = ox[keep], oy[keep]
        if len(ox):
            wx, wy = origin[0] + (ox + 0.5) * res, origin[1] + (oy + 0.5) * res
            near = np.array([np.min(np.hypot(wx - x, wy - y)) for x, y in P])
            clear = np.minimum(clear, near)
        known[ok] = free[rows[ok], cols[ok]]
    cx, cy = float(P[:, 0].mean()), float(P[:, 1].mean())
    # enough clearance first, then seen-free cells, then most clearance (capped: no need for more), central
    score = np.minimum(clear, 1.0) + 0.5 * known - 0.02 * np.hypot(P[:, 0] - cx, P[:, 1] - cy)
    score[clear < robot_radius] = -np.inf
    i = int(np.argmax(score))
    return (float(P[i, 0]), float(P[i, 1])) if np.isfinite(score[i]) else None


def grid_from_msg(msg) -> tuple[np.ndarray, np.ndarray, tuple[float, float], float] | None:
    """(occupied, seen free, origin xy, resolution) of a nav_msgs/OccupancyGrid, or None when empty."""
    try:
        h, w = int(msg.info.height), int(msg.info.width)
        data = np.asarray(msg.data, dtype=np.int16).reshape(h, w)
        o = msg.info.origin.position
        return data >= 65, (data >= 0) & (data < 25), (float(o.x), float(o.y)), float(msg.info.resolution)
    except (AttributeError, TypeError, ValueError):
        return None


def seen_fraction(room: Room, grid, step: float = 0.25) -> float | None:
    """Share of the room's floor the map has seen (free or occupied), None without a map."""
    if grid is None:
        return None
    occ, free, origin, res = grid
    p = room.polygon
    pts = [(x, y) for x in np.arange(p[:, 0].min() + step / 2, p[:, 0].max(), step)
           for y in np.arange(p[:, 1].min() + step / 2, p[:, 1].max(), step) if room.contains(x, y)]
    if not pts:
        return None
    P = np.asarray(pts)
    cols = ((P[:, 0] - origin[0]) / res).astype(int)
    rows = ((P[:, 1] - origin[1]) / res).astype(int)
    ok = (rows >= 0) & (rows < occ.shape[0]) & (cols >= 0) & (cols < occ.shape[1])
    seen = np.zeros(len(P), bool)
    seen[ok] = occ[rows[ok], cols[ok]] | free[rows[ok], cols[ok]]
    return float(seen.mean())
