"""Room-by-room open search (issue N): unseen floor per metre, hallways passed, coverage kept across steps."""
from __future__ import annotations

import math

import numpy as np

from ten.config import TenConfig
from ten.isom import InterestMap
from ten.room_order import CameraCoverage, next_room, room_priors, room_utility
from ten.rooms import room_from_doc
from ten.search import SearchBehaviour
from tests.test_search_units import K, RES, cam_pose, room_map, view

SHAPE, ORIGIN = (80, 240), (0.0, 0.0)  # 12 m x 4 m at 0.05 m


def _room(rid: str, x0: float, x1: float, door_x: float) -> dict:
    return {"name": rid.replace("_", " "), "id": rid, "polygon": [[x0, 0], [x1, 0], [x1, 4], [x0, 4]],
            "doors": [{"segment": [[door_x, 1.5], [door_x, 2.5]]}]}


def _plan():
    """office | hallway | storage room, 4 m each, doors from the hallway at x = 4 and x = 8."""
    return [room_from_doc(_room(r, x0, x1, d)) for r, x0, x1, d in
            (("office", 0, 4, 4), ("hallway", 4, 8, 4), ("storage_room", 8, 12, 8))]


def _grids(seen_x_below: float | None):
    """All floor free on the lidar map; the camera has covered x < ``seen_x_below`` (None: nothing)."""
    unknown = np.zeros(SHAPE, bool)
    free = np.ones(SHAPE, bool)
    seen = np.zeros(SHAPE, bool)
    if seen_x_below is not None:
        seen[:, : int(seen_x_below / RES)] = True
    return unknown, free, seen


def test_unseen_floor_counts_lidar_unknown_and_frames_missed_but_not_obstacles():
    office = _plan()[0]
    unknown, free, seen = _grids(2.0)
    m2, share = office.unseen(unknown, free, seen, RES, ORIGIN)
    assert 0.4 < share < 0.6 and 5.0 < m2 < 8.0  # the east half of the 4 x 4 m office, less the wall band
    free[:, 40:80] = False  # that half is a known obstacle: not floor
    assert office.unseen(unknown, free, seen, RES, ORIGIN)[0] == 0.0
    assert office.unseen(unknown, np.ones(SHAPE, bool), None, RES, ORIGIN)[1] == 0.0  # no frames: lidar only


def test_next_room_is_the_best_unseen_floor_per_metre_with_the_prior_and_never_a_hallway():
    cfg = TenConfig()
    plan = _plan()
    unknown, free, seen = _grids(None)
    dist = np.full(SHAPE, np.inf, np.float32)
    pose = (5.0, 2.0, 0.0)  # in the hallway, nearer the office's door (x = 4) than the storage room's
    seen[:, :] = False
    r = next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, (), cfg, set())
    assert r.id == "office"  # equal unseen floor: the nearer door
    r = next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, ("storage",), cfg, set())
    assert r.id == "storage_room"  # a box is usually in a storage room: worth the longer way
    seen[:, :160] = True  # office and hallway seen
    assert next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, (), cfg, set()).id == "storage_room"
    assert next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, (), cfg, {"storage_room"}) is None
    plan[2].searched = True
    assert next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, (), cfg, set()) is None
    assert room_utility(0.5, 1.0, 0.0, cfg) > room_utility(0.5, 1.0, 5.0, cfg) > room_utility(0.5, 0.5, 5.0, cfg)


def test_room_priors_put_the_prior_share_on_the_named_rooms_by_floor_area():
    cfg = TenConfig(room_prior_share=0.8)
    office, _, store = _plan()
    p = room_priors([office, store], {"office": 30.0, "storage_room": 10.0}, ("storage",), cfg)
    assert math.isclose(p["storage_room"], 0.8) and math.isclose(p["office"], 0.2)
    p = room_priors([office, store], {"office": 30.0, "storage_room": 10.0}, (), cfg)  # no prior: by area
    assert math.isclose(p["office"], 0.75) and math.isclose(p["storage_room"], 0.25)


def test_errand_steps_share_what_the_camera_covered():
    cfg = TenConfig()
    m = room_map(opening=False)
    free = m.logodds < cfg.free_threshold
    cov = CameraCoverage()
    first = SearchBehaviour({"category": "cup"}, cfg, 0.0, coverage=cov)
    first.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
    n = int(first.isom.seen.sum())
    assert n > 0
    second = SearchBehaviour({"category": "plant"}, cfg, 10.0, coverage=cov)
    second.on_detections([], cam_pose(0.0, 0.0, math.pi), K, 320, free, m.occupied(), RES, m.origin)
    assert second.isom.seen is first.isom.seen and int(second.isom.seen.sum()) > n
    alone = SearchBehaviour({"category": "plant"}, cfg, 10.0)  # no shared coverage: starts blind
    alone.on_detections([], cam_pose(0.0, 0.0, math.pi), K, 320, free, m.occupied(), RES, m.origin)
    assert int(alone.isom.seen.sum()) < int(second.isom.seen.sum())


def test_a_hotspot_wholly_in_view_is_done_one_with_hidden_floor_near_it_is_not():
    cfg = TenConfig()
    m = room_map(opening=False)
    free = m.logodds < cfg.free_threshold
    occ = m.occupied()
    b = SearchBehaviour({"category": "box"}, cfg, 0.0)
    b.isom = InterestMap(m.shape, RES, m.origin)
    r, c = b.isom.cell(1.0, 1.0)
    b.isom.S[r - 4:r + 5, c - 4:c + 5] = 200.0  # an interesting spot at (1, 1)
    dist = np.zeros(m.shape, np.float32)
    cm = view(m).costmap
    assert len(b._hotspots(dist, cm, free, occ)) == 1  # nothing seen around it yet
    b.isom.seen[:] = True
    assert b._hotspots(dist, cm, free, occ) == [] and b.visited_hotspots  # all in view: done


def test_a_room_stood_in_that_the_camera_has_covered_is_searched_although_a_pocket_is_left():
    cfg = TenConfig()
    m = room_map(opening=True)  # the east opening leaves a frontier inside the room
    doc = {"name": "store", "id": "store", "polygon": [[-2, -2], [2.3, -2], [2.3, 2], [-2, 2]]}
    target = {"category": "unicorn", "room_area": doc, "relation": {"type": "in", "anchor": {"category": "store"}}}
    free = m.logodds < cfg.free_threshold
    for covered in (False, True):
        b = SearchBehaviour(target, cfg, 0.0)
        b.need_scan = False
        b.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
        if covered:
            b.isom.seen[:] = True
        v = view(m)
        v.rooms = [room_from_doc(doc)]
        a = b.tick(v)
        if not covered:
            assert a.kind == "goto" and b.current[0] == "room"  # in through the door first
            b.on_sub_done(v, "goto", True)
            b.need_scan = False
            v.now = 2.0
            a = b.tick(v)
        assert b.agenda.rooms[0].searched is covered  # covered (even before going in): done; else its frontier
        assert a.kind == "goto" and b.current[0] == "frontier"


def test_a_room_the_camera_saw_whole_from_outside_is_covered_without_going_in():
    """Room order per room size: a small room seen whole through its door (or before its door was reached)
    is not entered; one not seen yet is."""
    cfg = TenConfig()
    m = room_map(opening=True)
    doc = {"name": "store", "id": "store", "polygon": [[-2, -2], [2.3, -2], [2.3, 2], [-2, 2]]}
    target = {"category": "unicorn", "room_area": doc, "relation": {"type": "in", "anchor": {"category": "store"}}}
    free = m.logodds < cfg.free_threshold
    outside = (2.6, 0.0, math.pi)  # in the opening's mouth, looking in
    for covered in (False, True):
        b = SearchBehaviour(target, cfg, 0.0)
        b.need_scan = False
        b.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
        if covered:
            b.isom.seen[:] = True
        v = view(m, pose=outside)
        v.rooms = [room_from_doc(doc)]
        b.tick(v)
        assert (b.current[0] == "room") is not covered
        assert b.agenda.rooms[0].searched is covered
    # not covered at first: driving to its door, the camera sees it all -> the room sub-goal is dropped
    b = SearchBehaviour(target, cfg, 0.0)
    b.need_scan = False
    b.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
    v = view(m, pose=outside)
    v.rooms = [room_from_doc(doc)]
    b.tick(v)
    assert b.current[0] == "room"
    b.isom.seen[:] = True
    v = view(m, pose=outside, t=1.0 + 2 * cfg.reselect_period, busy="goto")
    v.rooms = [room_from_doc(doc)]
    b.tick(v)
    assert b.agenda.rooms[0].searched and (b.current is None or b.current[0] != "room")


def test_a_room_with_only_gaps_narrower_than_a_chair_left_is_searched_for_a_chair_not_for_a_cup():
    """Sized targets (ten.hiding): strips the lidar never saw, 20 cm wide and 29 % of the floor, cannot hide a
    chair, so the room is done; a cup may be in them, so the search goes on into their frontiers."""
    cfg = TenConfig()
    m = room_map(opening=False)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * RES + m.origin[1], (np.arange(W) + 0.5) * RES + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    for y0 in (-1.6, -1.0, -0.4, 0.2, 0.8, 1.4):
        m.logodds[(Y >= y0) & (Y < y0 + 0.2) & (np.abs(X) < 1.5)] = 0.0  # unknown
    doc = {"name": "store", "id": "store", "polygon": [[-2, -2], [2, -2], [2, 2], [-2, 2]]}
    free = m.logodds < cfg.free_threshold
    for category in ("chair", "cup"):
        target = {"category": category, "room_area": doc, "relation": {"type": "in", "anchor": {"category": "store"}}}
        b = SearchBehaviour(target, cfg, 0.0)
        b.need_scan = False
        b.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
        b.isom.seen[:] = True  # every free cell was in a frame
        v = view(m, pose=(1.8, 0.1, 0.0))
        v.rooms = [room_from_doc(doc)]
        b.tick(v)
        assert b.agenda.rooms[0].searched is (category == "chair")


def test_driving_to_a_frontier_the_search_turns_to_a_room_as_soon_as_the_agenda_names_one():
    """A room sub-goal coming up while a frontier is driven to (the room being covered is done) is taken at
    once, not after the frontier: its last pocket cost ~12 s in nav-apartment-medium-04."""
    cfg = TenConfig()
    m = room_map(opening=True)
    doc = {"name": "store", "id": "store", "polygon": [[-2, -2], [2.3, -2], [2.3, 2], [-2, 2]]}
    target = {"category": "unicorn", "room_area": doc, "relation": {"type": "in", "anchor": {"category": "store"}}}
    free = m.logodds < cfg.free_threshold
    b = SearchBehaviour(target, cfg, 0.0)
    b.need_scan = False
    b.on_detections([], cam_pose(0.0, 0.0, 0.0), K, 320, free, m.occupied(), RES, m.origin)
    v = view(m, pose=(2.6, 0.0, math.pi))
    v.rooms = [room_from_doc(doc)]
    b.tick(v)
    assert b.current[0] == "room" and b.frontier_goals
    b.current = ("frontier", *b.frontier_goals[0])  # as if a frontier (still open) were being driven to
    v.busy, v.now = "goto", 1.0 + cfg.reselect_period
    a = b.tick(v)
    assert a is not None and a.kind == "goto" and b.current[0] == "room"


def test_a_room_on_the_way_is_covered_before_a_bigger_one_beyond_it():
    """Lounge (12 m²) then kitchen (20 m²) east of a covered office: best unseen floor per metre picks the
    kitchen and comes back past the lounge; the expected way until found covers the lounge on the way."""
    cfg = TenConfig()
    plan = [room_from_doc(_room(r, x0, x1, d)) for r, x0, x1, d in
            (("office", 0, 4, 4), ("lounge", 4, 7, 4), ("kitchen", 7, 12, 7))]
    plan[0].searched = True
    unknown, free, seen = _grids(None)
    dist = np.full(SHAPE, np.inf, np.float32)
    pose = (1.0, 2.0, 0.0)
    u = {r.id: room_utility(a / 32.0, 1.0, 1.4 * math.hypot(x - 1.0, 0.0), cfg)
         for r, a, x in ((plan[1], 12.0, 4.0), (plan[2], 20.0, 7.0))}
    assert u["kitchen"] > u["lounge"]  # the greedy choice
    assert next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, (), cfg, set()).id == "lounge"
    # a prior on kitchens for the target outweighs the detour
    assert next_room(plan, pose, unknown, free, seen, dist, RES, ORIGIN, ("kitchen",), cfg, set()).id == "kitchen"
