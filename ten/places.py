"""Place classification from the live map: available directions -> intersection types (000, Table VI).

Around the robot, with the hallway axis as "forward", rays on known-free cells
measure the free length ahead and, at along-track offsets s, to the left and
right. Contiguous offsets whose side ray reaches ``route_side_min`` form an
opening (s0, s1); openings at least ``route_branch_width`` wide are branches
(narrower ones are doors). A direction is available when a branch spans the
robot's position (or, for forward/backward, the hallway continues
``route_forward_min``). Indoor hallways are assumed Manhattan: the axis is the
dominant wall orientation snapped to the robot's heading.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ten.config import TenConfig

# Table VI: (forward, backward, left, right) available -> intersection types
TABLE_VI: dict[tuple[bool, bool, bool, bool], tuple[str, ...]] = {
    (False, False, False, True): ("int-R",), (False, False, True, False): ("int-L",),
    (False, False, True, True): ("hallway", "int-L", "int-R"), (False, True, False, False): ("end", "int-B"),
    (False, True, False, True): ("int-R", "end", "int-B", "elbow"),
    (False, True, True, False): ("int-L", "end", "int-B", "elbow"),
    (False, True, True, True): ("int-L", "int-R", "end", "int-B"), (True, False, False, False): ("hallway",),
    (True, False, False, True): ("int-R",), (True, False, True, False): ("int-L",),
    (True, False, True, True): ("int-L", "int-R"), (True, True, False, False): ("hallway", "int-B"),
    (True, True, False, True): ("int-R", "int-B"), (True, True, True, False): ("int-L", "int-B"),
    (True, True, True, True): ("int-L", "int-R", "int-B"), (False, False, False, False): (),
}


def intersection_types(forward: bool, backward: bool, left: bool, right: bool) -> tuple[str, ...]:
    """Table VI of the dialogue-navigation paper."""
    return TABLE_VI[(bool(forward), bool(backward), bool(left), bool(right))]


def ray_length(free: np.ndarray, resolution: float, origin, x: float, y: float, angle: float, max_len: float) -> float:
    """Free distance (m) from (x, y) along ``angle`` over known-free cells (stops at anything else)."""
    step = resolution * 0.5
    n = int(max_len / step)
    ts = np.arange(1, n + 1) * step
    cols = np.floor((x + ts * math.cos(angle) - origin[0]) / resolution).astype(int)
    rows = np.floor((y + ts * math.sin(angle) - origin[1]) / resolution).astype(int)
    H, W = free.shape
    ok = (rows >= 0) & (rows < H) & (cols >= 0) & (cols < W)
    good = np.zeros(n, bool)
    good[ok] = free[rows[ok], cols[ok]]
    bad = np.nonzero(~good)[0]
    return float(ts[bad[0]] - step) if bad.size else float(max_len)


def dominant_axis(occupied: np.ndarray, resolution: float, origin, x: float, y: float, radius: float = 3.0) -> float | None:
    """Wall orientation modulo 90° (rad in [0, π/2)) from occupied cells near (x, y); None when too few."""
    r, c = int((y - origin[1]) / resolution), int((x - origin[0]) / resolution)
    k = int(radius / resolution)
    sub = occupied[max(r - k, 0): r + k + 1, max(c - k, 0): c + k + 1]
    pts = np.argwhere(sub).astype(float) * resolution
    if len(pts) < 20:
        return None
    best, best_a = -1.0, 0.0
    for a in np.radians(np.arange(0.0, 90.0, 2.0)):
        ca, sa = math.cos(a), math.sin(a)
        u = pts[:, 1] * ca + pts[:, 0] * sa
        v = -pts[:, 1] * sa + pts[:, 0] * ca
        score = float((np.bincount(((u - u.min()) / 0.1).astype(int)) ** 2).sum()
                      + (np.bincount(((v - v.min()) / 0.1).astype(int)) ** 2).sum())
        if score > best:
            best, best_a = score, float(a)
    return best_a


def snap_heading(yaw: float, axis: float | None) -> float:
    """The hallway direction (axis + k·90°) closest to ``yaw``; ``yaw`` itself when no axis is known."""
    if axis is None:
        return yaw
    k = round((yaw - axis) / (math.pi / 2))
    # atan2(sin, cos), not agent.core.geometry.wrap: the two round differently (and wrap maps +pi to -pi),
    # and the route suite's headings are compared bit for bit
    return math.atan2(math.sin(axis + k * math.pi / 2), math.cos(axis + k * math.pi / 2))


@dataclass
class Place:
    """What the map shows around the robot, in hallway coordinates (s along the axis, m)."""
    forward: float                       # m of free space ahead along the axis
    backward: float                      # m behind
    left: list[tuple[float, float]] = field(default_factory=list)   # openings (s0, s1) on the left
    right: list[tuple[float, float]] = field(default_factory=list)  # openings on the right
    lateral: float = 0.0                 # m, hallway centre to the left of the robot (+) or right (-)

    def openings(self, side: str, min_width: float) -> list[tuple[float, float]]:
        runs = self.left if side == "left" else self.right
        return [r for r in runs if r[1] - r[0] >= min_width]

    def side_here(self, side: str, cfg: TenConfig, reach: float = 0.5) -> tuple[float, float] | None:
        """The branch on ``side`` spanning the robot's position (within ``reach`` m), if any."""
        for s0, s1 in self.openings(side, cfg.route_branch_width):
            if s0 - reach <= 0.0 <= s1 + reach:
                return (s0, s1)
        return None

    def directions(self, cfg: TenConfig) -> tuple[bool, bool, bool, bool]:
        """(forward, backward, left, right) available here."""
        return (self.forward >= cfg.route_forward_min, self.backward >= cfg.route_forward_min,
                self.side_here("left", cfg) is not None, self.side_here("right", cfg) is not None)

    def types(self, cfg: TenConfig) -> tuple[str, ...]:
        return intersection_types(*self.directions(cfg))


def _runs(mask: np.ndarray, s: np.ndarray, ds: float) -> list[tuple[float, float]]:
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if (not m or i == len(mask) - 1) and start is not None:
            end = i if m else i - 1
            out.append((float(s[start] - ds / 2), float(s[end] + ds / 2)))
            start = None
    return out


def classify(free: np.ndarray, resolution: float, origin, x: float, y: float, heading: float,
             cfg: TenConfig, behind: float = 1.0) -> Place:
    """The Place at (x, y) facing ``heading`` on a known-free mask."""
    probe = cfg.route_probe
    ux, uy = math.cos(heading), math.sin(heading)
    lx, ly = -uy, ux
    fwd = min(ray_length(free, resolution, origin, x + o * lx, y + o * ly, heading, probe) for o in (-0.1, 0.0, 0.1))
    back = ray_length(free, resolution, origin, x, y, heading + math.pi, probe)
    ds = 0.1
    s = np.arange(-behind, min(probe, fwd + 0.5) + 1e-9, ds)
    left = np.array([ray_length(free, resolution, origin, x + si * ux, y + si * uy, heading + math.pi / 2, probe) for si in s])
    right = np.array([ray_length(free, resolution, origin, x + si * ux, y + si * uy, heading - math.pi / 2, probe) for si in s])
    dl, dr = left[np.abs(s) < 0.3].min(initial=probe), right[np.abs(s) < 0.3].min(initial=probe)
    lateral = (dl - dr) / 2.0 if dl < 2.5 and dr < 2.5 else 0.0
    return Place(fwd, back, _runs(left >= cfg.route_side_min, s, ds), _runs(right >= cfg.route_side_min, s, ds), lateral)
