"""The room and furniture side of the search (a mixin of :class:`ten.search.SearchBehaviour`).

Which room to cover first and how to get in (:mod:`ten.room_search`), which support surfaces to look at
(:mod:`ten.supports`), and whether a look-around would show anything new.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy import ndimage

from ten.behaviour import View
from ten.frontiers import Frontier
from ten.hiding import DEFAULT_HALF, half_width, hiding_places
from ten.relevance import CO_OCCURRENCE, ROOM_PRIOR, canonical
from ten.room_order import next_room
from ten.room_search import UNSEEN_ROOM, RoomAgenda
from ten.supports import support_goals


class RoomsAndSupports:
    """Needs from the behaviour: cfg, target, agenda, current_room, current_support, supports, supports_done,
    isom, last_t, prior_words, _hide_key / _hide (the hiding-places cache)."""

    def _track_rooms(self, v: View) -> None:
        """Build the room agenda once a floor plan (or the directive's room) is known; account time in rooms."""
        if self.agenda is None and (v.rooms or self.target.get("room_area")):
            plan = [replace(r, searched=False, skipped=False) for r in v.rooms]  # this search's own flags
            prior = ()
            if self.cfg.search_guidance == "interest":
                prior = ROOM_PRIOR.get(canonical(self.target.get("category")), ())
                self.prior_words = prior
                self.agenda = RoomAgenda.build(self.target, plan, prior, v.pose)
            else:  # the ablation: no room words, no priors; the plan's doors still lead into unseen rooms
                self.agenda = RoomAgenda([], plan, False)
        if self.agenda is not None and self.last_t is not None:
            self.agenda.tick(v.pose, v.now - self.last_t)
        self.last_t = v.now

    def _room_goal(self, v: View, fronts: list[Frontier], unknown: np.ndarray, dist: np.ndarray):
        """(sub-goal, frontiers): a door entry of the agenda room not stood in yet, else the frontiers narrowed
        to that room; rooms with no frontier left become searched. No agenda room left: (None, fronts)."""
        a, m = self.agenda, v.map
        while a is not None:
            if a.current is None:
                retry = self._named_retry(v)
                if retry is not None:
                    return retry, fronts
                if not self._add_next_room(v, unknown, dist):
                    break
            r = a.current
            if r.id not in a.entered and self._room_covered(v, r, unknown):
                a.entered.add(r.id)  # seen whole already (from its door, over furniture): nothing to go in for
            if r.id not in a.entered:
                e = a.entry(r, v.pose, v.costmap.is_free)
                if e is not None:
                    self.current_room = r.id
                    return ("room", e[0], e[1], e[2], (e[0], e[1])), fronts
                a.entered.add(r.id)  # no door it can reach: cover it from its frontiers
            if self._room_covered(v, r, unknown):  # stood in, the camera has seen nearly all of its floor
                look = self._support_goal(v, dist, r.contains)  # (a small target: table tops still to look at)
                if look is not None:
                    return look, fronts
                r.searched = True  # what is left are pockets behind furniture
                continue
            inside = self._may_hide(v, r, unknown, a.in_room(r, fronts, unknown.shape, m.resolution, m.origin))
            if inside:
                return None, inside
            look = self._support_goal(v, dist, r.contains)
            if look is not None:
                return look, fronts
            if r.unknown_share(unknown, m.resolution, m.origin) > UNSEEN_ROOM:
                r.skipped = True  # could not get in nor see it: not searched (an open search may come back)
            else:
                r.searched = True
        return None, fronts

    def _seen(self) -> np.ndarray | None:
        return self.isom.seen if self.isom is not None else None

    def _room_covered(self, v: View, r, unknown: np.ndarray) -> bool:
        """Interest mode: a room whose floor the camera has (nearly) all seen, from inside or from its door (a
        small room seen whole from the doorway is covered without going in); for a sized target (a chair),
        the share of floor where it could still hide (:mod:`ten.hiding`)."""
        if self.cfg.search_guidance != "interest" or self.isom is None or self.isom.seen.shape != unknown.shape:
            return False
        hide = self._hiding(v, r, unknown)
        if hide is not None:
            m = v.map
            inner = r.inner(unknown.shape, m.resolution, m.origin)
            n = int((inner & (unknown | v.free())).sum())
            return n == 0 or float((hide & inner).sum()) / n <= self.cfg.room_covered_share
        _, share = r.unseen(unknown, v.free(), self._seen(), v.map.resolution, v.map.origin)
        return share <= self.cfg.room_covered_share

    def _hiding(self, v: View, r, unknown: np.ndarray) -> np.ndarray | None:
        """Cells of room ``r`` where a sized target could still be hiding (cached per room and tick); None
        for a target that may be as small as a cup (then unseen floor is what counts)."""
        cat = self.target.get("category")
        if half_width(cat) <= DEFAULT_HALF or self.isom is None or self.isom.seen.shape != unknown.shape:
            return None
        key = (r.id, v.now)
        if self._hide_key != key:
            m = v.map
            self._hide_key = key
            self._hide = hiding_places(r.mask(unknown.shape, m.resolution, m.origin), unknown, v.free(),
                                       self._seen(), v.objects, cat, m.resolution, m.origin)
        return self._hide

    def _may_hide(self, v: View, r, unknown: np.ndarray, fronts: list[Frontier]) -> list[Frontier]:
        """The room's frontiers that lead toward floor wide enough to hide the target (all of them for a
        target that may be as small as a cup)."""
        hide = self._hiding(v, r, unknown) if fronts else None
        if hide is None:
            return fronts
        k = int(half_width(self.target.get("category")) / v.map.resolution) + 4  # erosion depth + a margin
        near = ndimage.binary_dilation(hide, iterations=k)
        return [f for f in fronts if near[f.cells[:, 0], f.cells[:, 1]].any()]

    def _seen_from_outside(self, v: View) -> bool:
        """Driving to the door of the room being covered, the camera has already seen (nearly) all its floor."""
        a = self.agenda
        r = a.current if a is not None else None
        if r is None or r.id != self.current_room or r.id in a.entered:
            return False
        self.last_select = v.now
        return self._room_covered(v, r, v.map.unknown())

    def _room_order(self) -> bool:
        c = self.cfg
        return bool(c.room_order and c.search_guidance == "interest" and self.agenda and self.agenda.plan)

    def _named_retry(self, v: View):
        """Room order on: the named room, skipped when its door failed once, gets a second try before others."""
        a = self.agenda
        if not (self._room_order() and a.named and a.rooms) or not a.rooms[0].skipped or a.rooms[0].searched:
            return None
        r = a.rooms[0]
        e = a.entry(r, v.pose, v.costmap.is_free, max_failures=2)
        if e is None:
            return None
        self.current_room = r.id
        return ("room", e[0], e[1], e[2], (e[0], e[1]))

    def _add_next_room(self, v: View, unknown: np.ndarray, dist: np.ndarray) -> bool:
        """Room-by-room open search (interest mode, ``room_order``): put the plan room with the most unseen
        floor per metre on the agenda (:func:`ten.room_order.next_room`); False when none is worth it."""
        a, c = self.agenda, self.cfg
        if not self._room_order():
            return False
        r = next_room(a.plan, v.pose, unknown, v.free(), self._seen(), dist, v.map.resolution, v.map.origin,
                      self.prior_words, c, {x.id for x in a.rooms})
        if r is None:
            return False
        a.rooms.append(r)
        return True

    def _support_goal(self, v: View, dist: np.ndarray, inside=None):
        """A pose that sees the top of the nearest support surface not looked at yet (small targets only)."""
        if not self.supports:
            return None
        goals = support_goals(v.objects, v.costmap, dist, self.supports_done, v.camera, inside)
        if not goals:
            return None
        key, (x, y, yaw, _) = goals[0]
        self.current_support = key
        return ("support", x, y, yaw, (x, y))

    def _support_first(self, v: View, dist: np.ndarray, best_cost: float | None, inside=None):
        """The support side to look at (standing ``inside`` an area, if given) when it costs less than the best
        frontier (any, when ``best_cost`` is None): geodesic distance less ``support_bonus`` and
        ``interest_gain`` x how often the target stands on such a thing."""
        if not self.supports:
            return None
        goals = support_goals(v.objects, v.costmap, dist, self.supports_done, v.camera, inside)
        if not goals:
            return None
        c, cat = self.cfg, canonical(self.target.get("category"))

        def cost(g):
            label = canonical((v.objects.get(g[0][0]) or {}).get("label"))
            return g[1][3] - c.support_bonus - c.interest_gain * CO_OCCURRENCE.get(cat, {}).get(label, 0.0)
        key, (x, y, yaw, _) = g = min(goals, key=cost)
        if best_cost is not None and cost(g) >= best_cost:
            return None
        self.current_support = key
        return ("support", x, y, yaw, (x, y))

    def _unseen_room(self, v: View, unknown: np.ndarray):
        """The door entry of the nearest plan room still mostly unseen (nothing else is left to explore)."""
        if self.agenda is None:
            return None
        for r in self.agenda.unseen_rooms(unknown, v.map.resolution, v.map.origin, v.pose):
            e = self.agenda.entry(r, v.pose, v.costmap.is_free, max_failures=2)  # a second try from elsewhere
            if e is not None:
                self.current_room = r.id
                return ("room", e[0], e[1], e[2], (e[0], e[1]))
            self.agenda.entered.add(r.id)
        return None

    # ------------------------------------------------------------ internals
    def _scan_pays(self, v: View) -> bool:
        """A look-around adds at least ``scan_min_unseen`` m² of floor in sight no camera frame has covered
        (always True before the first frame: nothing is known to be seen)."""
        if self.isom is None or self.isom.S.shape != v.map.shape:
            return True
        c = self.cfg
        occ = v.map.occupied()
        return self.isom.unseen_around(v.free(), occ, v.pose[0], v.pose[1], c.scan_unseen_radius,
                                       self.isom.near_range) >= c.scan_min_unseen

