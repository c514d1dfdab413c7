"""Search for unseen objects: frontiers, geodesic reach, the ISOM (Hi-Nav Eq. 1), hotspots, relevance, decisions."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ten.behaviour import View
from ten.config import TenConfig
from ten.costmap import build_costmap
from ten.frontiers import find_frontiers, frontier_mask, geodesic, reachable, traversable
from ten.isom import InterestMap, MaskEvidence
from ten.mapping import OccupancyMap
from ten.relevance import Relevance, is_match, make_relevance
from ten.search import SearchBehaviour
from ten.tasks import task_from_directive

RES = 0.05
K = np.array([[250.0, 0, 159.5], [0, 250.0, 119.5], [0, 0, 1]])


def room_map(opening: bool) -> OccupancyMap:
    """A 4 m x 4 m known room (walls), optionally with a 1 m gap in the east wall onto unknown space."""
    m = OccupancyMap(TenConfig(), center=(0.0, 0.0), size=12.0)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * RES + m.origin[1], (np.arange(W) + 0.5) * RES + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    inside = (np.abs(X) < 2.0) & (np.abs(Y) < 2.0)
    wall = ((np.abs(X) < 2.1) & (np.abs(Y) < 2.1)) & ~inside
    if opening:
        wall &= ~((X > 1.9) & (np.abs(Y) < 0.5))
        inside |= (X >= 1.9) & (X < 2.2) & (np.abs(Y) < 0.5)
    m.logodds[:] = 0.0
    m.logodds[inside] = -3.0
    m.logodds[wall] = 3.0
    return m


def view(m: OccupancyMap, pose=(0.0, 0.0, 0.0), objects=None, t=1.0, busy=None) -> View:
    cm = build_costmap(m.occupied(), m.resolution, m.origin, m.cfg, m.unknown())
    return View(t, pose, m, cm, objects or {}, busy)


def cam_pose(x, y, yaw, z=0.4) -> np.ndarray:
    """T_map_cam of an optical camera (z forward) looking along yaw."""
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    right = np.array([math.sin(yaw), -math.cos(yaw), 0.0])
    down = np.array([0.0, 0.0, -1.0])
    T = np.eye(4)
    T[:3, :3] = np.stack([right, down, fwd], axis=1)
    T[:3, 3] = (x, y, z)
    return T


def test_frontier_only_at_the_opening_and_none_in_a_closed_room():
    cfg = TenConfig()
    for opening in (True, False):
        m = room_map(opening)
        free, unknown = m.logodds < cfg.free_threshold, m.unknown()
        start = m.origin and (int(-m.origin[1] / RES), int(-m.origin[0] / RES))
        cm = build_costmap(m.occupied(), RES, m.origin, cfg, unknown)
        dist = geodesic(traversable(cm.weights, unknown, start), start, RES)
        fr = find_frontiers(free, unknown, dist, RES, m.origin, cfg.frontier_min_size)
        if opening:
            assert len(fr) == 1 and fr[0].centroid[0] > 1.9 and abs(fr[0].centroid[1]) < 0.3
            assert 1.5 < fr[0].distance < 2.6
        else:
            assert fr == [] and not frontier_mask(free, unknown).any()


def test_geodesic_goes_around_a_wall():
    p = np.ones((60, 60), bool)
    p[10:60, 30] = False  # wall with a gap at the top
    d = geodesic(p, (55, 20), 0.05)
    straight = 0.05 * 20
    assert d[55, 40] > straight + 2.0  # must go round through row < 10
    p[:, 30] = False
    assert not np.isfinite(geodesic(p, (55, 20), 0.05)[55, 40])


def test_reachable_is_exactly_the_finite_set_of_geodesic():
    """The component label must match Dijkstra's reach: no corner cutting between diagonal walls."""
    rng = np.random.default_rng(3)
    for _ in range(10):
        p = rng.random((60, 80)) < 0.6
        assert np.array_equal(reachable(p, (30, 40)), np.isfinite(geodesic(p, (30, 40), 0.05)))
    p = np.zeros((5, 5), bool)
    p[1, 1] = p[2, 2] = True  # touching only at a corner
    r = reachable(p, (1, 1))
    assert r[1, 1] and not r[2, 2]
    with pytest.raises(ValueError):
        reachable(p, (9, 9))


def test_isom_projects_a_mask_through_k_with_visibility_and_edge_weights():
    cfg = TenConfig()
    m = OccupancyMap(cfg, center=(0.0, 0.0), size=12.0)
    m.logodds[:] = -3.0  # all free
    occ = np.zeros(m.shape, bool)
    # a wall across y in [1.0, 3.0] at x = 2.0 hides what is behind it
    r0, r1 = int((1.0 - m.origin[1]) / RES), int((3.0 - m.origin[1]) / RES)
    c = int((2.0 - m.origin[0]) / RES)
    occ[r0:r1, c] = True
    free = (m.logodds < cfg.free_threshold) & ~occ
    isom = InterestMap(m.shape, RES, m.origin, max_range=5.0)
    T = cam_pose(0.0, 0.0, 0.0)  # looking along +x; image column u grows to the right (-y)
    n = isom.update(free, occ, T, K, 320, [MaskEvidence(0.0, 159.0, 1.0, None)], frame_score=0.1)
    assert n > 0
    def S(x, y):
        return isom.S[isom.cell(x, y)]
    left_mid = S(3.0, 0.5)           # inside the mask (left half of the image = +y)
    right_mid = S(3.0, -0.5)         # outside: frame score only
    assert left_mid > 3 * right_mid > 0
    assert S(3.0, 2.0) == 0.0        # behind the wall: occluded, untouched
    assert S(-1.0, 0.0) == 0.0       # behind the camera
    # edge down-weighting: the same mask score counts less near the image edge
    centre, edge = S(4.0, -0.05), S(4.0, -2.2)
    assert centre > edge > 0
    # Eq. 1 fusion: a second identical frame moves S halfway further to λ s w
    before = S(3.0, 0.5)
    isom.update(free, occ, T, K, 320, [MaskEvidence(0.0, 159.0, 1.0, None)], frame_score=0.1)
    assert S(3.0, 0.5) > before and S(3.0, 0.5) <= 255.0


def test_hotspots_weighted_centroid_prefers_the_stronger_region():
    isom = InterestMap((100, 100), RES, (0.0, 0.0))
    isom.S[20:30, 20:30] = 200.0
    isom.S[70:74, 70:74] = 90.0
    isom.S[50, 50] = 5.0
    hs = isom.hotspots(sigma=1.0, top_p=0.5, gamma=2.0, min_score=40.0)
    assert hs and abs(hs[0].x - 1.25) < 0.1 and abs(hs[0].y - 1.25) < 0.1
    assert all(h.weight <= hs[0].weight for h in hs)
    assert InterestMap((10, 10), RES, (0, 0)).hotspots() == []


def test_relevance_exact_related_unrelated():
    r = make_relevance("prior", {"category": "box", "attributes": ["blue"]})
    assert r.score({"label": "box", "attributes": ["blue"], "confidence": 0.9}) == 1.0
    assert 0 < r.score({"label": "box", "attributes": ["red"]}) < 0.5
    assert 0.2 < r.score({"label": "shelf", "confidence": 1.0}) < 1.0
    assert r.score({"label": "sofa"}) == 0.0
    assert is_match({"label": "crate", "attributes": ["blue", "metal"]}, {"category": "box", "attributes": ["blue"]})
    assert not is_match({"label": "box", "attributes": ["blue"], "uncertain": True}, {"category": "box"})
    assert not is_match({"label": "box", "attributes": ["red"]}, {"category": "box", "attributes": ["blue"]})
    # one spelling per word on both sides; a relative size is never a listed attribute
    assert is_match({"label": "door", "attributes": ["wooden"]}, {"category": "door", "attributes": ["wood"]})
    assert is_match({"label": "cabinet", "attributes": ["steel"]}, {"category": "cabinet", "attributes": ["metallic"]})
    assert is_match({"label": "box", "attributes": ["gray"]}, {"category": "box", "attributes": ["big", "grey"]})
    assert not is_match({"label": "door", "attributes": ["white"]}, {"category": "door", "attributes": ["wood"]})
    with pytest.raises(ValueError, match="choices: minilm, prior"):
        make_relevance("nope", {"category": "box"})
    assert isinstance(r, Relevance)


def test_search_ends_when_the_floor_is_explored_and_reports_nothing_found():
    cfg = TenConfig()
    m = room_map(opening=False)
    b = SearchBehaviour({"category": "box", "attributes": ["blue"]}, cfg, 0.0)
    a = b.tick(view(m))
    assert a.kind == "rotate" and abs(a.amount - 2 * math.pi) < 1e-6  # surround scan first
    a = b.tick(view(m))
    assert a.kind == "fail" and a.message == "I searched the whole floor and did not find a blue box"


def test_search_goes_to_frontier_then_hands_over_a_verified_object():
    cfg = TenConfig(search_guidance="frontier")
    m = room_map(opening=True)
    b = SearchBehaviour({"category": "box", "attributes": ["blue"]}, cfg, 0.0)
    b.need_scan = False
    a = b.tick(view(m))
    assert a.kind == "goto" and a.goal.x > 1.4 and abs(a.goal.y) < 0.6
    seen = {"box_9": {"id": "box_9", "label": "box", "attributes": ["red"], "position": [1, 1, 0]}}
    assert b.tick(view(m, objects=seen, busy="goto")) is None  # wrong colour: keep going
    seen["box_7"] = {"id": "box_7", "label": "box", "attributes": ["blue"], "position": [1, 1, 0]}
    a = b.tick(view(m, objects=seen, busy="goto"))
    assert a.kind == "found" and a.target_id == "box_7"
    late = SearchBehaviour({"category": "box"}, TenConfig(search_time_limit=5.0), 0.0)
    a = late.tick(view(m, t=6.0))
    assert a.kind == "fail" and "did not find a box" in a.message


def test_interest_hotspot_pulls_before_frontiers():
    cfg = TenConfig()
    m = room_map(opening=True)
    b = SearchBehaviour({"category": "box"}, cfg, 0.0)
    b.need_scan = False
    free = m.logodds < cfg.free_threshold
    T = cam_pose(0.0, 0.0, math.pi / 2)  # looking north at a shelf at (0, 1.5)
    b.on_detections([{"label": "shelf", "confidence": 1.0, "bbox": [120, 60, 200, 200], "position": [0.0, 1.5, 0.5]}],
                    T, K, 320, free, m.occupied(), RES, m.origin)
    a = b.tick(view(m))
    assert a.kind == "goto" and "promising" in a.message and a.goal.y > 0.3
    fb = SearchBehaviour({"category": "box"}, TenConfig(search_guidance="frontier"), 0.0)
    fb.need_scan = False
    assert "exploring" in fb.tick(view(m)).message


def test_directives_become_search_and_route_tasks():
    cfg = TenConfig()
    t = task_from_directive({"intent": "navigate", "target": {"category": "box"}}, "a", {}, cfg)
    assert t.kind == "search" and t.category == "box" and t.reason is None
    t = task_from_directive({"intent": "route", "plan": ["forward", "end", "goal-F"]}, "b", {}, cfg)
    assert t.kind == "route" and t.plan[-1] == "goal-F"
    assert task_from_directive({"intent": "route", "plan": "left"}, "c", {}, cfg).kind == "invalid"
    with pytest.raises(ValueError, match="interest, frontier"):
        SearchBehaviour({"category": "box"}, TenConfig(search_guidance="random"), 0.0)


def test_a_named_room_decides_relevance_where_rooms_are_known():
    """'the window in the storeroom': another room's objects (even windows) say nothing, the named room's
    objects pull, unknown rooms fall back to the plain rules."""
    target = {"category": "window", "relation": {"type": "in", "anchor": {"category": "storeroom"}}}
    r = make_relevance("prior", target)
    assert r.score({"label": "window", "room": "lab"}) == 0.0          # same kind, wrong room
    assert r.score({"label": "shelf", "room": "lab"}) == 0.0
    assert r.score({"label": "shelf", "room": "storeroom", "confidence": 1.0}) >= 0.4  # anything in the room
    assert r.score({"label": "window", "room": "storeroom"}) == 1.0
    assert r.score({"label": "window"}) == 1.0 and r.score({"label": "shelf"}) == 0.0  # room unknown
    office = {"category": "plant", "relation": {"type": "in", "anchor": {"category": "office"}}}
    assert is_match({"label": "plant", "room": "office_a"}, office)      # "the office" covers office a and b
    assert not is_match({"label": "plant", "room": "kitchen"}, office)


def two_openings_map() -> OccupancyMap:
    """The 4 m room with a 1 m doorway east onto unknown space, and a small pocket west: a 0.6 m gap in
    the west wall onto a 0.3 m deep unknown niche closed by a known wall behind it."""
    m = room_map(opening=True)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * RES + m.origin[1], (np.arange(W) + 0.5) * RES + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    gap = (X < -1.9) & (X > -2.2) & (np.abs(Y) < 0.3)
    niche = (X <= -2.2) & (X > -2.5) & (np.abs(Y) < 0.3)
    m.logodds[gap] = -3.0
    m.logodds[niche] = 0.0
    m.logodds[(X <= -2.5) & (X > -2.7) & (np.abs(Y) < 0.5)] = 3.0
    m.logodds[(X <= -2.1) & (X > -2.7) & (np.abs(Y) >= 0.3) & (np.abs(Y) < 0.5)] = 3.0
    return m


def test_frontier_gain_prefers_a_doorway_to_a_pocket_even_when_farther():
    cfg = TenConfig(search_guidance="frontier")
    m = two_openings_map()
    v = view(m, pose=(-1.2, 0.0, 0.0))          # much nearer the pocket (west) than the doorway (east)
    free, unknown = v.free(), m.unknown()
    start = v.robot_cell()
    dist = geodesic(traversable(v.costmap.weights, unknown, start), start, RES)
    fr = find_frontiers(free, unknown, dist, RES, m.origin, 0.3, 0.6, gain_radius=1.5)
    west = [f for f in fr if f.centroid[0] < 0]
    east = [f for f in fr if f.centroid[0] > 0]
    assert west and east and west[0].distance < east[0].distance
    assert east[0].gain > 3.0 > 0.75 > west[0].gain  # m² of unknown beyond each
    b = SearchBehaviour({"category": "box"}, cfg, 0.0)
    b.need_scan = False
    a = b.tick(v)
    assert a.kind == "goto" and a.goal.x > 1.0  # the doorway, not the nearer niche


def test_frontiers_among_another_rooms_objects_rank_after_the_named_rooms():
    """Interest guidance: of two doorways, the one beside objects of the named room wins over a nearer one
    beside another room's objects; swap the rooms and the choice swaps."""
    cfg = TenConfig(search_guidance="interest")
    m = room_map(opening=True)
    H, W = m.shape
    ys, xs = (np.arange(H) + 0.5) * RES + m.origin[1], (np.arange(W) + 0.5) * RES + m.origin[0]
    X, Y = np.meshgrid(xs, ys)
    m.logodds[(X < -1.9) & (X > -2.2) & (np.abs(Y) < 0.5)] = -3.0  # a second doorway, west
    target = {"category": "plant", "relation": {"type": "in", "anchor": {"category": "office a"}}}
    pose = (-0.8, 0.0, 0.0)  # nearer the west doorway
    for west_room, east_room, side in (("kitchen", "office_a", 1), ("office_a", "kitchen", -1)):
        objects = {"desk_1": {"id": "desk_1", "label": "desk", "position": [-2.8, 0.0, 0.4], "room": west_room},
                   "desk_2": {"id": "desk_2", "label": "desk", "position": [2.8, 0.0, 0.4], "room": east_room}}
        b = SearchBehaviour(target, cfg, 0.0)
        b.need_scan = False
        b.on_detections([], cam_pose(*pose), K, 320, m.logodds < cfg.free_threshold, m.occupied(), RES, m.origin)
        v = view(m, pose=pose, objects=objects)
        assert sorted(b._room_marks(v)[:, 2].tolist()) == [-1.0, 1.0]
        a = b.tick(v)
        assert a.kind == "goto" and a.goal.x * side > 1.0, (west_room, a.goal)
    plain = SearchBehaviour(target, TenConfig(search_guidance="frontier"), 0.0)  # the ablation ignores rooms
    plain.need_scan = False
    a = plain.tick(view(m, pose=pose, objects=objects))
    assert a.kind == "goto" and a.goal.x < -1.0  # simply the nearer doorway


def test_with_no_room_named_a_room_where_the_target_usually_is_pulls_a_little():
    r = make_relevance("prior", {"category": "fridge"})
    assert r.score({"label": "sofa", "room": "lounge", "confidence": 1.0}) >= 0.25   # fridges are in lounges
    assert r.score({"label": "sofa", "room": "bedroom"}) == 0.0                     # no cue
    assert 0 < r.score({"label": "counter", "room": "bedroom"}) < r.score({"label": "counter", "room": "kitchen"})
    assert r.score({"label": "fridge", "room": "bedroom"}) == 1.0                   # it is where it is
    from ten.relevance import room_affinity
    assert room_affinity({"room": "storage_room_1"}, {"category": "box"}) == 0.5
    assert room_affinity({"room": "kitchen"}, {"category": "box"}) < 0     # rarely there: a little away
    assert room_affinity({"room": "kitchen"}, {"category": "plant"}) == 0.0  # no prior for plants
    named = {"category": "box", "relation": {"type": "in", "anchor": {"category": "kitchen"}}}
    assert room_affinity({"room": "storage_room_1"}, named) == -1.0  # a named room overrides the prior


def test_unseen_floor_in_sight_drops_once_the_camera_has_looked_and_ignores_what_a_wall_hides():
    cfg = TenConfig()
    m = OccupancyMap(cfg, center=(0.0, 0.0), size=12.0)
    m.logodds[:] = -3.0
    occ = np.zeros(m.shape, bool)
    c = int((1.0 - m.origin[0]) / RES)
    occ[:, c] = True  # a wall along x = 1 hides everything east of it
    free = (m.logodds < cfg.free_threshold) & ~occ
    isom = InterestMap(m.shape, RES, m.origin, max_range=5.0)
    full = isom.unseen_around(free, occ, 0.0, 0.0, 3.0)
    assert 0.45 * math.pi * 9 < full < 0.75 * math.pi * 9  # the west disc and a strip to the wall, not beyond
    for yaw in np.linspace(0.0, 2 * math.pi, 12, endpoint=False):  # a look-around
        isom.update(free, occ, cam_pose(0.0, 0.0, yaw), K, 320, [], frame_score=0.0)
    assert isom.unseen_around(free, occ, 0.0, 0.0, 3.0) < 0.05 * full


def test_a_named_room_stood_in_with_nothing_left_is_searched_and_said_so():
    from ten.rooms import room_from_doc
    m = room_map(opening=False)
    doc = {"name": "store", "id": "store", "polygon": [[-2, -2], [2, -2], [2, 2], [-2, 2]]}
    target = {"category": "unicorn", "attributes": ["purple"], "room_area": doc, "relation": {"type": "in", "anchor": {"category": "store"}}}
    b = SearchBehaviour(target, TenConfig(), 0.0)
    v = view(m)
    v.rooms = [room_from_doc(doc)]
    assert b.tick(v).kind == "rotate"
    v.now = 2.0
    a = b.tick(v)
    assert b.agenda.named and b.agenda.rooms[0].searched
    assert a.kind == "fail" and a.message == "I searched the store and the whole floor and did not find a purple unicorn"
    assert b.status_extra()["search"]["rooms"]["searched"] == ["store"]


def test_a_room_it_could_not_get_into_and_never_saw_is_skipped_not_searched():
    from ten.rooms import room_from_doc
    m = room_map(opening=False)
    far = {"name": "attic", "id": "attic", "polygon": [[3, 3], [5, 3], [5, 5], [3, 5]]}  # never seen
    b = SearchBehaviour({"category": "lamp", "room_area": far}, TenConfig(), 0.0)
    b.need_scan = False
    v = view(m)
    v.rooms = [room_from_doc(far)]
    a = b.tick(v)
    assert a.kind == "goto" and b.current[0] == "room" and b.recovery_tries_field == "recovery_tries"
    b.on_sub_done(v, "goto", False, "blocked")  # its only way in failed
    v.now = 2.0
    assert b.tick(v).kind == "goto"  # nothing else left: one more try
    b.on_sub_done(v, "goto", False, "blocked")
    v.now = 3.0
    a = b.tick(v)
    r = b.agenda.rooms[0]
    assert r.skipped and not r.searched and b.status_extra()["search"]["rooms"]["searched"] == []
    assert a.kind == "fail" and "attic" not in a.message


def test_a_skipped_named_room_is_tried_once_more_first_when_nothing_else_is_left():
    from ten.rooms import room_from_doc
    m = room_map(opening=False)
    far = {"name": "attic", "id": "attic", "polygon": [[3, 3], [5, 3], [5, 5], [3, 5]]}
    other = {"name": "cellar", "id": "cellar", "polygon": [[-5, -5], [-3, -5], [-3, -3], [-5, -3]]}
    b = SearchBehaviour({"category": "lamp", "room_area": far}, TenConfig(), 0.0)
    b.need_scan = False
    v = view(m)
    v.rooms = [room_from_doc(other), room_from_doc(far)]
    assert b.tick(v).kind == "goto" and b.current_room == "attic"
    b.on_sub_done(v, "goto", False, "blocked")
    v.now = 2.0
    a = b.tick(v)  # skipped; the closed room has nothing left: the named room is tried again, before the cellar
    assert a.kind == "goto" and b.current_room == "attic" and b.agenda.rooms[0].skipped
    b.on_sub_done(v, "goto", True)
    assert not b.agenda.rooms[0].skipped and b.agenda.current.id == "attic"
