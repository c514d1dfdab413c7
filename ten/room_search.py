"""Which rooms a search covers first, and how it gets into them (used by :mod:`ten.search`).

Agenda: the room the target names (rooms where such a target usually is, by name, only pull frontiers:
a hard visiting order cost more than it gained where things are misplaced). The robot drives to a point just inside one of the room's doors (the planner crosses unknown
space optimistically, so a room behind an open door is reachable before it is mapped), looks around,
then takes only frontiers inside the room until none is left: the room is then *searched*. After the
agenda, the open search runs; when it has nothing left, rooms of the plan still mostly unseen are
entered through their doors before the search gives up.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ten.frontiers import Frontier
from ten.rooms import RoomArea, likely_rooms, room_from_doc, room_words

UNSEEN_ROOM = 0.3  # share of a room's interior never seen above which an open search still enters it
ROOM_PAD = 0.4     # m, a frontier this far outside the outline (in a doorway) still belongs to the room
ENTRY_DEPTHS = (0.7, 1.0, 1.4, 1.8)  # m inside a door tried in turn for a spot the robot may stand on


def named_room(target: dict, plan: list[RoomArea]) -> RoomArea | None:
    """The room the target names: the directive's ``room_area`` (matched to the plan by id for its doors),
    else a plan room whose words contain the relation 'in' anchor's words."""
    doc = target.get("room_area")
    if isinstance(doc, dict):
        rid = str(doc.get("id") or doc.get("name") or "")
        for r in plan:
            if r.id == rid:
                return r
        return room_from_doc(doc)
    rel = target.get("relation") or {}
    if rel.get("type") != "in":
        return None
    want = set(str((rel.get("anchor") or {}).get("category") or "").replace("_", " ").lower().split())
    hits = [r for r in plan if want and want <= set(room_words(r).split())]
    return hits[0] if len(hits) == 1 else None


class RoomAgenda:
    """The ordered rooms to cover before the open search, and which door entries failed."""

    def __init__(self, rooms: list[RoomArea], plan: list[RoomArea], named: bool,
                 likely: list[RoomArea] | None = None):
        self.rooms = rooms
        self.plan = plan
        self.likely = likely or []     # rooms where such a target usually is: a soft pull on frontiers only
        self.named = named             # the target names the first room ("in the R"): it decides relevance
        self.entered: set[str] = set()  # ids of rooms the robot stood in (or gave up entering)
        self.failed: list[tuple[float, float]] = []  # entry points the robot could not reach
        self.time_in: float = 0.0       # s spent inside the current agenda room
        self.time_out: float = 0.0      # s spent elsewhere while the agenda had a room left

    @classmethod
    def build(cls, target: dict, plan: list[RoomArea], prior_words: tuple[str, ...],
              pose: tuple[float, float, float]) -> "RoomAgenda":
        r = named_room(target, plan)
        if r is not None:
            return cls([r], plan, True)
        return cls([], plan, False, likely_rooms(plan, prior_words, pose[:2]) if prior_words else [])

    def likely_at(self, x: float, y: float) -> bool:
        """(x, y) lies in a room where the target usually is."""
        return any(r.contains(x, y) for r in self.likely)

    @property
    def current(self) -> RoomArea | None:
        """The first agenda room not searched yet."""
        return next((r for r in self.rooms if not (r.searched or r.skipped)), None)

    def tick(self, pose, dt: float) -> None:
        """Account time inside / outside the room being covered; a room stood in counts as entered."""
        r = self.current
        if r is None:
            return
        if r.contains(pose[0], pose[1]):
            self.entered.add(r.id)
            self.time_in += dt
        else:
            self.time_out += dt

    def entry(self, r: RoomArea, pose, ok=None, max_failures: int = 1) -> tuple[float, float, float] | None:
        """The nearest entry point of ``r`` that failed fewer than ``max_failures`` times, or None. With
        ``ok(x, y)`` (the robot may stand there), a door's point moves deeper into the room while it is not
        ok (furniture by the door)."""
        cands = []
        for i in range(len(r.doors)):
            first = r.door_entry(i)
            if first is None:
                continue
            # deeper points only where the room goes on that far (one per door and depth: a narrow hallway
            # has fewer deep points than doors, which once threw IndexError out of a search)
            pts = [first] + [p for p in (r.door_entry(i, d) for d in ENTRY_DEPTHS[1:]) if p is not None]
            cands.append(next((p for p in pts if ok(p[0], p[1])), first) if ok is not None else first)
        if not cands:
            cands = r.entry_points()  # no usable door: the outline's centre
        cands = [e for e in cands
                 if sum(math.hypot(e[0] - fx, e[1] - fy) <= 0.3 for fx, fy in self.failed) < max_failures]
        if not cands:
            return None
        return min(cands, key=lambda e: math.hypot(e[0] - pose[0], e[1] - pose[1]))

    def in_room(self, r: RoomArea, fronts: list[Frontier], shape, resolution, origin) -> list[Frontier]:
        """Frontiers whose cells touch the room (outline grown by ``ROOM_PAD``: doorways count) and whose goal
        cell lies there too: one reached from the far side of the room's wall shows another room."""
        k = max(1, int(round(ROOM_PAD / resolution)))
        m = ndimage.binary_dilation(r.mask(shape, resolution, origin), iterations=k)
        return [f for f in fronts if m[f.cells[:, 0], f.cells[:, 1]].any() and m[f.goal_cell[0], f.goal_cell[1]]]

    def unseen_rooms(self, unknown: np.ndarray, resolution, origin, pose) -> list[RoomArea]:
        """Plan rooms mostly unseen and not entered, nearest first: what an open search still owes."""
        out = {r.id: r for r in self.rooms + self.plan if (r.id not in self.entered or r.skipped) and not r.searched
               and r.unknown_share(unknown, resolution, origin) > UNSEEN_ROOM}.values()
        named = {r.id for r in self.rooms}  # the room the target names, skipped earlier, comes first
        return sorted(out, key=lambda r: (r.id not in named,
                                          math.hypot(r.centre()[0] - pose[0], r.centre()[1] - pose[1])))

    def status(self) -> dict:
        r = self.current
        total = self.time_in + self.time_out
        return {"room": None if r is None else r.id, "named": self.named,
                "searched": sorted({x.id for x in self.plan + self.rooms if x.searched}),
                "outside_share": round(self.time_out / total, 3) if total > 0 else None}
