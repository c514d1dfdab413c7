"""Next best view: where to look from to fix the axes of an object memory has not localised.

An object memory has not localised keeps a box axis its views could not pin down: a face it never
turned toward the camera (seen from one side only), a silhouette cut by the image border (too close,
too tall, at the edge of the view) or hidden behind something nearer. A view that (a) comes from a
bearing well away from the ones it was already seen from (60–120° ideally: the hidden extent then shows
as a silhouette, the hidden face turns toward the camera), (b) holds the whole box, grown by what is
still uncertain, inside the image and (c) is not blocked by other objects memory knows, fixes it.

Everything here uses memory's own estimate, the camera positions memory kept for the object and the
other memory objects, never ground truth. Free space is the caller's (its map): pass `is_free(x, y)`
and `line_of_sight(...)`, or take several candidates and try them in order.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

from agent.core.geometry import rot_z
from vlmnode.memory import MemObject

_CORNERS = np.array([[sx, sy, sz] for sx in (-.5, .5) for sy in (-.5, .5) for sz in (-.5, .5)])


@dataclass(frozen=True)
class ViewCandidate:
    """A robot base pose (map frame) facing an object's estimate, and why it was chosen."""
    x: float
    y: float
    yaw: float  # rad, base heading: toward the estimate
    distance: float  # m, camera to the estimate in the floor plane
    bearing: float  # rad, direction estimate → camera
    gap: float  # rad, angle to the nearest bearing the object was already seen from (pi when never seen)
    in_view: float  # share of the (grown) box's image outline predicted inside the image
    blocked: float  # share of sight lines to the box predicted blocked by other memory objects
    score: float  # lower is better

    def pose(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.yaw)

    def to_json(self) -> dict:
        return {"x": round(self.x, 3), "y": round(self.y, 3), "yaw": round(self.yaw, 4),
                "distance": round(self.distance, 3), "bearing": round(self.bearing, 4),
                "gap_deg": round(math.degrees(self.gap), 1), "in_view": round(self.in_view, 3),
                "blocked": round(self.blocked, 3), "score": round(self.score, 3)}


@dataclass(frozen=True)
class CameraModel:
    """What the planner needs of the robot's camera (defaults: the simulated TurtleBot camera)."""
    hfov_deg: float = 65.0
    vfov_deg: float = 51.1
    height: float = 0.40  # m above the floor
    pitch_deg: float = 5.0  # positive = down
    forward: float = 0.03  # m, camera ahead of the base centre

    @staticmethod
    def from_intrinsics(k: np.ndarray, width: int, height: int, t_base_cam: np.ndarray) -> "CameraModel":
        """From K, the image size and the base → optical-camera transform (optical z = viewing axis)."""
        k, t = np.asarray(k, float), np.asarray(t_base_cam, float)
        return CameraModel(hfov_deg=math.degrees(2 * math.atan(width / 2 / k[0, 0])),
                           vfov_deg=math.degrees(2 * math.atan(height / 2 / k[1, 1])), height=float(t[2, 3]),
                           pitch_deg=math.degrees(math.asin(max(-1.0, min(1.0, -t[2, 2])))),
                           forward=float(np.hypot(t[0, 3], t[1, 3])))

    @staticmethod
    def from_frame(k: np.ndarray, shape: tuple[int, int], t_map_cam: np.ndarray,
                   forward: float = 0.0) -> "CameraModel":
        """From a frame's K, image shape (h, w) and camera pose in the map (the map's z is up, floor at 0)."""
        k, t = np.asarray(k, float), np.asarray(t_map_cam, float)
        return CameraModel(hfov_deg=math.degrees(2 * math.atan(shape[1] / 2 / k[0, 0])),
                           vfov_deg=math.degrees(2 * math.atan(shape[0] / 2 / k[1, 1])), height=float(t[2, 3]),
                           pitch_deg=math.degrees(math.asin(max(-1.0, min(1.0, -t[2, 2])))), forward=forward)

    def cameras(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (N, 3) and rows right/down/forward (N, 3, 3) of the camera on bases at (N, 3) poses
        (x, y, yaw)."""
        poses = np.asarray(poses, float).reshape(-1, 3)
        c = np.array([math.cos(a) for a in poses[:, 2].tolist()])  # libm, as the scalar version (not numpy's SIMD)
        s = np.array([math.sin(a) for a in poses[:, 2].tolist()])
        p = math.radians(self.pitch_deg)
        cp, sp = math.cos(p), math.sin(p)
        rows = np.empty((len(poses), 3, 3))
        rows[:, 0, 0], rows[:, 0, 1], rows[:, 0, 2] = s, -c, 0.0  # right
        rows[:, 1, 0], rows[:, 1, 1], rows[:, 1, 2] = -sp * c, -sp * s, -cp  # down (= -up)
        rows[:, 2, 0], rows[:, 2, 1], rows[:, 2, 2] = cp * c, cp * s, -sp  # forward
        pos = np.stack([poses[:, 0] + self.forward * c, poses[:, 1] + self.forward * s,
                        np.full(len(poses), self.height)], axis=1)
        return pos, rows

    def in_view(self, poses: np.ndarray, pts: np.ndarray, margin: float = 0.9) -> np.ndarray:
        """Per base pose (rows of (N, 3)): share of the image-plane bounding box of `pts` (map frame) inside
        the image (0 when any is behind the camera)."""
        pos, rows = self.cameras(poses)
        pc = (np.asarray(pts, float)[None, :, :] - pos[:, None, :]) @ rows.transpose(0, 2, 1)  # (N, P, 3)
        behind = np.any(pc[:, :, 2] < 0.1, axis=1)
        z = np.where(pc[:, :, 2] < 0.1, 1.0, pc[:, :, 2])
        u, v = pc[:, :, 0] / z, pc[:, :, 1] / z
        th, tv = math.tan(math.radians(self.hfov_deg) / 2) * margin, math.tan(math.radians(self.vfov_deg) / 2) * margin
        u0, u1, v0, v1 = u.min(axis=1), u.max(axis=1), v.min(axis=1), v.max(axis=1)
        area = np.maximum(u1 - u0, 1e-9) * np.maximum(v1 - v0, 1e-9)
        inside = (np.maximum(0.0, np.minimum(u1, th) - np.maximum(u0, -th))
                  * np.maximum(0.0, np.minimum(v1, tv) - np.maximum(v0, -tv)))
        return np.where(behind, 0.0, inside / area)


def seen_bearings(m: MemObject) -> np.ndarray:
    """(n,) rad, directions from the current estimate to the cameras that saw the object."""
    if not m.views:
        return np.zeros(0)
    v = np.asarray(m.views, float)
    return np.arctan2(v[:, 1] - m.position[1], v[:, 0] - m.position[0])


def needs_view(m: MemObject) -> bool:
    """Is another viewpoint worth going to: the object is not localised (and not gone)?"""
    return not m.localised and not m.stale


def _ang(a, b) -> np.ndarray:
    return np.abs(np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi)


def _spread(m: MemObject, cap: float = 0.4) -> np.ndarray:
    """(3,) m, box-frame half-width of what memory still allows per axis (0 where fixed; capped)."""
    if m.fusion is None:
        return np.zeros(3)
    return np.minimum(np.nan_to_num(m.fusion.spread(), posinf=cap), cap)


def _open_axes(m: MemObject, spread: np.ndarray, tol: float) -> np.ndarray:
    """Unit floor-plane directions (k, 2) of the box axes memory has not fixed."""
    r = rot_z(m.yaw)[:2, :2]
    return np.array([r[:, a] for a in range(2) if spread[a] > tol]).reshape(-1, 2)


class _Boxes:
    """Occluding boxes (centre, size, yaw) in a stacked form: sight-line tests against all of them at once."""

    def __init__(self, boxes: Sequence[tuple[np.ndarray, np.ndarray, float]], targets: np.ndarray):
        self.n = len(boxes)
        if not self.n:
            return
        self.c = np.array([b[0] for b in boxes], float)                      # (B, 3)
        self.r = np.array([rot_z(b[2]) for b in boxes], float)               # (B, 3, 3)
        self.h = np.array([np.asarray(b[1], float) / 2 for b in boxes])      # (B, 3)
        # the targets in every box's frame, once: (B, T, 3)
        self.t = np.einsum("bti,bij->btj", targets[None, :, :] - self.c[:, None, :], self.r)

    def blocked(self, cams: np.ndarray, tol: float = 0.05) -> np.ndarray:
        """Per camera position (rows of (N, 3)): share of the segments camera → target through one of the boxes."""
        cams = np.asarray(cams, float).reshape(-1, 3)
        if not self.n:
            return np.zeros(len(cams))
        o = np.einsum("nbi,bij->nbj", cams[:, None, :] - self.c[None], self.r)[:, :, None, :]  # (N, B, 1, 3)
        d = self.t[None] - o                                                          # (N, B, T, 3) directions
        h = self.h[None, :, None, :]
        par = np.abs(d) < 1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (-h - o) / d, (h - o) / d
        t1 = np.where(par, np.where(np.abs(o) <= h, -np.inf, np.inf), t1)
        t2 = np.where(par, np.inf, t2)  # parallel: inside the slab always, outside never
        t_in = np.max(np.minimum(t1, t2), axis=3)
        t_out = np.min(np.maximum(t1, t2), axis=3)
        length = np.linalg.norm(d, axis=3)
        # entered before reaching the target (short of it by more than tol) and not from inside
        hit = (t_in <= t_out) & (t_in > 0) & (t_in * length < length - tol)
        return hit.any(axis=1).mean(axis=1)


def candidate_views(m: MemObject, is_free: Callable[[float, float], bool] | None = None, *,
                    others: Iterable[MemObject] = (), distances: Iterable[float] = (1.0, 1.5, 2.0, 2.5),
                    far_distances: Iterable[float] = (3.0, 3.5, 4.0, 4.5, 5.0), bearing_step_deg: float = 15.0,
                    gap_deg: tuple[float, float] = (60.0, 120.0), min_gap_deg: float = 15.0,
                    camera: CameraModel | None = None,
                    line_of_sight: Callable[[float, float, float, float], bool] | None = None,
                    limit: int | None = None) -> list[ViewCandidate]:
    """Ranked robot poses to look at `m` from (best first), from memory's estimate and kept viewpoints.

    Candidates lie on rings of `distances` (camera to estimate, floor plane) around the estimate, the base
    facing it, at every `bearing_step_deg` whose angle to the bearings already seen from is at least
    `min_gap_deg` (a repeat of a view adds nothing). Ranking, lower score first:
    - bearing: a gap inside `gap_deg` (60–120°) costs 0 at 90° to 1 at the band's ends; outside the band
      1 more plus 1 per 30° beyond it (such views rank after in-band ones that hold the box in view);
    - view: the box, grown by memory's remaining spread, predicted inside the image (`camera`):
      0 when whole, else 1 + 3 × the share outside; `far_distances` (used when the box does not fit
      nearer, e.g. a window high on a wall) cost 0.5 more;
    - occlusion: 3 × the share of sight lines to the box that pass through `others` (memory objects);
    - open axes: where memory knows which floor-plane axes are still open, up to 1 for looking at 45°
      to them rather than along or straight across;
    - range: 0.1 per metre (nearer sees more pixels).
    The caller's map decides what is possible: `is_free(x, y)` (base position) and
    `line_of_sight(cam_x, cam_y, target_x, target_y)`; None keeps all.
    """
    cam = camera or CameraModel()
    cx, cy = float(m.position[0]), float(m.position[1])
    seen = seen_bearings(m)
    spread = _spread(m)
    size = np.maximum(np.asarray(m.size, float), 0.05)
    r3 = rot_z(m.yaw)
    grown = (_CORNERS * (size + 2 * spread)) @ r3.T + m.position  # where the box may still be
    sight_pts = np.vstack([m.position, (_CORNERS * size * 0.8) @ r3.T + m.position])
    distances, far_distances = tuple(distances), tuple(far_distances)
    rings_max = max([*distances, *far_distances, 0.0]) + cam.forward + float(np.linalg.norm(size[:2]))
    boxes = [(np.asarray(o.position, float), np.maximum(np.asarray(o.size, float), 0.02), float(o.yaw))
             for o in others if o.id != m.id and not o.stale and np.all(np.asarray(o.size) > 0)
             # sight lines stay within the rings: boxes wholly beyond them cannot block any
             and math.hypot(o.position[0] - cx, o.position[1] - cy) <= rings_max + float(np.linalg.norm(o.size[:2]))]
    occluders = _Boxes(boxes, sight_pts)
    open_axes = _open_axes(m, spread, 0.05)
    lo_gap, hi_gap = (math.radians(g) for g in gap_deg)
    rings = [(float(d), 0.0) for d in distances] + [(float(d), 0.5) for d in far_distances]
    cand = []  # (bx, by, yaw, dist, bearing, gap, gap_pen, axis_pen, ring extra) passing the map checks
    for b in np.radians(np.arange(0.0, 360.0, bearing_step_deg)):
        gap = float(_ang(b, seen).min()) if len(seen) else math.pi
        if len(seen) and gap < math.radians(min_gap_deg) - 1e-9:
            continue
        if not len(seen):
            gap_pen = 0.0
        elif lo_gap - 1e-9 <= gap <= hi_gap + 1e-9:
            gap_pen = abs(gap - (lo_gap + hi_gap) / 2) / ((hi_gap - lo_gap) / 2)
        else:
            gap_pen = 1.0 + (lo_gap - gap if gap < lo_gap else gap - hi_gap) / math.radians(30)
        d_cam = np.array([math.cos(b), math.sin(b)])  # estimate → camera
        if len(open_axes):
            c = np.abs(open_axes @ d_cam)  # 1: looking along the open axis, 0: straight across it
            axis_pen = float(np.max(np.minimum(c, 1 - c))) * 2
        else:
            axis_pen = 0.0
        depth_half = float(np.abs(r3[:2, :2].T @ d_cam) @ (size[:2] / 2))
        for dist, extra in rings:
            if dist <= depth_half + 0.3:  # the base would stand (almost) on it
                continue
            camx, camy = cx + dist * d_cam[0], cy + dist * d_cam[1]
            bx, by = camx + cam.forward * d_cam[0], camy + cam.forward * d_cam[1]
            yaw = math.atan2(cy - by, cx - bx)
            if is_free is not None and not is_free(bx, by):
                continue
            if line_of_sight is not None and not line_of_sight(camx, camy, cx, cy):
                continue
            cand.append((bx, by, yaw, dist, float(b), gap, gap_pen, axis_pen, extra))
    out = []
    if cand:  # image fit and occlusion of every candidate at once (one call: ~100 poses x boxes x sight lines)
        poses = np.array([k[:3] for k in cand], float)
        frac = cam.in_view(poses, grown)
        blk = occluders.blocked(cam.cameras(poses)[0])
        for k, f, bl in zip(cand, frac, blk):
            bx, by, yaw, dist, b, gap, gap_pen, axis_pen, extra = k
            view_pen = (0.0 if f >= 0.999 else 1.0 + 3.0 * (1.0 - f)) + extra
            score = gap_pen + view_pen + 3.0 * float(bl) + axis_pen + 0.1 * dist
            out.append(ViewCandidate(float(bx), float(by), float(yaw), dist, float(math.remainder(b, 2 * math.pi)),
                                     gap, float(f), float(bl), float(score)))
    out.sort(key=lambda c: c.score)
    return out[:limit] if limit is not None else out


def next_view(m: MemObject, is_free: Callable[[float, float], bool] | None = None, **kw) -> ViewCandidate | None:
    """The best candidate view of `m`, or None when it needs none (localised, stale) or none is possible."""
    if not needs_view(m):
        return None
    c = candidate_views(m, is_free, limit=1, **kw)
    return c[0] if c else None
