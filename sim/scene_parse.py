"""Scene spec (parsed YAML dict) -> validated :class:`Scene`; every error names file, object, field.

Validation is complete before anything is built, so a bad file never half-starts a world.
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sim.colors import color_for
from sim.geometry2d import Rect, rects_overlap
from sim.scene import Room, Scene, SceneError, SceneObject, Wall

ID_RE = re.compile(r"^[a-z][a-z0-9_]*$")
WORD_RE = re.compile(r"^[a-z][a-z_ -]*$")
DOOR_HEIGHT = 2.1  # m
JAMB = 0.05  # m, width of each door jamb
START_CLEARANCE = 0.13  # m, robot start must be this far from anything solid


def read_yaml(path: Path) -> dict:
    """Read a scene file; YAML syntax errors become SceneError naming the file."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as e:
        raise SceneError(f"{path}: not valid YAML: {e}") from None
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e}") from None
    if not isinstance(data, dict):
        raise SceneError(f"{path}: a scene file must be a mapping with 'start', 'walls', 'objects', ...")
    return data


class _Ctx:
    """Formats errors as ``FILE: object ID: field F: problem``."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, oid: str | None, fld: str, problem: str) -> SceneError:
        who = f"object {oid!r}" if oid else "scene"
        return SceneError(f"{self.source}: {who}: field {fld!r}: {problem}")

    def num(self, v: Any, oid: str | None, fld: str, positive: bool = False) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(oid, fld, f"expected a finite number, got {v!r}")
        if positive and v <= 0:
            raise self.fail(oid, fld, f"must be > 0, got {v!r}")
        return float(v)

    def vec(self, v: Any, oid: str | None, fld: str, lengths: tuple[int, ...], positive: bool = False) -> list[float]:
        if not isinstance(v, (list, tuple)) or len(v) not in lengths:
            want = " or ".join(str(n) for n in lengths)
            raise self.fail(oid, fld, f"expected a list of {want} numbers, got {v!r}")
        return [self.num(x, oid, fld, positive) for x in v]

    def words(self, v: Any, oid: str | None, fld: str) -> list[str]:
        if v is None:
            return []
        if not isinstance(v, list) or not all(isinstance(w, str) and WORD_RE.match(w) for w in v):
            raise self.fail(oid, fld, f"expected a list of lower-case words, got {v!r}")
        return list(v)

    def entry(self, e: Any, section: str, i: int) -> dict:
        if not isinstance(e, dict):
            raise self.fail(None, f"{section}[{i}]", f"expected a mapping, got {e!r}")
        return e

    def check_keys(self, e: dict, allowed: set[str], oid: str | None, section: str) -> None:
        extra = sorted(str(k) for k in set(e) - allowed)
        if extra:
            raise self.fail(oid, extra[0], f"unknown field in {section}; allowed: {', '.join(sorted(allowed))}")


def _section(spec: dict, ctx: _Ctx, key: str) -> list:
    v = spec.get(key, [])
    if v is None:
        return []
    if not isinstance(v, list):
        raise ctx.fail(None, key, f"expected a list, got {type(v).__name__}")
    return v


def _rooms(spec: dict, ctx: _Ctx) -> list[Room]:
    rooms, names = [], set()
    for i, e in enumerate(_section(spec, ctx, "rooms")):
        e = ctx.entry(e, "rooms", i)
        ctx.check_keys(e, {"name", "rect", "polygon"}, e.get("name"), "rooms")
        name = e.get("name")
        if not isinstance(name, str) or not ID_RE.match(name):
            raise ctx.fail(None, f"rooms[{i}].name", f"expected a lower-case name, got {name!r}")
        if name in names:
            raise ctx.fail(name, "name", "duplicate room name")
        names.add(name)
        if "rect" in e:
            x0, y0, x1, y1 = ctx.vec(e["rect"], name, "rect", (4,))
            if x1 <= x0 or y1 <= y0:
                raise ctx.fail(name, "rect", "expected [xmin, ymin, xmax, ymax] with max > min")
            poly = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
        elif "polygon" in e:
            pts = e["polygon"]
            if not isinstance(pts, list) or len(pts) < 3:
                raise ctx.fail(name, "polygon", "expected a list of >= 3 [x, y] points")
            poly = np.array([ctx.vec(p, name, "polygon", (2,)) for p in pts])
        else:
            raise ctx.fail(name, "rect", "a room needs 'rect' or 'polygon'")
        rooms.append(Room(name, poly))
    return rooms


def _walls(spec: dict, ctx: _Ctx, thick: float, height: float) -> list[Wall]:
    walls = []
    for i, e in enumerate(_section(spec, ctx, "walls")):
        e = ctx.entry(e, "walls", i)
        wid = e.get("id", f"wall_{i + 1}")
        if not isinstance(wid, str) or not ID_RE.match(wid):
            raise ctx.fail(None, f"walls[{i}].id", f"expected a lower-case id, got {wid!r}")
        ctx.check_keys(e, {"id", "from", "to", "thickness", "height"}, wid, "walls")
        for k in ("from", "to"):
            if k not in e:
                raise ctx.fail(wid, k, "missing")
        a = ctx.vec(e["from"], wid, "from", (2,))
        b = ctx.vec(e["to"], wid, "to", (2,))
        if math.dist(a, b) < 1e-6:
            raise ctx.fail(wid, "to", "a wall needs 'from' != 'to'")
        t = ctx.num(e.get("thickness", thick), wid, "thickness", positive=True)
        h = ctx.num(e.get("height", height), wid, "height", positive=True)
        walls.append(Wall(wid, (a[0], a[1]), (b[0], b[1]), t, h))
    return walls


def _on_wall(walls: list[Wall], x: float, y: float, width: float) -> tuple[int, float] | None:
    """Index of the wall whose centre line passes through (x, y) with room for ``width``, and s along it."""
    for i, w in enumerate(walls):
        ux, uy = (w.b[0] - w.a[0]) / w.length, (w.b[1] - w.a[1]) / w.length
        s = (x - w.a[0]) * ux + (y - w.a[1]) * uy
        d = abs(-(x - w.a[0]) * uy + (y - w.a[1]) * ux)
        if d <= w.thickness / 2 + 0.02 and width / 2 - 1e-6 <= s <= w.length - width / 2 + 1e-6:
            return i, s
    return None


def _side_rooms(rooms: list[Room], x: float, y: float, yaw: float, off: float) -> list[str]:
    nx, ny = -math.sin(yaw), math.cos(yaw)
    out = []
    for sgn in (1, -1):
        for r in rooms:
            if r.contains(x + sgn * off * nx, y + sgn * off * ny) and r.name not in out:
                out.append(r.name)
                break
    return out


def _common(e: dict, ctx: _Ctx, oid: str, default_attrs: list[str]) -> tuple[list[str], float]:
    attrs = ctx.words(e.get("attributes", default_attrs), oid, "attributes")
    return attrs, ctx.num(e.get("width", 0.9), oid, "width", positive=True)


def _doors_windows(spec: dict, ctx: _Ctx, walls: list[Wall], rooms: list[Room]) -> tuple[list[SceneObject], list[Rect]]:
    objs: list[SceneObject] = []
    jambs: list[Rect] = []
    for section in ("doors", "windows"):
        for i, e in enumerate(_section(spec, ctx, section)):
            e = ctx.entry(e, section, i)
            oid = e.get("id")
            if not isinstance(oid, str) or not ID_RE.match(oid):
                raise ctx.fail(None, f"{section}[{i}].id", f"expected a lower-case id like 'door_1', got {oid!r}")
            allowed = {"id", "pos", "width", "attributes", "room"} | ({"sill", "top"} if section == "windows" else set())
            ctx.check_keys(e, allowed, oid, section)
            if "pos" not in e:
                raise ctx.fail(oid, "pos", "missing")
            x, y = ctx.vec(e["pos"], oid, "pos", (2,))
            attrs, width = _common(e, ctx, oid, ["wooden"] if section == "doors" else ["glass"])
            hit = _on_wall(walls, x, y, width)
            if hit is None:
                raise ctx.fail(oid, "pos", f"({x}, {y}) with width {width} does not lie on any wall")
            wi, s = hit
            w = walls[wi]
            yaw = w.yaw
            ux, uy = math.cos(yaw), math.sin(yaw)
            cx, cy = w.a[0] + s * ux, w.a[1] + s * uy  # snap onto the centre line
            sides = _side_rooms(rooms, cx, cy, yaw, w.thickness + 0.1)
            room = e.get("room", sides[0] if sides else None)
            if section == "doors":
                pieces = []
                if s - width / 2 > 1e-3:
                    pieces.append(Wall(w.id, w.a, (cx - width / 2 * ux, cy - width / 2 * uy), w.thickness, w.height))
                if w.length - s - width / 2 > 1e-3:
                    pieces.append(Wall(w.id, (cx + width / 2 * ux, cy + width / 2 * uy), w.b, w.thickness, w.height))
                walls[wi:wi + 1] = pieces
                for sgn in (-1, 1):
                    jx = cx + sgn * (width / 2 - JAMB / 2) * ux
                    jy = cy + sgn * (width / 2 - JAMB / 2) * uy
                    jambs.append(Rect(oid, jx, jy, JAMB / 2, w.thickness / 2 + 0.01, yaw))
                size = (width, w.thickness + 0.02, DOOR_HEIGHT)
                z = DOOR_HEIGHT / 2
                kind, cat = "door", "door"
            else:
                sill = ctx.num(e.get("sill", 0.8), oid, "sill")
                top = ctx.num(e.get("top", 2.0), oid, "top")
                if not 0 <= sill < top <= w.height:
                    raise ctx.fail(oid, "top", f"need 0 <= sill < top <= wall height {w.height}")
                size = (width, w.thickness + 0.04, top - sill)
                z = (sill + top) / 2
                kind, cat = "window", "window"
            objs.append(SceneObject(oid, cat, attrs, (cx, cy, z), size, yaw, room, color_for(attrs, cat),
                                    kind=kind, connects=sides))
    return objs, jambs


def _objects(spec: dict, ctx: _Ctx, rooms: list[Room], taken: set[str]) -> list[SceneObject]:
    raw = _section(spec, ctx, "objects")
    entries: dict[str, dict] = {}
    for i, e in enumerate(raw):
        e = ctx.entry(e, "objects", i)
        oid = e.get("id")
        if not isinstance(oid, str) or not ID_RE.match(oid):
            raise ctx.fail(None, f"objects[{i}].id", f"expected a lower-case id like 'table_1', got {oid!r}")
        if oid in entries or oid in taken:
            raise ctx.fail(oid, "id", "duplicate id")
        if True in e:  # YAML 1.1 reads a bare `on:` key as the boolean true
            raise ctx.fail(oid, "on", "YAML reads 'on' as true; write 'on_top_of: <support id>'")
        ctx.check_keys(e, {"id", "category", "attributes", "pos", "size", "yaw", "room", "on_top_of"}, oid, "objects")
        entries[oid] = e
    room_names = {r.name for r in rooms}
    built: dict[str, SceneObject] = {}

    def build(oid: str, chain: tuple[str, ...] = ()) -> SceneObject:
        if oid in built:
            return built[oid]
        e = entries[oid]
        cat = e.get("category")
        if not isinstance(cat, str) or not WORD_RE.match(cat):
            raise ctx.fail(oid, "category", f"expected a lower-case noun, got {cat!r}")
        attrs = ctx.words(e.get("attributes"), oid, "attributes")
        if "size" not in e:
            raise ctx.fail(oid, "size", "missing")
        size = ctx.vec(e["size"], oid, "size", (3,), positive=True)
        if "pos" not in e:
            raise ctx.fail(oid, "pos", "missing")
        support = e.get("on_top_of")
        pos = ctx.vec(e["pos"], oid, "pos", (2,) if support is not None else (2, 3))
        yaw = math.radians(ctx.num(e.get("yaw", 0.0), oid, "yaw"))
        kind = "furniture"
        if support is not None:
            if not isinstance(support, str) or support not in entries:
                raise ctx.fail(oid, "on_top_of", f"unknown object {support!r} to stand on")
            if support in chain or support == oid:
                raise ctx.fail(oid, "on_top_of", "objects stand on each other in a cycle")
            sup = build(support, chain + (oid,))
            if not _inside(sup, pos[0], pos[1]):
                raise ctx.fail(oid, "pos", f"({pos[0]}, {pos[1]}) is not on top of {support!r}")
            z0, kind = sup.height, "small"
        else:
            z0 = pos[2] if len(pos) == 3 else 0.0
            if z0 < 0:
                raise ctx.fail(oid, "pos", "z below the floor")
            if z0 >= 0.5:
                kind = "small"
        room = e.get("room")
        if room is not None and room not in room_names:
            raise ctx.fail(oid, "room", f"unknown room {room!r}; rooms: {', '.join(sorted(room_names))}")
        if room is None:
            room = next((r.name for r in rooms if r.contains(pos[0], pos[1])), None)
        o = SceneObject(oid, cat, attrs, (pos[0], pos[1], z0 + size[2] / 2), (size[0], size[1], size[2]), yaw,
                        room, color_for(attrs, cat), kind=kind, support=support)
        built[oid] = o
        return o

    return [build(oid) for oid in entries]


def _inside(sup: SceneObject, x: float, y: float) -> bool:
    c, s = math.cos(sup.yaw), math.sin(sup.yaw)
    dx, dy = x - sup.position[0], y - sup.position[1]
    return abs(dx * c + dy * s) <= sup.size[0] / 2 + 1e-6 and abs(-dx * s + dy * c) <= sup.size[1] / 2 + 1e-6


def _check_overlaps(ctx: _Ctx, objs: list[SceneObject], walls: list[Wall], jambs: list[Rect]) -> None:
    solid = [o for o in objs if o.is_obstacle and o.kind == "furniture"]
    structure = [w.rect() for w in walls] + jambs
    for i, o in enumerate(solid):
        r = o.rect()
        for s in structure:
            if rects_overlap(r, s, margin=-1e-4):
                raise ctx.fail(o.id, "pos", f"footprint overlaps {'wall' if s.owner.startswith('wall') else ''} {s.owner!r}".replace("  ", " "))
        for p in solid[i + 1:]:
            if rects_overlap(r, p.rect(), margin=-1e-4):
                raise ctx.fail(p.id, "pos", f"footprint overlaps {o.id!r}")


def parse_scene(spec: dict, source: str) -> Scene:
    """Validate a scene spec and build the Scene (no SAPIEN involved)."""
    ctx = _Ctx(source)
    if not isinstance(spec, dict):
        raise SceneError(f"{source}: a scene must be a mapping")
    allowed = {"name", "description", "start", "rooms", "walls", "doors", "windows", "objects",
               "wall_thickness", "wall_height"}
    ctx.check_keys(spec, allowed, None, "the scene")
    name = spec.get("name", Path(source).stem if not source.startswith("gen:") else source)
    if not isinstance(name, str) or not name:
        raise ctx.fail(None, "name", f"expected a string, got {name!r}")
    if "start" not in spec:
        raise ctx.fail(None, "start", "missing: the robot's default [x, y, yaw_deg]")
    sx, sy, syaw = ctx.vec(spec["start"], None, "start", (3,))
    thick = ctx.num(spec.get("wall_thickness", 0.1), None, "wall_thickness", positive=True)
    height = ctx.num(spec.get("wall_height", 2.5), None, "wall_height", positive=True)
    rooms = _rooms(spec, ctx)
    walls = _walls(spec, ctx, thick, height)
    dw, jambs = _doors_windows(spec, ctx, walls, rooms)
    ids = [o.id for o in dw]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise ctx.fail(sorted(dup)[0], "id", "duplicate id")
    objs = _objects(spec, ctx, rooms, set(ids))
    everything = objs + dw
    for k, o in enumerate(everything, start=1):
        o.seg_id = k
    _check_overlaps(ctx, everything, walls, jambs)
    scene = Scene(name=name, source=source, start=(sx, sy, math.radians(syaw)), objects=everything,
                  walls=walls, rooms=rooms, door_jambs=jambs)
    clear, what = scene.obstacles().clearance(sx, sy)
    if clear < START_CLEARANCE:
        raise ctx.fail(None, "start", f"robot start ({sx}, {sy}) is {clear:.3f} m from {what!r}; "
                                      f"needs >= {START_CLEARANCE} m")
    return scene
