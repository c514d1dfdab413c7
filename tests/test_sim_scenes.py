"""Scenes: hand-authored files, gen:SEED determinism and connectivity, bad files, ground truth (no rendering)."""
from __future__ import annotations

import json
import math
from collections import Counter

import numpy as np
import pytest

from sim.geometry2d import Obstacles
from sim.groundtruth import (cell_to_world, free_components, goal_point, occupancy_grid, topdown_image,
                             visible_objects, world_to_cell)
from sim.scene import SceneError, UnknownSceneError, list_scenes, load_scene

HAND = ["office", "apartment", "lab"]


def test_list_scenes_sorted_and_complete():
    names = list_scenes()
    assert names == sorted(names)
    assert {"office", "apartment", "lab", "demo"} <= set(names)


@pytest.mark.parametrize("name", HAND)
def test_hand_scene_richness(name):
    s = load_scene(name)
    cats = Counter(o.category for o in s.objects)
    assert len(s.objects) >= 25 and len(cats) >= 8
    for must in ("door", "window"):
        assert cats[must] >= 1
    # several categories repeat 2-4 times and the repeats differ in attributes or room
    repeated = [c for c, n in cats.items() if 2 <= n <= 4 and c not in ("door", "window")]
    assert len(repeated) >= 2
    for c in repeated:
        group = [o for o in s.objects if o.category == c]
        assert len({(tuple(o.attributes), o.room) for o in group}) > 1, c
    small = [o for o in s.objects if o.support]
    assert small, "needs small objects on furniture"
    for o in small:
        sup = s.object(o.support)
        assert o.z_min == pytest.approx(sup.height, abs=1e-6)
        assert o.position[2] > sup.height
    assert all(o.room for o in s.objects), [o.id for o in s.objects if not o.room]
    assert len({o.id for o in s.objects}) == len(s.objects)


@pytest.mark.parametrize("name", HAND + ["demo", "gen:7", "gen:8"])
def test_free_space_connected_and_objects_reachable(name):
    s = load_scene(name)
    assert free_components(s) == 1
    for o in s.objects:
        target = s.object(o.support) if o.support else o
        g = goal_point(s, o.id)
        assert g is not None, o.id
        d = Obstacles([target.rect()]).distances(np.array(g[0]), np.array(g[1]))[0]
        assert d < 0.5, (o.id, g, d)


def test_office_corridor_network():
    s = load_scene("office")
    hall = [r for r in s.rooms if r.name == "hallway"][0]
    # long straight hallway from the start eastwards, branches left (north) and right (south)
    assert all(hall.contains(x, 5.0) for x in np.arange(0.5, 21.5, 0.5))
    assert hall.contains(9.0, 8.0) and hall.contains(15.0, 2.0)  # T left, T right
    assert hall.contains(13.0, 11.0)  # the elbow's eastward leg
    occ, origin = occupancy_grid(s)
    r, c = world_to_cell(16.0, 11.0, origin, 0.05)
    assert occ[r, c]  # the elbow leg ends in a dead-end wall
    doors = [o for o in s.objects if o.category == "door"]
    assert len({tuple(sorted(d.connects)) for d in doors}) >= 4


def test_demo_scene_contract():
    s = load_scene("demo")
    red_boxes = [o for o in s.objects if o.category == "box" and "red" in o.attributes]
    assert len(red_boxes) == 1
    cats = Counter(o.category for o in s.objects)
    assert cats["table"] >= 1 and cats["chair"] >= 2 and cats["door"] >= 1 and cats["window"] >= 1
    assert len({tuple(o.attributes) for o in s.objects if o.category == "box"}) >= 3
    seen = visible_objects(s, s.start)
    assert len(seen) >= 3 and "table_1" in seen


def test_scene_show_format():
    d = load_scene("office").to_json()
    assert set(d) == {"name", "start", "objects"} and d["name"] == "office"
    assert len(d["start"]) == 3
    for o in d["objects"]:
        assert set(o) == {"id", "category", "attributes", "position", "size", "room"}
        assert len(o["position"]) == 3 and len(o["size"]) == 3
    json.dumps(d, allow_nan=False)
    box = next(o for o in d["objects"] if o["id"] == "box_1")  # red box on table_1
    table = next(o for o in d["objects"] if o["id"] == "table_1")
    assert box["position"][2] - box["size"][2] / 2 == pytest.approx(table["position"][2] + table["size"][2] / 2)


def test_generated_scene_is_deterministic_and_seed_dependent():
    a = json.dumps(load_scene("gen:7").to_json(), sort_keys=True)
    b = json.dumps(load_scene("gen:7").to_json(), sort_keys=True)
    c = json.dumps(load_scene("gen:8").to_json(), sort_keys=True)
    assert a == b and a != c
    s7, s8 = load_scene("gen:7"), load_scene("gen:8")
    assert [(w.a, w.b) for w in s7.walls] != [(w.a, w.b) for w in s8.walls]
    assert len(s7.objects) >= 15 and len({o.category for o in s7.objects}) >= 6


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_generated_scenes_valid_and_connected(seed):
    s = load_scene(f"gen:{seed}")
    assert free_components(s) == 1
    floor = [o for o in s.objects if o.is_obstacle and o.kind == "furniture"]
    for i, a in enumerate(floor):  # floor furniture keeps a gap the robot fits through
        for b in floor[i + 1:]:
            d = Obstacles([b.rect()]).distances(a.footprint()[:, 0], a.footprint()[:, 1]).min()
            assert d > 0.2 or Obstacles([a.rect()]).distances(b.footprint()[:, 0], b.footprint()[:, 1]).min() > 0.2


# ---------------------------------------------------------------- bad input

GOOD = """
name: tiny
start: [1, 1, 0]
rooms:
  - {name: room, rect: [0, 0, 4, 4]}
walls:
  - {id: wall_s, from: [0, 0], to: [4, 0]}
  - {id: wall_n, from: [0, 4], to: [4, 4]}
  - {id: wall_w, from: [0, 0], to: [0, 4]}
  - {id: wall_e, from: [4, 0], to: [4, 4]}
doors:
  - {id: door_1, pos: [2, 4]}
objects:
  - {id: table_1, category: table, attributes: [wooden], pos: [2.5, 2.5], size: [1, 0.6, 0.75]}
  - {id: box_1, category: box, attributes: [red], on_top_of: table_1, pos: [2.5, 2.5], size: [0.2, 0.2, 0.2]}
"""


def _write(tmp_path, text, name="bad.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_good_tiny_file_loads(tmp_path):
    s = load_scene(_write(tmp_path, GOOD, "tiny.yaml"))
    assert [o.id for o in s.objects] == ["table_1", "box_1", "door_1"]
    assert s.object("box_1").position[2] == pytest.approx(0.85)


@pytest.mark.parametrize("old,new,obj,fld", [
    ("size: [0.2, 0.2, 0.2]", "size: [0.2, 0.2]", "box_1", "size"),
    ("size: [1, 0.6, 0.75]", "size: [1, -0.6, 0.75]", "table_1", "size"),
    ("pos: [2.5, 2.5], size: [1,", "pos: [2.5, abc], size: [1,", "table_1", "pos"),
    ("on_top_of: table_1", "on_top_of: table_9", "box_1", "on_top_of"),
    ("on_top_of: table_1", "on: table_1", "box_1", "on"),
    ("category: table,", "category: 7,", "table_1", "category"),
    ("{id: door_1, pos: [2, 4]}", "{id: door_1, pos: [2, 3]}", "door_1", "pos"),
    ("pos: [2.5, 2.5], size: [1,", "pos: [0.3, 2.5], size: [1,", "table_1", "pos"),  # into wall_w
    ("attributes: [wooden]", "attributes: [wooden], colour: red", "table_1", "colour"),
    ("pos: [2.5, 2.5], size: [0.2", "pos: [3.9, 3.9], size: [0.2", "box_1", "pos"),  # not on the table
])
def test_bad_field_names_file_object_and_field(tmp_path, old, new, obj, fld):
    assert old in GOOD
    path = _write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(SceneError) as e:
        load_scene(path)
    msg = str(e.value)
    assert path in msg and repr(obj) in msg and repr(fld) in msg, msg


def test_bad_start_and_duplicates_and_syntax(tmp_path):
    with pytest.raises(SceneError, match=r"'start'.*wall_w"):
        load_scene(_write(tmp_path, GOOD.replace("start: [1, 1, 0]", "start: [0.05, 1, 0]")))
    dup = GOOD.replace("{id: box_1,", "{id: table_1,")
    with pytest.raises(SceneError, match=r"'table_1'.*'id'.*duplicate"):
        load_scene(_write(tmp_path, dup))
    with pytest.raises(SceneError, match=r"bad.yaml.*YAML"):
        load_scene(_write(tmp_path, "objects: [ {id: x"))
    with pytest.raises(SceneError, match="'start'"):
        load_scene(_write(tmp_path, GOOD.replace("start: [1, 1, 0]\n", "")))


def test_unknown_scene_lists_known():
    with pytest.raises(UnknownSceneError) as e:
        load_scene("spaceship")
    assert "office" in str(e.value) and "apartment" in str(e.value) and "gen:SEED" in str(e.value)
    with pytest.raises(UnknownSceneError, match="integer"):
        load_scene("gen:abc")
    assert isinstance(e.value, ValueError)


# ---------------------------------------------------------------- ground truth without rendering

def test_occupancy_grid_marks_walls_and_furniture():
    s = load_scene("demo")
    occ, origin = occupancy_grid(s, res=0.05)
    assert occ.dtype == bool

    def at(x, y):
        r, c = world_to_cell(x, y, origin, 0.05)
        return occ[r, c]
    assert at(0.0, 2.0) and at(6.0, 1.0)  # walls
    assert not at(6.0, 2.5)  # doorway
    assert at(3.2, 2.5)  # table_1 footprint
    assert not at(*s.start[:2]) and not at(1.5, 1.0)
    x, y = cell_to_world(*world_to_cell(1.234, 2.345, origin, 0.05), origin, 0.05)
    assert abs(x - 1.234) <= 0.025 and abs(y - 2.345) <= 0.025


def test_topdown_image_uses_object_colours():
    s = load_scene("demo")
    img = topdown_image(s, px_per_m=40, labels=False)
    x0, y0, x1, y1 = s.bounds(margin=0.3)
    box = s.object("box_3")  # the red box
    u = int((box.position[0] - x0) * 40)
    v = int((y1 - box.position[1]) * 40)
    r, g, b = img[v, u].astype(int)
    assert r > 150 and g < 80 and b < 80
    assert img.shape[2] == 3 and img.dtype == np.uint8


def test_ray_visibility_respects_walls_and_field_of_view():
    s = load_scene("demo")
    seen = visible_objects(s, (0.8, 2.5, 0.0))
    assert "table_1" in seen and "box_3" not in seen  # red box is behind the wall in the kitchen
    behind = visible_objects(s, (0.8, 2.5, math.pi))
    assert "table_1" not in behind
