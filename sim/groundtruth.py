"""Ground truth for ``bench`` and the oracle perception: grids, reachability, visibility, top-down views.

Nothing here is published to the robot's own nodes except through the SimNode's
oracle topics; the benchmark imports it directly.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy import ndimage

from sim.geometry2d import Obstacles
from sim.scene import Scene

if TYPE_CHECKING:  # avoid importing SAPIEN for grid-only users
    from sim.world import World

ROBOT_RADIUS = 0.105  # m, TurtleBot3 Burger footprint


def grid_frame(scene: Scene, res: float = 0.05, margin: float = 0.5) -> tuple[tuple[float, float], tuple[int, int]]:
    """Origin (x, y of the grid's lower-left corner, snapped to ``res``) and (rows, cols) covering the scene."""
    x0, y0, x1, y1 = scene.bounds(margin=margin)
    ox, oy = math.floor(x0 / res) * res, math.floor(y0 / res) * res
    return (round(ox, 6), round(oy, 6)), (int(math.ceil((y1 - oy) / res)), int(math.ceil((x1 - ox) / res)))


def occupancy_grid(scene: Scene, res: float = 0.05, inflate: float = 0.0) -> tuple[np.ndarray, tuple[float, float]]:
    """Ground-truth occupancy (bool rows=y, True = occupied) and its origin; cell centre = origin + (c+.5, r+.5)*res."""
    if not res > 0:
        raise ValueError(f"grid resolution must be > 0 m, got {res}")
    origin, shape = grid_frame(scene, res)
    return scene.obstacles().rasterize(origin, shape, res, inflate=inflate), origin


def wall_grid(scene: Scene, res: float = 0.05) -> np.ndarray:
    """Cells of walls and door jambs alone (no furniture), on :func:`occupancy_grid`'s frame."""
    origin, shape = grid_frame(scene, res)
    return Obstacles([w.rect() for w in scene.walls] + list(scene.door_jambs)).rasterize(origin, shape, res)


def world_to_cell(x: float, y: float, origin: tuple[float, float], res: float) -> tuple[int, int]:
    """(row, col) of the cell containing map point (x, y)."""
    return int(math.floor((y - origin[1]) / res)), int(math.floor((x - origin[0]) / res))


def cell_to_world(row: int, col: int, origin: tuple[float, float], res: float) -> tuple[float, float]:
    return origin[0] + (col + 0.5) * res, origin[1] + (row + 0.5) * res


def reachable_mask(scene: Scene, start: tuple[float, float] | None = None, res: float = 0.05,
                   radius: float = ROBOT_RADIUS) -> tuple[np.ndarray, tuple[float, float]]:
    """Cells the robot centre can reach from ``start`` (default: the scene start) without touching anything."""
    free = ~occupancy_grid(scene, res, inflate=radius)[0]
    origin = grid_frame(scene, res)[0]
    sx, sy = (scene.start[0], scene.start[1]) if start is None else start
    r, c = world_to_cell(sx, sy, origin, res)
    if not (0 <= r < free.shape[0] and 0 <= c < free.shape[1]) or not free[r, c]:
        return np.zeros_like(free), origin
    labels, _ = ndimage.label(free)
    return labels == labels[r, c], origin


def free_components(scene: Scene, res: float = 0.05, radius: float = ROBOT_RADIUS, min_cells: int = 20) -> int:
    """Number of connected free-space regions (inside the building) of at least ``min_cells`` cells."""
    free = ~occupancy_grid(scene, res, inflate=radius)[0]
    labels, n = ndimage.label(free)
    sizes = ndimage.sum(np.ones_like(labels), labels, index=np.arange(1, n + 1))
    edge = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    return int(sum(1 for i, s in enumerate(sizes, start=1) if s >= min_cells and i not in edge))


def goal_point(scene: Scene, object_id: str, res: float = 0.05, radius: float = ROBOT_RADIUS,
               start: tuple[float, float] | None = None) -> tuple[float, float] | None:
    """The reachable point nearest to the object's footprint (DESIGN §6 goal g); None if unreachable."""
    reach, origin = reachable_mask(scene, start, res, radius)
    rows, cols = np.nonzero(reach)
    if rows.size == 0:
        return None
    xs, ys = origin[0] + (cols + 0.5) * res, origin[1] + (rows + 0.5) * res
    d = Obstacles([scene.object(object_id).rect()]).distances(xs, ys)[:, 0]
    i = int(np.argmin(d))
    return float(xs[i]), float(ys[i])


def seg_to_object(scene: Scene) -> dict[int, str]:
    """Segmentation id -> object id (0, structure/floor/nothing, is not in the map)."""
    return scene.by_seg_id()


def visible_objects(world_or_scene: "World | Scene", pose: tuple[float, float, float],
                    min_pixels: int = 30, max_range: float = 6.0) -> list[str]:
    """Ids of objects visible from base pose ``pose``: exact via a segmentation render for a World,
    approximate 2-D line-of-sight (walls and tall furniture occlude) for a bare Scene, within the default
    camera's (``SimConfig``) vertical view: nothing wholly under the picture's bottom edge (right in front
    of a camera high up and pitched down) or above its top edge (on top of a tall shelf)."""
    if isinstance(world_or_scene, Scene):
        return _visible_by_rays(world_or_scene, pose, max_range)
    world = world_or_scene
    _, depth, seg = world.render(pose)
    seg = np.where((depth > 0) & (depth <= max_range), seg, 0)
    counts = np.bincount(seg.ravel(), minlength=len(world.scene.objects) + 1)
    lut = world.scene.by_seg_id()
    return [lut[i] for i in np.flatnonzero(counts >= min_pixels) if i in lut]


def _vertical_view() -> tuple[float, float, float]:
    """(camera height m, lowest and highest elevation rad of the picture) of the default camera."""
    from sim.config import SimConfig
    c = SimConfig()
    half_v = math.atan((c.height / 2.0) / ((c.width / 2.0) / math.tan(math.radians(c.hfov_deg) / 2.0)))
    pitch = math.radians(c.cam_pitch_deg)
    return c.cam_z, -pitch - half_v, half_v - pitch


def _in_vertical_view(o, d: float, view: tuple[float, float, float]) -> bool:
    """Some of the object's height, ``d`` m away, lies between the picture's bottom and top edges."""
    z, lo, hi = view
    bottom, top = float(o.position[2]) - float(o.size[2]) / 2.0, float(o.position[2]) + float(o.size[2]) / 2.0
    d = max(d, 1e-3)
    return math.atan2(top - z, d) >= lo and math.atan2(bottom - z, d) <= hi


def _visible_by_rays(scene: Scene, pose: tuple[float, float, float], max_range: float,
                     hfov_deg: float = 65.0) -> list[str]:
    x, y, yaw = pose
    view = _vertical_view()
    occluders = [r for r in scene.obstacles().rects
                 if not any(o.id == r.owner and o.height < 1.2 for o in scene.objects)]
    occ = Obstacles(occluders)
    out = []
    for o in scene.objects:
        pts = np.vstack([o.footprint(), [o.position[:2]]])
        seen = False
        for px, py in pts:
            # pull sample points slightly inside so the object's own rect does not occlude them
            px, py = px + 0.1 * (o.position[0] - px), py + 0.1 * (o.position[1] - py)
            d = math.hypot(px - x, py - y)
            ang = math.atan2(py - y, px - x)
            if d > max_range or abs((ang - yaw + math.pi) % (2 * math.pi) - math.pi) > math.radians(hfov_deg / 2):
                continue
            if not _in_vertical_view(o, d, view):
                continue
            r, idx = occ.raycast(x, y, np.array([ang]), d)
            if not np.isfinite(r[0]) or occ.owners[int(idx[0])] == o.id:
                seen = True
                break
        if seen:
            out.append(o.id)
    return out


def topdown_image(scene: Scene, px_per_m: float = 40.0, labels: bool = True,
                  pose: tuple[float, float, float] | None = None) -> np.ndarray:
    """RGB uint8 top-down map (north up): walls, object footprints in their colours, ids, robot start."""
    from PIL import Image, ImageDraw

    x0, y0, x1, y1 = scene.bounds(margin=0.3)
    W, H = int(math.ceil((x1 - x0) * px_per_m)), int(math.ceil((y1 - y0) * px_per_m))
    img = Image.new("RGB", (W, H), (250, 250, 250))
    dr = ImageDraw.Draw(img)

    def px(p):
        return [((float(a) - x0) * px_per_m, (y1 - float(b)) * px_per_m) for a, b in p]

    for room in scene.rooms:
        dr.polygon(px(room.polygon), fill=(232, 228, 220), outline=(200, 200, 200))
        cx, cy = room.centroid()
        if labels:
            dr.text(px([(cx, cy)])[0], room.name, fill=(150, 150, 150))
    for w in scene.walls:
        dr.polygon(px(w.rect().corners()), fill=(60, 60, 60))
    for j in scene.door_jambs:
        dr.polygon(px(j.corners()), fill=(90, 60, 30))
    order = sorted(scene.objects, key=lambda o: (o.support is not None, o.z_min))
    for o in order:
        col = tuple(int(255 * c) for c in o.color)
        dr.polygon(px(o.footprint()), fill=col, outline=(0, 0, 0))
    if labels:
        for o in order:
            u, v = px([o.position[:2]])[0]
            dr.text((u + 2, v + 2), o.id, fill=(0, 0, 0))
    sx, sy, syaw = scene.start if pose is None else pose
    u, v = px([(sx, sy)])[0]
    r = ROBOT_RADIUS * px_per_m
    dr.ellipse([u - r, v - r, u + r, v + r], outline=(255, 0, 255), width=2)
    dr.line([u, v, u + 2 * r * math.cos(syaw), v - 2 * r * math.sin(syaw)], fill=(255, 0, 255), width=2)
    return np.asarray(img, dtype=np.uint8).copy()
