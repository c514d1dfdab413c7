"""Room-by-room open search: which plan room to cover next, and the camera coverage errand steps share.

With a floor plan, an open search (no room named, or the named one done) covers whole rooms one at a
time instead of chasing the nearest frontier pocket: the next room is the first of the two-room order
that minimises the expected metres driven until the target is found (the way to each room plus the
offset, its coverage at ``room_cover_m_per_m2`` per unseen m², the target's chance ``P(room) x unseen
share``).
``P(room)`` spreads ``room_prior_share`` of the probability over the rooms whose names say such a target
is usually there (``relevance.ROOM_PRIOR``) and the rest over the other rooms, each in proportion to its
floor area (with no prior: floor area alone). ``room_utility`` is the earlier greedy score (unseen floor per
metre), kept for comparison. Hallways and corridors are not covered as rooms: they touch every door, so
"covering" one explores the whole floor; the robot sees them passing through, and the open search
after the rooms takes what is left of them. The camera coverage lives in the
executor (:class:`CameraCoverage`), so a later errand step knows what an earlier step's frames showed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ten.config import TenConfig
from ten.rooms import RoomArea, room_words

TRANSIT_WORDS = ("hallway", "corridor", "hall", "passage", "lobby", "entrance")
DETOUR = 1.4  # x the straight-line distance to a room entry the map cannot yet give a path to


@dataclass
class CameraCoverage:
    """Free floor cells some camera frame has covered (the interest map's ``seen``), kept across searches."""
    seen: np.ndarray | None = None

    def adopt(self, seen: np.ndarray) -> np.ndarray:
        """The shared mask for a new interest map of ``seen``'s shape: the kept one, else ``seen`` itself."""
        if self.seen is None or self.seen.shape != seen.shape:
            self.seen = seen
        return self.seen


def is_transit(r: RoomArea) -> bool:
    """A hallway or corridor: the robot passes through it on the way to rooms."""
    words = room_words(r).split()
    return any(w in words for w in TRANSIT_WORDS)


def room_distance(r: RoomArea, pose, dist: np.ndarray, resolution: float, origin) -> float:
    """m to the room: 0 inside it, else the geodesic distance to its nearest door entry (a straight line
    x ``DETOUR`` where the known map gives none)."""
    if r.contains(pose[0], pose[1]):
        return 0.0
    best = math.inf
    H, W = dist.shape
    for x, y, _ in r.entry_points():
        row, col = int((y - origin[1]) // resolution), int((x - origin[0]) // resolution)
        d = float(dist[row, col]) if 0 <= row < H and 0 <= col < W else math.inf
        if not math.isfinite(d):
            d = DETOUR * math.hypot(x - pose[0], y - pose[1])
        best = min(best, d)
    return best


def room_utility(p_room: float, unseen_share: float, distance: float, cfg: TenConfig) -> float:
    """Chance of finding the target in the room's unseen floor per metre driven to the room."""
    return p_room * unseen_share / (distance + cfg.room_distance_offset)


def room_priors(rooms: list[RoomArea], areas: dict[str, float], prior_words: tuple[str, ...],
                cfg: TenConfig) -> dict[str, float]:
    """P(target in room) by floor area, ``room_prior_share`` of it on the rooms the prior names (if any)."""
    likely = {r.id for r in rooms if prior_words and any(w in room_words(r) for w in prior_words)}
    a_likely = sum(a for rid, a in areas.items() if rid in likely)
    a_other = sum(a for rid, a in areas.items() if rid not in likely)
    p = cfg.room_prior_share if a_likely > 0 and a_other > 0 else (1.0 if a_likely > 0 else 0.0)
    out = {}
    for rid, a in areas.items():
        if rid in likely:
            out[rid] = p * a / a_likely
        else:
            out[rid] = (1.0 - p) * a / a_other if a_other > 0 else 0.0
    return out


def expected_find_distance(first: str, then: str | None, mass: dict[str, float], way: dict[str, float],
                           cover: dict[str, float], between: float) -> float:
    """m driven until the target is found, in expectation, covering ``first`` and then ``then``: a target in a
    room is found halfway through its coverage; mass in the other rooms counts all of both (a lower bound)."""
    total = sum(mass.values()) or 1.0
    d1 = way[first]
    e = mass[first] * (d1 + cover[first] / 2)
    spent = d1 + cover[first]
    if then is not None:
        e += mass[then] * (spent + between + cover[then] / 2)
        spent += between + cover[then]
    e += (total - mass[first] - (mass[then] if then is not None else 0.0)) * spent
    return e / total


def next_room(rooms: list[RoomArea], pose, unknown: np.ndarray, free: np.ndarray, seen: np.ndarray | None,
              dist: np.ndarray, resolution: float, origin, prior_words: tuple[str, ...], cfg: TenConfig,
              exclude: set[str]) -> RoomArea | None:
    """The plan room to cover next, or None when every room is searched, skipped, taken already
    (``exclude``), a hallway, or shows too little unseen floor to be worth the way.

    The room (and the one after it) that minimise the expected metres driven until the target is found
    (``expected_find_distance``): a greedy best-per-metre choice drove past a room it then had to come
    back to (unseen-gen103-medium-02 covered the far kitchen first, the lounge it had passed last).
    """
    rooms = [r for r in rooms if not is_transit(r)]
    stats = {}
    for r in rooms:
        m2, share = r.unseen(unknown, free, seen, resolution, origin)
        area = m2 / share if share > 0 else float(r.inner(unknown.shape, resolution, origin).sum()) * resolution ** 2
        stats[r.id] = (m2, share, area)
    prior = room_priors(rooms, {rid: st[2] for rid, st in stats.items()}, prior_words, cfg)
    open_rooms = [r for r in rooms if not (r.searched or r.skipped or r.id in exclude or
                                           stats[r.id][0] < cfg.room_min_unseen or
                                           stats[r.id][1] <= cfg.room_covered_share)]
    if not open_rooms:
        return None
    mass = {r.id: prior[r.id] * stats[r.id][1] for r in open_rooms}  # the target's chance in unseen floor
    if sum(mass.values()) <= 0.0:
        return None
    way = {r.id: room_distance(r, pose, dist, resolution, origin) + cfg.room_distance_offset for r in open_rooms}
    cover = {r.id: cfg.room_cover_m_per_m2 * stats[r.id][0] for r in open_rooms}
    centre = {r.id: r.polygon.mean(axis=0) for r in open_rooms}

    def cost(r: RoomArea) -> float:
        rest = [s for s in open_rooms if s is not r]
        if not rest:
            return expected_find_distance(r.id, None, mass, way, cover, 0.0)
        return min(expected_find_distance(r.id, s.id, mass, way, cover,
                                          DETOUR * float(np.hypot(*(centre[r.id] - centre[s.id]))))
                   for s in rest)

    return min(open_rooms, key=lambda r: (mass[r.id] <= 0.0, cost(r)))
