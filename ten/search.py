"""Search for an object not seen yet: rooms first, surround scans, ISOM hotspots, support tops, frontiers.

Loop: with a floor plan and interest guidance, cover the room the target names (or the rooms where
such a target usually is) first: in through a door, then only that room's frontiers and the sides of
its tables / desks / shelves, until it is *searched* (:mod:`ten.search_places`). Scan in place on
entering a new space when that shows floor no camera frame has covered; pick a sub-goal -- an unvisited
hotspot of the interest map first (``search_guidance="interest"``), else the frontier with the lowest
cost: geodesic distance, minus ``frontier_gain_weight`` x the unknown area it opens onto (both modes;
pockets behind furniture come last), minus ``interest_gain`` x its interest and ``room_weight`` when it
lies among objects of the room the target names (interest mode only), unless a support side to look
at costs less (small targets, interest mode); drive there; repeat. Ends when an object on
/vlm/objects verifies as the target (the node then drives to it), when nothing reachable is left --
frontiers, support sides, plan rooms still mostly unseen behind their doors -- or at
``search_time_limit``.
"""
from __future__ import annotations

import math

import numpy as np

from ten.behaviour import Action, View
from ten.config import TenConfig
from ten.frontiers import Frontier, find_frontiers, geodesic, traversable
from ten.goals import GoalPose
from ten.isom import Hotspot, InterestMap, MaskEvidence
from ten.occluders import Occluders
from ten.relevance import is_match, make_relevance, room_affinity
from ten.room_order import CameraCoverage
from ten.room_search import RoomAgenda
from ten.search_places import RoomsAndSupports
from ten.supports import seen_sides, wants_supports

GUIDANCE = ("interest", "frontier")
LIKELY_ROOM_PULL = 0.5  # room affinity of a frontier in a plan room whose name fits the target (x room_weight m)


def describe_target(target: dict, target_id: str | None = None) -> str:
    """'a blue box' for the words of a reply."""
    cat = target.get("category")
    if not cat:
        return f"object {target_id}" if target_id else "the object"
    words = [*(target.get("attributes") or []), cat]
    art = "an" if words[0][:1] in "aeiou" else "a"
    return f"{art} {' '.join(words)}"


def _known_window(unknown: np.ndarray, cell: tuple[int, int], margin: int) -> tuple[slice, slice]:
    """The bounding box of the known cells and ``cell``, grown by ``margin`` cells (clipped to the grid)."""
    H, W = unknown.shape
    rows = np.flatnonzero(~unknown.all(axis=1))
    cols = np.flatnonzero(~unknown.all(axis=0))
    r_lo, r_hi = min([cell[0], *rows[:1]]), max([cell[0], *rows[-1:]])
    c_lo, c_hi = min([cell[1], *cols[:1]]), max([cell[1], *cols[-1:]])
    return (slice(max(r_lo - margin, 0), min(r_hi + margin + 1, H)),
            slice(max(c_lo - margin, 0), min(c_hi + margin + 1, W)))


def _room_term(xy: tuple[float, float], rooms: np.ndarray, radius: float) -> float:
    """The room affinity (+1 named room, -1 another, +0.5 a likely one) of the remembered object nearest ``xy``
    within ``radius``, 0 when none is near: a frontier inside a room seen to be the wrong one only shows
    more of that room."""
    if not len(rooms):
        return 0.0
    d = np.hypot(rooms[:, 0] - xy[0], rooms[:, 1] - xy[1])
    i = int(np.argmin(d))
    return float(rooms[i, 2]) if d[i] <= radius else 0.0


class SearchBehaviour(RoomsAndSupports):
    """Explores the live map for ``target`` ({category, attributes}); see the module docstring."""

    state_name = "searching"

    @property
    def recovery_tries_field(self) -> str:
        """TenConfig field with the recoveries a sub-goal gets: a frontier is one of many (dropped at once),
        a way into a room is worth the full budget (doors are where the robot gets stuck)."""
        kind = self.current[0] if self.current else None
        return "recovery_tries" if kind == "room" else "search_recovery_tries"

    def __init__(self, target: dict, cfg: TenConfig, start_t: float, target_id: str | None = None,
                 coverage: CameraCoverage | None = None):
        if cfg.search_guidance not in GUIDANCE:
            raise ValueError(f"unknown search_guidance {cfg.search_guidance!r}; choices: {', '.join(GUIDANCE)}")
        self.cfg = cfg
        self.target = dict(target or {})
        self.target_id = target_id
        self.relevance = make_relevance(cfg.relevance_backend, self.target)
        self.t0 = start_t
        self.isom: InterestMap | None = None
        self.coverage = coverage if coverage is not None else CameraCoverage()  # the executor's: shared by steps
        self.prior_words: tuple[str, ...] = ()  # room-name words where such a target usually is (interest mode)
        self.scans: list[tuple[float, float]] = []
        self.visited_hotspots: list[tuple[float, float]] = []
        self.blocked: list[tuple[float, float]] = []  # sub-goals not to pick again: reached or unreachable
        self.n_unreachable = 0  # of those, how many the robot could not get to
        self.need_scan = True
        self.current: tuple[str, float, float] | None = None  # (kind, x, y) of the sub-goal being driven to
        self.current_poi: tuple[float, float] | None = None  # the hotspot centroid behind a hotspot sub-goal
        self.last_select = -1e9
        self.progress = 0.0
        self.n_frontiers = 0
        self.n_hotspots = 0
        self.explored_m2 = 0.0
        self.message = f"searching for {describe_target(self.target, target_id)}"
        self.goals_chosen = {"hotspot": 0, "frontier": 0, "room": 0, "support": 0}
        self.supports = cfg.search_guidance == "interest" and wants_supports(self.target)  # look on furniture
        self.supports_done: set[tuple[str, int]] = set()  # (id, side) of support surfaces looked at / unreachable
        self.current_support: tuple[str, int] | None = None
        self._objects: dict[str, dict] = {}  # the object memory at the last tick
        self.occluders = Occluders()  # its furniture as sight-line blockers for the ISOM
        self._hide_key: tuple | None = None  # (room id, bus time) of the cached hiding places
        self._hide: np.ndarray | None = None
        self.scans_skipped = 0
        self._sides_t = -1e9
        self.frontier_goals: list[tuple[float, float]] = []
        self.agenda: RoomAgenda | None = None  # rooms to cover first (built once the floor plan is known)
        self.current_room: str | None = None  # id of the room a "room" sub-goal enters
        self.last_t: float | None = None

    # ------------------------------------------------------------ perception in
    def on_detections(self, objects: list[dict], t_map_cam: np.ndarray, k: np.ndarray, width: int,
                      free: np.ndarray, occupied: np.ndarray, resolution: float, origin, height: int = 0) -> int:
        """Fold one /vlm/detections frame into the ISOM (``height`` px: the image's, so that floor under the
        picture's bottom edge is not counted as seen); returns cells updated."""
        if self.isom is None or self.isom.S.shape != free.shape:
            c = self.cfg
            self.isom = InterestMap(free.shape, resolution, origin, c.isom_lambda, c.isom_alpha, c.isom_range)
            self.isom.seen = self.coverage.adopt(self.isom.seen)  # what earlier steps' frames covered counts
        masks, best = [], 0.0
        cam = t_map_cam[:3, 3]
        for o in objects:
            if not isinstance(o, dict):
                continue
            s = self.relevance.score(o)
            bbox = o.get("bbox")
            if s <= 0.0:
                continue
            best = max(best, s)
            if not (isinstance(bbox, (list, tuple)) and len(bbox) == 4):
                continue
            pos = o.get("position")
            depth = None
            if isinstance(pos, (list, tuple)) and len(pos) >= 2:
                depth = float(math.hypot(float(pos[0]) - cam[0], float(pos[1]) - cam[1]))
            masks.append(MaskEvidence(float(bbox[0]), float(bbox[2]), s, depth))
        occl = self.occluders.update(self._objects, free.shape, resolution, origin)  # remembered furniture
        return self.isom.update(free, occupied, t_map_cam, k, width, masks, self.cfg.isom_frame_share * best, height,
                                occl)

    # ------------------------------------------------------------ decisions
    def found(self, objects: dict[str, dict], pose) -> str | None:
        """Id of a verified object matching the target (nearest first), or None."""
        if self.target_id and self.target_id in objects:
            return self.target_id
        hits = [o for o in objects.values() if is_match(o, self.target)]
        if not hits:
            return None

        def d(o):
            p = o.get("position") or [0, 0]
            return math.hypot(float(p[0]) - pose[0], float(p[1]) - pose[1])
        return str(min(hits, key=d)["id"])

    def tick(self, v: View) -> Action | None:
        """The next request, or None to keep executing the current sub-step."""
        self._objects = v.objects
        hit = self.found(v.objects, v.pose)
        if hit is not None:
            return Action("found", target_id=hit, message=f"found {hit}")
        self._track_rooms(v)
        if self.supports and v.now - self._sides_t >= 0.3:  # the camera runs at 3 Hz
            self._sides_t = v.now
            self.supports_done.update(seen_sides(v.objects, v.pose, self.supports_done, v.camera))
        elapsed = v.now - self.t0
        self.progress = min(0.99, elapsed / max(self.cfg.search_time_limit, 1e-6))
        if elapsed > self.cfg.search_time_limit:
            return Action("fail", message=f"I searched for {elapsed:.0f} s and did not find "
                                          f"{describe_target(self.target, self.target_id)}")
        if v.busy == "primitive":
            return None
        if v.busy == "goto":
            if v.now - self.last_select < self.cfg.reselect_period:
                return None
            if self.current and self.current[0] == "room" and self._seen_from_outside(v):
                nxt = self._select(v)  # the room showed itself whole on the way to its door: no need to go in
                return self._goto(nxt) if nxt is not None else None
            if self.current and self.current[0] in ("room", "support"):  # those are driven to the end
                return None
            nxt = self._select(v)
            if nxt is None or self.current is None:
                return None
            kind, x, y = nxt[:3]
            if kind == "hotspot" and self.current[0] == "frontier":
                return self._goto(nxt)  # interest pulls before plain frontiers
            if kind == "room" and self.current[0] == "frontier":
                return self._goto(nxt)  # the room being covered is done: on to the next, not its last pocket
            if self.current[0] == "frontier" and not any(
                    math.hypot(fx - self.current[1], fy - self.current[2]) < 0.8 for fx, fy in self.frontier_goals):
                return self._goto(nxt)  # the frontier being driven to is explored already
            return None
        if self.need_scan and not self._scan_pays(v):
            self.need_scan = False  # the camera has seen (nearly) all floor in sight from here already
            self.scans_skipped += 1
        if self.need_scan:
            self.need_scan = False
            self.scans.append((v.pose[0], v.pose[1]))
            self.message = f"looking around for {describe_target(self.target, self.target_id)}"
            return Action("rotate", amount=2 * math.pi, message=self.message)
        nxt = self._select(v)
        if nxt is None:
            n = self.n_unreachable
            where = (f"all of the floor I could get to ({n} place{'s' if n > 1 else ''} I could not reach)"
                     if n else "the whole floor")
            done = [r.name for r in (self.agenda.rooms if self.agenda else []) if r.searched]
            if done:  # "I searched the kitchen and the whole floor ..."
                where = f"the {' and the '.join(done)} and {where}"
            return Action("fail", message=f"I searched {where} and did not find "
                                          f"{describe_target(self.target, self.target_id)}")
        return self._goto(nxt)

    def on_sub_done(self, v: View, kind: str, ok: bool, why: str = "") -> None:
        """A sub-step finished: mark visits, schedule a scan in a new space, or blacklist an unreachable goal."""
        if kind != "goto" or self.current is None:
            return
        what, x, y = self.current
        poi = self.current_poi or (x, y)
        self.current = None
        if what == "support":
            self.supports_done.add(self.current_support)
            if not ok:
                self.n_unreachable += 1
            return
        if what == "room":
            if ok:
                self.agenda.entered.add(self.current_room)
                for r in self.agenda.rooms:  # got into a room skipped earlier: cover it now
                    if r.id == self.current_room:
                        r.skipped = False
                self.need_scan = True
            else:
                self.agenda.failed.append((x, y))
                self.n_unreachable += 1
            return
        if not ok:
            self.blocked.append((x, y))
            self.n_unreachable += 1
            if what == "hotspot":
                self.visited_hotspots.append(poi)
            return
        if what == "hotspot":
            self.visited_hotspots.append(poi)
            self.need_scan = True
            return
        self.blocked.append((x, y))  # reached: what is still unknown there cannot be seen from it
        if all(math.hypot(v.pose[0] - sx, v.pose[1] - sy) > self.cfg.scan_spacing for sx, sy in self.scans):
            self.need_scan = True

    def status_extra(self) -> dict:
        out = {"explored_m2": round(self.explored_m2, 1), "frontiers": self.n_frontiers,
               "hotspots": self.n_hotspots, "guidance": self.cfg.search_guidance,
               "goal": None if self.current is None else [self.current[0], round(self.current[1], 2),
                                                          round(self.current[2], 2)]}
        if self.agenda is not None:
            out["rooms"] = self.agenda.status()
        out["scans"] = {"made": len(self.scans), "skipped": self.scans_skipped}
        return {"search": out}

    def _goto(self, nxt) -> Action:
        kind, x, y, yaw, poi = nxt
        self.current = (kind, x, y)
        self.current_poi = poi
        self.goals_chosen[kind] += 1
        desc = describe_target(self.target, self.target_id)
        room = next((r.name for r in (self.agenda.plan + self.agenda.rooms if self.agenda else [])
                     if r.id == self.current_room), self.current_room)
        self.message = (f"searching for {desc}: heading to a promising spot" if kind == "hotspot"
                        else f"searching for {desc}: going into the {room}" if kind == "room"
                        else f"searching for {desc}: looking at the {self._label(self.current_support)}"
                        if kind == "support"
                        else f"searching for {desc}: exploring ({self.n_frontiers} frontiers, "
                             f"{self.explored_m2:.0f} m² seen)")
        return Action("goto", goal=GoalPose(x, y, yaw, kind="pose"), message=self.message)

    def _select(self, v: View):
        """(kind, x, y, yaw) of the best sub-goal, or None when nothing reachable is left."""
        self.last_select = v.now
        self._objects = v.objects
        cm, m = v.costmap, v.map
        free, unknown = v.free(), m.unknown()
        self.explored_m2 = float(free.sum()) * m.resolution ** 2
        start = v.robot_cell()
        if not cm.inside(*start):
            return None
        # everything below happens in the known part of the map (+ a margin): a fraction of the fixed grid
        c = self.cfg
        sl = _known_window(unknown, start, margin=int(math.ceil(c.frontier_gain_radius / m.resolution)) + 4)
        r0, c0 = sl[0].start, sl[1].start
        origin = (m.origin[0] + c0 * m.resolution, m.origin[1] + r0 * m.resolution)
        start_w = (start[0] - r0, start[1] - c0)
        dist_w = geodesic(traversable(cm.weights[sl], unknown[sl], start_w), start_w, m.resolution)
        fronts = find_frontiers(free[sl], unknown[sl], dist_w, m.resolution, origin, c.frontier_min_size,
                                c.frontier_reach, self.blocked, gain_radius=c.frontier_gain_radius)
        for f in fronts:  # back to whole-map cells
            f.cells = f.cells + np.array([r0, c0])
            f.goal_cell = (f.goal_cell[0] + r0, f.goal_cell[1] + c0)
        dist = np.full(unknown.shape, np.inf, np.float32)
        dist[sl] = dist_w
        self.n_frontiers = len(fronts)
        self.frontier_goals = [f.goal_xy(m.resolution, m.origin) for f in fronts]
        goal, fronts = self._room_goal(v, fronts, unknown, dist)
        if goal is not None:
            return goal
        done = [r for r in (self.agenda.rooms if self.agenda is not None else []) if r.searched]
        if done:  # no re-visits: pockets left in a searched room come only when nothing else is
            fronts = [f for f in fronts if not any(r.contains(*f.centroid) for r in done)] or fronts
        covering = self.agenda.current if self.agenda is not None else None
        hotspot = None
        if c.search_guidance == "interest" and self.isom is not None:
            hs = [h for h in self._hotspots(dist, cm, free, m.occupied())
                  if covering is None or covering.contains(h[0].x, h[0].y)]
            self.n_hotspots = len(hs)
            if hs:
                h, cell = hs[0]
                x, y = cm.cell_to_world(*cell)
                hotspot = ("hotspot", float(x), float(y), math.atan2(h.y - float(y), h.x - float(x)), (h.x, h.y))
                if not self.supports:
                    return hotspot
            rooms = self._room_marks(v)
            for f in fronts:
                f.interest = self.isom.mean_around(f.centroid[0], f.centroid[1], 1.5)
                f.room = _room_term(f.centroid, rooms, c.room_radius)
                if f.room == 0.0 and self.agenda is not None and self.agenda.likely_at(*f.centroid):
                    f.room = LIKELY_ROOM_PULL  # in a room where such a target usually is (plan names, no objects yet)

        # nearest first, but a frontier opening onto much unknown space (a doorway, a corridor) is worth a
        # detour over a pocket behind furniture; with interest guidance interesting ones are worth more still
        def fcost(f: Frontier) -> float:
            return (f.distance - c.frontier_gain_weight * min(f.gain, c.frontier_gain_cap)
                    - c.interest_gain * f.interest - c.room_weight * f.room)
        big = sorted([f for f in fronts if f.gain >= c.frontier_min_gain] or fronts, key=fcost)
        # a small target: a table / desk / shelf side to look at first when it costs less than the best
        # frontier (in the room being covered, if any); then a hotspot
        look = self._support_first(v, dist, fcost(big[0]) if big else None,
                                   covering.contains if covering is not None else None)
        if look is not None:
            return look
        if hotspot is not None:
            return hotspot
        if not big:
            return self._support_goal(v, dist) or self._unseen_room(v, unknown)
        f: Frontier = big[0]
        x, y = f.goal_xy(m.resolution, m.origin)
        yaw = math.atan2(f.centroid[1] - y, f.centroid[0] - x) if math.hypot(f.centroid[1] - y, f.centroid[0] - x) > 0.05 \
            else math.atan2(y - v.pose[1], x - v.pose[0])
        return ("frontier", x, y, yaw, (x, y))

    def _label(self, key: tuple[str, int] | None) -> str:
        return str((self._objects.get(key[0] if key else None) or {}).get("label") or "furniture")

    def _room_marks(self, v: View) -> np.ndarray:
        """(n, 3) rows x, y, affinity for remembered objects whose room tells where the target is: +1 in the
        room the target names, -1 in another, +0.5 in a room where such a target usually is, -0.3 in one where it rarely is."""
        rows = []
        for o in v.objects.values():
            a = room_affinity(o, self.target) if isinstance(o, dict) else 0.0
            p = o.get("position") if a else None
            if isinstance(p, (list, tuple)) and len(p) >= 2:
                rows.append((float(p[0]), float(p[1]), a))
        return np.array(rows, float).reshape(-1, 3)

    def _hotspots(self, dist: np.ndarray, cm, free: np.ndarray, occ: np.ndarray) -> list[tuple[Hotspot, tuple[int, int]]]:
        """Hotspots worth a visit, strongest first, each with the reachable cell nearest it: not near one visited,
        and with floor near it no frame has covered yet (a hotspot wholly in view has shown all it can)."""
        c = self.cfg
        out = []
        for h in self.isom.hotspots(c.hotspot_sigma, c.hotspot_top_p, c.hotspot_gamma, c.hotspot_min_score):
            if any(math.hypot(h.x - x, h.y - y) < c.hotspot_visited_radius for x, y in self.visited_hotspots + self.blocked):
                continue
            if self.isom.unseen_around(free, occ, h.x, h.y, c.hotspot_visited_radius) < c.hotspot_min_unseen:
                self.visited_hotspots.append((h.x, h.y))
                continue
            r, col = cm.world_to_cell(h.x, h.y)
            k = int(1.0 / cm.resolution)
            sl = (slice(max(r - k, 0), r + k + 1), slice(max(col - k, 0), col + k + 1))
            sub = np.isfinite(dist[sl])
            if not sub.any():
                continue
            cand = np.argwhere(sub) + np.array([sl[0].start, sl[1].start])
            j = int(np.argmin((cand[:, 0] - r) ** 2 + (cand[:, 1] - col) ** 2))
            out.append((h, (int(cand[j, 0]), int(cand[j, 1]))))
        return out
