"""Room-directed search: floor-plan masks, door entries, the agenda's order and coverage (units, no world)."""
from __future__ import annotations

import json
import math

import numpy as np

from ten.frontiers import Frontier
from ten.room_search import RoomAgenda, named_room
from ten.rooms import parse_plan, room_from_doc

PLAN = [  # two rooms side by side, one door in the shared wall at x = 4, y in [1, 2]
    {"name": "office A", "id": "office_a", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
     "doors": [{"id": "d1", "segment": [[4, 1], [4, 2]], "connects": ["office A", "kitchen"]}]},
    {"name": "kitchen", "id": "kitchen", "polygon": [[4, 0], [8, 0], [8, 4], [4, 4]],
     "doors": [{"id": "d1", "segment": [[4, 1], [4, 2]], "connects": ["office A", "kitchen"]}]},
    {"name": "broken", "polygon": [[0, 0], [1, 1]]},
]


def _frontier(cells, res=0.1, origin=(0.0, 0.0)) -> Frontier:
    cells = np.array(cells)
    cr, cc = cells.mean(axis=0)
    return Frontier(cells, (origin[0] + (cc + 0.5) * res, origin[1] + (cr + 0.5) * res), tuple(cells[0]), 1.0, 1.0)


def test_plan_parsing_skips_malformed_rooms_and_masks_follow_the_outline():
    plan = parse_plan(json.dumps(PLAN))
    assert [r.id for r in plan] == ["office_a", "kitchen"]
    m = plan[0].mask((40, 80), 0.1, (0.0, 0.0))
    assert m[:, :40].all() and not m[:, 40:].any()  # cell centres x < 4 are office A
    assert plan[1].mask((40, 80), 0.1, (0.0, 0.0))[:, 40:].all()
    assert parse_plan("not json") == [] and room_from_doc({"polygon": [[0, 0], [1, float("nan")], [2, 2]]}) is None


def test_entry_point_is_just_inside_the_door_facing_into_the_room():
    kitchen = parse_plan(PLAN)[1]
    (x, y, yaw), = kitchen.entry_points()
    assert kitchen.contains(x, y) and x > 4.0 and math.isclose(y, 1.5)
    assert abs(math.cos(yaw) - 1.0) < 1e-9  # facing +x, into the kitchen
    office = parse_plan(PLAN)[0]
    (x, y, yaw), = office.entry_points()
    assert x < 4.0 and abs(math.cos(yaw) + 1.0) < 1e-9
    doorless = room_from_doc({"name": "store", "polygon": [[0, 0], [2, 0], [2, 2], [0, 2]]})
    assert doorless.entry_points() == [(1.0, 1.0, 0.0)]


def test_named_room_comes_from_the_directive_else_from_the_relation_words():
    plan = parse_plan(PLAN)
    doc = {"name": "kitchen", "id": "kitchen", "polygon": [[4, 0], [8, 0], [8, 4], [4, 4]]}
    assert named_room({"category": "cup", "room_area": doc}, plan) is plan[1]  # the plan's, with its doors
    rel = {"category": "cup", "relation": {"type": "in", "anchor": {"category": "office a"}}}
    assert named_room(rel, plan) is plan[0]
    assert named_room({"category": "cup"}, plan) is None


def test_likely_rooms_only_pull_and_a_named_room_keeps_only_its_frontiers():
    plan = parse_plan(PLAN)
    soft = RoomAgenda.build({"category": "cup"}, plan, ("kitchen",), (1.0, 1.0, 0.0))
    assert soft.rooms == [] and soft.current is None and [r.id for r in soft.likely] == ["kitchen"]
    assert soft.likely_at(6.0, 1.0) and not soft.likely_at(1.0, 1.0)
    a = RoomAgenda.build({"category": "cup", "relation": {"type": "in", "anchor": {"category": "kitchen"}}},
                         plan, ("kitchen",), (1.0, 1.0, 0.0))
    assert [r.id for r in a.rooms] == ["kitchen"] and a.named
    inside = _frontier([[10, 60], [11, 60]])   # x = 6.05: kitchen
    outside = _frontier([[10, 10], [11, 10]])  # x = 1.05: office
    doorway = _frontier([[15, 37], [16, 37]])  # x = 3.75: 0.25 m from the kitchen's outline
    kept = a.in_room(a.current, [inside, outside, doorway], (40, 80), 0.1, (0.0, 0.0))
    assert kept == [inside, doorway]
    assert a.entry(a.current, (1.0, 1.0, 0.0))[0] > 4.0
    a.failed.append(a.current.entry_points()[0][:2])
    assert a.entry(a.current, (1.0, 1.0, 0.0)) is None  # its only door failed


def test_agenda_accounts_time_outside_the_room_and_lists_unseen_rooms():
    plan = parse_plan(PLAN)
    a = RoomAgenda.build({"category": "cup", "relation": {"type": "in", "anchor": {"category": "kitchen"}}},
                         plan, (), (1.0, 1.0, 0.0))
    assert a.named and a.current.id == "kitchen"
    a.tick((1.0, 1.0, 0.0), 3.0)
    a.tick((6.0, 1.0, 0.0), 1.0)
    assert a.status()["outside_share"] == 0.75 and "kitchen" in a.entered
    unknown = np.zeros((40, 80), bool)
    unknown[:, :40] = True  # office A never seen
    assert [r.id for r in a.unseen_rooms(unknown, 0.1, (0.0, 0.0), (6.0, 1.0, 0.0))] == ["office_a"]


def test_support_sides_views_and_what_the_camera_faced_in_passing():
    from ten.camera import CameraMount
    from ten.config import TenConfig
    from ten.costmap import build_costmap
    from ten.supports import face_view, faces, seen_sides, support_goals, view_distance, wants_supports
    from vlmnode import synthetic as syn
    cam = CameraMount.from_model(syn.base_to_optical(), syn.intrinsics(320, 240, 65.0), 320, 240)
    table = {"id": "t1", "label": "table", "position": [0.0, 0.0, 0.375], "size": [1.2, 0.8, 0.75], "yaw": 0.0}
    assert wants_supports({"category": "mug"}) and not wants_supports({"category": "sofa"})
    assert not wants_supports({"category": "box"})  # as often on the floor
    assert 0.8 <= view_distance(table, cam, 0.8) <= 2.8
    (f0, n0), (f1, n1) = faces(table)[:2]
    assert np.allclose(f0, [0.6, 0.0]) and np.allclose(n0, [1.0, 0.0]) and np.allclose(f1, [-0.6, 0.0])
    res, origin = 0.05, (-5.0, -5.0)
    occ = np.zeros((200, 200), bool)
    occ[80:120, 88:112] = True  # the table's footprint, as the lidar maps its legs' outline
    occ[:, 130] = True          # a wall at x = 1.5: the +x side's viewing pose lies beyond it
    cm = build_costmap(occ, res, origin, TenConfig())
    dist = np.where(np.isfinite(cm.weights), 1.0, np.inf).astype(np.float32)
    dist[:, 130:] = np.inf      # beyond the wall: not reachable
    x, y, yaw, _ = face_view(table, 1, cm, dist, cam)  # -x side: reachable
    assert x < -0.6 - 0.7 and abs(y) < 1e-9 and abs(math.cos(yaw) - 1.0) < 1e-9  # faces +x, the table
    assert face_view(table, 0, cm, dist, cam) is None  # the +x side's poses are against or behind the wall
    keys = [k for k, _ in support_goals({"t1": table}, cm, dist, set(), cam)]
    assert ("t1", 1) in keys and ("t1", 0) not in keys
    d = view_distance(table, cam, 0.8)
    assert seen_sides({"t1": table}, (-0.6 - d, 0.0, 0.0), set(), cam) == [("t1", 1)]  # facing the -x side
    assert seen_sides({"t1": table}, (-0.6 - d, 0.0, math.pi), set(), cam) == []      # looking away
    assert seen_sides({"t1": table}, (-0.6 - d, 0.0, 0.0), {("t1", 1)}, cam) == []


def test_a_door_entry_moves_deeper_when_furniture_stands_inside_the_door():
    kitchen = parse_plan(PLAN)[1]
    a = RoomAgenda([kitchen], [kitchen], True)
    blocked = lambda x, y: not (4.0 < x < 4.9 and 1.0 < y < 2.0)  # noqa: E731  (a cabinet just inside)
    x, y, _ = a.entry(kitchen, (1.0, 1.0, 0.0), blocked)
    assert 4.9 < x < 5.5 and math.isclose(y, 1.5)
    x0, _, _ = a.entry(kitchen, (1.0, 1.0, 0.0))
    assert math.isclose(x0, 4.7)


def test_rooms_suite_starts_in_another_room_and_reports_time_outside_the_named_room():
    from agent.bench.suite_rooms import outside_share, room_episodes
    from sim.scene import load_scene
    eps = room_episodes("lab", 3, seed=0)
    scene = load_scene("lab")
    assert len(eps) == 3
    for e in eps:
        assert e.extra["room"] != e.extra["start_room"] == scene.room_at(e.start[0], e.start[1])
        assert e.extra["room"].replace("_", " ") in e.turns[0] and e.goal["object_ids"]
        assert next(o for o in scene.objects if o.id == e.goal["object_ids"][0]).room == e.extra["room"]
    store = next(r for r in scene.rooms if r.name == "storeroom")
    inside = store.polygon.mean(axis=0)
    out = next(e.start for e in eps if e.extra["start_room"] == "lab")
    traj = [[0.0, out[0], out[1], 0.0], [30.0, inside[0], inside[1], 0.0], [40.0, inside[0], inside[1], 0.1]]
    assert outside_share({"trajectory": traj, "room": "storeroom"}, scene) == 0.75
    back = traj + [[50.0, out[0], out[1], 0.0], [60.0, out[0], out[1], 0.2]]  # left again for 10 s
    assert abs(outside_share({"trajectory": back, "room": "storeroom"}, scene, after_entry=True) - 1 / 3) < 1e-9
    assert outside_share({"trajectory": traj[:1] * 2, "room": "storeroom"}, scene, after_entry=True) is None


def test_visibility_check_counts_the_pixels_of_a_box_on_a_table_from_reachable_poses():
    from agent.bench.visibility import max_pixels
    from sim.scene import load_scene
    from sim.world import World
    w = World(load_scene("demo"))
    try:
        n, where = max_pixels(w, "box_1", radius=2.0, step=0.8)  # 20 cm box on a 0.75 m table
        assert n > 100 and where is not None and math.dist(where, (3.0, 2.5)) > 0.5
        assert max_pixels(w, "box_1", radius=0.3, step=0.8)[0] == 0  # no free pose that near: the table
    finally:
        w.close()


def test_a_narrow_hallways_doors_give_entry_points_at_every_depth_they_fit():
    """A 1.5 m hallway with a door in each long wall: points 1.8 m past a door lie outside it, so each depth
    has fewer points than doors; choosing an entry must not fail on that (it once raised IndexError)."""
    hall = room_from_doc({"name": "hallway", "polygon": [[0, 4], [8, 4], [8, 5.5], [0, 5.5]],
                          "doors": [{"segment": [[2.0, 4.0], [2.6, 4.0]]}, {"segment": [[4.0, 5.5], [4.6, 5.5]]}]})
    assert len(hall.doors) == 2 and hall.door_entry(0, 1.8) is None and hall.door_entry(0, 1.4) is not None
    a = RoomAgenda.build({"category": "door", "relation": {"type": "in", "anchor": {"category": "hallway"}}},
                         [hall], (), (2.3, 3.0, 1.57))
    e = a.entry(hall, (2.3, 3.0, 1.57), lambda x, y: y > 5.0)  # only deep spots are free: as deep as fits
    assert e is not None and hall.contains(e[0], e[1])
    assert a.entry(hall, (2.3, 3.0, 1.57), lambda x, y: False) is not None  # none free: the 0.7 m point
