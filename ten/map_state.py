"""The TEN's map: the occupancy grid built from /scan, its costmap (rebuilt only when the grid
changed), the nav_msgs/OccupancyGrid for /map, Nav2 map files, and whether a goal lies on it."""
from __future__ import annotations

import math

import numpy as np

from agent.core.msgs import OccupancyGrid, stamp
from ten.config import TenConfig
from ten.costmap import Costmap, CostmapBuilder
from ten.mapping import OccupancyMap
from ten.robot_state import Pose2


class MapState:
    """Owns the occupancy map and its costmap; everything else asks it."""

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.map: OccupancyMap | None = None      # None until the first scan (or a loaded map)
        self.costmap: Costmap | None = None
        self._builder = CostmapBuilder(cfg)       # incremental: only the window a scan changed
        self._version: tuple[int, int] | int = -1  # (id(map), map.version) the costmap was built from
        self._built_t = -1e9                      # bus time of the last build
        self.plan_bounds: tuple[float, float, float, float] | None = None  # m, (x0, y0, x1, y1) of the floor plan
        self._plan_rooms: list = []              # ten.rooms.RoomArea of the plan: their outlines are walls
        self._plan_walls: np.ndarray | None = None  # their cells on the current grid (made on first use)
        self._plan_walls_key: tuple | None = None
        self._plan_version = 0                   # counts plan / grid changes of the wall mask

    def set_plan(self, polygons: list[np.ndarray]) -> None:
        """The floor plan's room outlines (map frame, m): their bounding box sizes a map not made yet."""
        pts = [np.asarray(p, float).reshape(-1, 2) for p in polygons]
        pts = [p for p in pts if len(p) and np.isfinite(p).all()]
        if pts:
            a = np.concatenate(pts)
            lo, hi = a.min(axis=0), a.max(axis=0)
            self.plan_bounds = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    def set_plan_rooms(self, rooms: list) -> None:
        """The floor plan's rooms (outlines and doors): unknown cells on their walls cost ``plan_wall_cost``."""
        self._plan_rooms = list(rooms)
        self._plan_walls_key = None

    def plan_walls(self) -> np.ndarray | None:
        """The plan's wall cells on the current grid (the same array while plan and grid are unchanged)."""
        m = self.map
        if m is None or not self._plan_rooms or self.cfg.plan_wall_cost <= 0:
            return None
        key = (m.shape, m.resolution, m.origin)
        if self._plan_walls_key != key:
            from ten.plan_walls import plan_wall_mask
            self._plan_walls = plan_wall_mask(self._plan_rooms, m.shape, m.resolution, m.origin)
            self._plan_walls_key = key
            self._plan_version += 1
        return self._plan_walls

    def first_extent(self, pose: Pose2) -> tuple[tuple[float, float], float]:
        """Centre (m) and side (m) of the map made at the first scan: the floor plan's box and the robot, grown
        by ``map_fit_margin``, when that is smaller than ``map_size`` (``map_fit``), else ``map_size`` around
        the robot. The side is an even number of cells, the centre on the cell grid."""
        c, r = self.cfg, self.cfg.resolution
        cx, cy, size = pose[0], pose[1], c.map_size
        b = self.plan_bounds
        if c.map_fit and b is not None:
            m = c.map_fit_margin
            x0, y0 = min(b[0], pose[0]) - m, min(b[1], pose[1]) - m
            x1, y1 = max(b[2], pose[0]) + m, max(b[3], pose[1]) + m
            fit = 2.0 * r * math.ceil(max(x1 - x0, y1 - y0) / (2.0 * r) - 1e-9)
            if fit < size:
                cx, cy, size = (x0 + x1) / 2.0, (y0 + y1) / 2.0, fit
        return (round(cx / r) * r, round(cy / r) * r), size

    def integrate_scan(self, pose: Pose2, sensor: Pose2, angle_min: float, angle_inc: float, ranges: np.ndarray,
                       range_min: float, range_max: float) -> None:
        """Ray-trace one scan taken by the sensor at map pose ``sensor``; the first one makes the map around
        the robot's ``pose`` (``first_extent``: the building when its floor plan is known)."""
        if self.map is None:
            centre, size = self.first_extent(pose)
            self.map = OccupancyMap(self.cfg, centre, size)
        self.map.integrate_scan(sensor, angle_min, angle_inc, ranges, range_min, range_max)

    def ensure_costmap(self, now: float, force: bool = False) -> Costmap | None:
        """The costmap of the current grid, rebuilt at most every ``costmap_period`` (or at once with
        ``force``) and never when the grid did not change; None before the first scan."""
        m = self.map
        if m is None:
            return None
        if self.costmap is not None and (id(m), m.version) == self._version:
            return self.costmap  # nothing new since the last build
        if force or self.costmap is None or now - self._built_t >= self.cfg.costmap_period:
            self.costmap = self._builder.build(m.occupied(), m.resolution, m.origin, m.unknown(), self.plan_walls(),
                                               self._plan_version)
            self._version, self._built_t = (id(m), m.version), now
        return self.costmap

    def outside(self, x: float, y: float, pose: Pose2 | None) -> str | None:
        """A reason when (x, y) lies outside the area the map covers (or, before the first scan, the square
        the map will cover around the robot at ``pose``), else None."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return f"the goal ({x}, {y}) is not finite"
        m = self.map
        if m is None:
            half = self.cfg.map_size / 2.0
            if pose is not None and (abs(x - pose[0]) > half or abs(y - pose[1]) > half):
                return f"the goal ({x:.1f}, {y:.1f}) is more than {half:.0f} m from me, outside my map"
            return None
        h, w = m.shape
        x0, y0 = m.origin
        x1, y1 = x0 + w * m.resolution, y0 + h * m.resolution
        if x0 <= x <= x1 and y0 <= y <= y1:
            return None
        return (f"the goal ({x:.1f}, {y:.1f}) is outside my map "
                f"(x {x0:.1f}..{x1:.1f} m, y {y0:.1f}..{y1:.1f} m)")

    def message(self, now: float) -> OccupancyGrid | None:
        """The current map as a nav_msgs/OccupancyGrid (None before the first scan)."""
        m = self.map
        if m is None:
            return None
        msg = OccupancyGrid(header=stamp(now, "map"))
        msg.info.resolution = m.resolution
        msg.info.height, msg.info.width = m.shape
        msg.info.origin.position.x, msg.info.origin.position.y = m.origin
        msg.data = m.to_ros_data()
        return msg

    def save(self, path_yaml: str, now: float) -> tuple[str, str]:
        """Write the map as Nav2 map_server PGM + YAML."""
        from ten.mapio import save_map
        msg = self.message(now)
        if msg is None:
            raise RuntimeError("no map yet: no scan has been received")
        return save_map(path_yaml, msg.data, msg.info.width, msg.info.height, msg.info.resolution,
                        (*self.map.origin, 0.0))

    def load(self, path_yaml: str, now: float) -> None:
        """Start from a saved map (replaces the current grid)."""
        from ten.mapio import load_map
        d = load_map(path_yaml)
        if self.map is None:
            self.map = OccupancyMap(self.cfg)
        self.map.load_ros_data(d["data"], d["width"], d["height"], d["resolution"], d["origin"][:2])
        self.ensure_costmap(now, force=True)
