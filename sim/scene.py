"""Scenes: the data model, listing and loading (hand-authored YAML or ``gen:SEED``).

Scene files use metres and **degrees** (``yaw``, third ``start`` value); everything in
code and JSON uses radians. See ``sim/scenes/README.md`` for the file format.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from agent.core.geometry import point_in_polygon
from sim.geometry2d import Obstacles, Rect

SCENES_DIR = Path(__file__).resolve().parent / "scenes"
OBSTACLE_MAX_Z = 0.5  # m, an object whose bottom is below this blocks the base (above it: windows, wall boards)


class SceneError(ValueError):
    """A scene cannot be loaded; the message names the file, the object and the field."""


class UnknownSceneError(SceneError):
    """No scene of that name; the message lists the known ones."""


@dataclass
class SceneObject:
    """One thing a person can refer to (furniture, small objects, doors, windows)."""
    id: str
    category: str
    attributes: list[str]
    position: tuple[float, float, float]  # m, centre of the object's box in the map frame
    size: tuple[float, float, float]  # m, [dx, dy, dz] along the object's own axes
    yaw: float  # rad, rotation of the object's x axis from map +x
    room: str | None
    color: tuple[float, float, float]  # render colour in [0, 1]
    kind: str = "furniture"  # furniture | small | door | window
    support: str | None = None  # id of the object it stands on
    seg_id: int = 0  # segmentation id (>= 1) in rendered images
    connects: list[str] = field(default_factory=list)  # rooms a door/window joins

    @property
    def z_min(self) -> float:
        return self.position[2] - self.size[2] / 2.0

    @property
    def height(self) -> float:
        """Top of the object above the floor (m)."""
        return self.position[2] + self.size[2] / 2.0

    @property
    def is_obstacle(self) -> bool:
        """Whether the object's footprint blocks the robot base (and the lidar)."""
        return self.kind in ("furniture", "window") and self.support is None and self.z_min < OBSTACLE_MAX_Z

    def rect(self) -> Rect:
        return Rect(self.id, self.position[0], self.position[1], self.size[0] / 2, self.size[1] / 2, self.yaw)

    def footprint(self) -> np.ndarray:
        """(4, 2) footprint polygon in the map frame."""
        return self.rect().corners()

    def to_json(self, full: bool = False) -> dict:
        """The ``scene show`` entry; ``full`` adds seg_id, yaw, kind, support (for /sim/objects)."""
        d = {"id": self.id, "category": self.category, "attributes": list(self.attributes),
             "position": [round(v, 4) for v in self.position], "size": [round(v, 4) for v in self.size],
             "room": self.room}
        if full:
            d.update({"seg_id": self.seg_id, "yaw": round(self.yaw, 4), "kind": self.kind,
                      "support": self.support, "height": round(self.height, 4),
                      "footprint": [[round(float(a), 4), round(float(b), 4)] for a, b in self.footprint()],
                      "color": [round(c, 3) for c in self.color]})
            if self.connects:
                d["connects"] = list(self.connects)
        return d


@dataclass
class Wall:
    """A straight wall segment (structure: seg id 0, not in the object list)."""
    id: str
    a: tuple[float, float]  # m
    b: tuple[float, float]  # m
    thickness: float = 0.1  # m
    height: float = 2.5  # m

    @property
    def length(self) -> float:
        return math.dist(self.a, self.b)

    @property
    def yaw(self) -> float:
        return math.atan2(self.b[1] - self.a[1], self.b[0] - self.a[0])

    def rect(self) -> Rect:
        return Rect(self.id, (self.a[0] + self.b[0]) / 2, (self.a[1] + self.b[1]) / 2,
                    self.length / 2 + self.thickness / 2, self.thickness / 2, self.yaw)


@dataclass
class Room:
    """A named region of the floor plan."""
    name: str
    polygon: np.ndarray  # (N, 2) m

    def contains(self, x: float, y: float) -> bool:
        return point_in_polygon(x, y, self.polygon)

    def centroid(self) -> tuple[float, float]:
        return float(self.polygon[:, 0].mean()), float(self.polygon[:, 1].mean())


@dataclass
class Scene:
    """A whole world: structure, objects, rooms and the robot's default start."""
    name: str
    source: str  # file path or "gen:SEED"
    start: tuple[float, float, float]  # x m, y m, yaw rad
    objects: list[SceneObject]
    walls: list[Wall]
    rooms: list[Room]
    door_jambs: list[Rect] = field(default_factory=list)  # solid parts of door frames
    _obstacles: Obstacles | None = field(default=None, repr=False)

    def object(self, oid: str) -> SceneObject:
        for o in self.objects:
            if o.id == oid:
                return o
        raise KeyError(f"scene {self.name!r} has no object {oid!r}")

    def by_seg_id(self) -> dict[int, str]:
        """Segmentation id -> object id (0 = structure/floor/nothing is absent)."""
        return {o.seg_id: o.id for o in self.objects}

    def room_at(self, x: float, y: float) -> str | None:
        for r in self.rooms:
            if r.contains(x, y):
                return r.name
        return None

    def obstacles(self) -> Obstacles:
        """The 2-D ground truth: walls, door jambs and floor-standing objects."""
        if self._obstacles is None:
            rects = [w.rect() for w in self.walls] + list(self.door_jambs)
            rects += [o.rect() for o in self.objects if o.is_obstacle]
            self._obstacles = Obstacles(rects)
        return self._obstacles

    def bounds(self, margin: float = 0.0) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of everything solid, grown by ``margin``."""
        pts = [r.corners() for r in self.obstacles().rects] + [o.footprint() for o in self.objects]
        pts.append(np.array([[self.start[0], self.start[1]]]))
        p = np.concatenate(pts)
        return (float(p[:, 0].min() - margin), float(p[:, 1].min() - margin),
                float(p[:, 0].max() + margin), float(p[:, 1].max() + margin))

    def to_json(self) -> dict:
        """The ``nacbot scene show`` document (DESIGN §4)."""
        return {"name": self.name, "start": [round(v, 4) for v in self.start],
                "objects": [o.to_json() for o in self.objects]}

    def objects_json(self) -> dict:
        """The ``/sim/objects`` document: every object with seg id, yaw and footprint."""
        return {"scene": self.name, "objects": [o.to_json(full=True) for o in self.objects]}


# ---------------------------------------------------------------- listing and loading

def list_scenes() -> list[str]:
    """Names of the hand-authored scenes, sorted (``gen:SEED`` names are not listed)."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.yaml"))


def load_scene(name: str) -> Scene:
    """Load a scene by name (``office``), ``gen:SEED``, or a path to a YAML file."""
    from sim.scene_parse import parse_scene, read_yaml  # parse needs the model above

    if not isinstance(name, str) or not name.strip():
        raise UnknownSceneError(f"scene name must be a non-empty string, got {name!r}; "
                                f"known: {', '.join(list_scenes())}, gen:SEED")
    name = name.strip()
    if name.startswith("gen:"):
        from sim.gen import generate_spec
        seed_s = name[4:]
        try:
            seed = int(seed_s)
        except ValueError:
            raise UnknownSceneError(f"{name}: the seed after 'gen:' must be an integer, got {seed_s!r}") from None
        if seed < 0:
            raise UnknownSceneError(f"{name}: the seed must be >= 0")
        return parse_scene(generate_spec(seed), source=name)
    path = Path(name)
    if name.endswith((".yaml", ".yml")) or "/" in name:
        if not path.is_file():
            raise UnknownSceneError(f"scene file {name} does not exist")
    else:
        path = SCENES_DIR / f"{name}.yaml"
        if not path.is_file():
            raise UnknownSceneError(f"unknown scene {name!r}; known: {', '.join(list_scenes())}, "
                                    f"or gen:SEED (e.g. gen:7) for a generated one")
    return parse_scene(read_yaml(path), source=str(path))
