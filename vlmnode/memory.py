"""Object memory: per-frame observations fused into stable map-frame objects, persisted atomically."""
from __future__ import annotations

import json
import logging
import os
import tempfile
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from vlmnode.boxfit import AxisEvidence, AxisFusion
from vlmnode.projection import aabb
from vlmnode.validate import finite_size, position_problem

log = logging.getLogger("nacbot.vlm.memory")
FORMAT_VERSION = 2
READABLE_VERSIONS = (1, 2)  # version 1 files (no per-axis state) still load


@dataclass
class Observation:
    """One detection after back-projection: where it is in the map according to this frame."""
    label: str
    confidence: float
    position: np.ndarray  # m, map frame, this frame's estimate of the box centre
    uncertain: bool = False
    attributes: list[str] = field(default_factory=list)
    size: np.ndarray | None = None  # m, known extent (oracle) or None
    yaw: float = 0.0  # rad
    points: np.ndarray | None = None  # map-frame surface points (models mode box fitting)
    bbox: list[int] = field(default_factory=list)
    mask_area: int = 0  # px
    object_id: str | None = None  # stable scene id (oracle)
    room: str | None = None
    quality: float | np.ndarray = 1.0  # weight of this estimate in the fusion (scalar or per map axis)
    evidence: AxisEvidence | None = None  # per-axis constraints of a known-size box (vlmnode.boxfit)
    border_cut: bool = False  # its mask touched the image border
    occluded: bool = False  # part of its outline lay next to something nearer
    cam_pos: np.ndarray | None = None  # map-frame camera position of the frame that saw it


@dataclass
class MemObject:
    """A fused map-frame object."""
    id: str
    label: str
    position: np.ndarray
    size: np.ndarray
    confidence: float
    yaw: float = 0.0
    attributes: list[str] = field(default_factory=list)
    attr_counts: dict[str, int] = field(default_factory=dict)
    count: int = 0  # frames in which it was seen
    unsure: int = 0  # of those, frames whose detection was uncertain (the backend's own threshold)
    first_seen: float = 0.0
    last_seen: float = 0.0
    stale: bool = False
    misses: int = 0  # consecutive frames in which it should have been seen and was not
    room: str | None = None
    uncertain: bool = False
    bbox: list[int] = field(default_factory=list)
    size_known: bool = False
    weight: np.ndarray = field(default_factory=lambda: np.zeros(3))  # per-axis fusion weight
    cloud: np.ndarray | None = None
    last_obs_pos: np.ndarray | None = None  # previous frame's raw estimate (instability)
    last_obs_t: float = -1.0
    fusion: AxisFusion | None = None  # per-axis fused state (known-size boxes with evidence)
    localised: bool = True  # every axis fixed by a face (or squeezed by the views' intervals)
    views: list[list[float]] = field(default_factory=list)  # map-frame camera positions that saw it (newest last)
    last_seen_wall: float | None = None  # s, Unix time of the last sighting (persisted: bus time restarts at 0)

    def to_json(self) -> dict:
        """The `/vlm/objects` entry (DESIGN §2 fields plus extras)."""
        return {"id": self.id, "label": self.label, "confidence": round(float(self.confidence), 4),
                "position": [round(float(v), 4) for v in self.position], "bbox": list(self.bbox),
                "last_seen": round(float(self.last_seen), 3), "attributes": list(self.attributes),
                "size": [round(float(v), 4) for v in self.size], "yaw": round(float(self.yaw), 4),
                "count": int(self.count), "stale": bool(self.stale), "room": self.room,
                "uncertain": bool(self.uncertain), "localised": bool(self.localised)}

    def state(self) -> dict:
        """Everything needed to restore this object after a restart."""
        d = self.to_json()
        d.update(first_seen=self.first_seen, misses=self.misses, attr_counts=self.attr_counts, unsure=self.unsure,
                 size_known=self.size_known, weight=[float(v) for v in np.broadcast_to(self.weight, 3)],
                 cloud=None if self.cloud is None else np.round(self.cloud, 4).tolist(),
                 fusion=None if self.fusion is None else self.fusion.state(),
                 views=[[round(float(v), 3) for v in c] for c in self.views],
                 last_seen_wall=self.last_seen_wall)
        return d

    @staticmethod
    def from_state(d: dict) -> "MemObject":
        return MemObject(
            id=str(d["id"]), label=str(d["label"]), position=np.asarray(d["position"], float),
            size=np.asarray(d.get("size") or [0, 0, 0], float), confidence=float(d.get("confidence", 0.0)),
            yaw=float(d.get("yaw", 0.0)), attributes=list(d.get("attributes") or []),
            attr_counts=dict(d.get("attr_counts") or {}), count=int(d.get("count", 0)),
            unsure=int(d.get("unsure", 0)),
            first_seen=float(d.get("first_seen", 0.0)), last_seen=float(d.get("last_seen", 0.0)),
            stale=bool(d.get("stale", False)), misses=int(d.get("misses", 0)), room=d.get("room"),
            uncertain=bool(d.get("uncertain", False)), bbox=list(d.get("bbox") or []),
            size_known=bool(d.get("size_known", False)),
            weight=np.broadcast_to(np.asarray(d.get("weight", 0.0), float), 3).copy(),
            cloud=None if d.get("cloud") is None else np.asarray(d["cloud"], float).reshape(-1, 3),
            fusion=None if d.get("fusion") is None else AxisFusion.from_state(d["fusion"]),
            localised=bool(d.get("localised", True)),
            views=[[float(v) for v in c] for c in (d.get("views") or [])],
            last_seen_wall=None if d.get("last_seen_wall") is None else float(d["last_seen_wall"]))


@dataclass
class UpdateResult:
    ids: list[str]  # memory id of each observation, in order
    jumps: list[tuple[str, float]]  # (id, metres) where the per-frame estimate jumped by more than eps
    stale: list[str]  # ids that became stale in this update
    missing: list[str] = field(default_factory=list)  # ids that counted a miss and are not stale yet


class ObjectMemory:
    """Fuses observations by id (oracle) or by label + distance (models); flags stale objects."""

    def __init__(self, cfg, path: str | None = None):
        self.cfg = cfg
        self.path = path
        self.objects: dict[str, MemObject] = {}
        self._counters: dict[str, int] = {}
        self.dirty = False
        self.rejected = 0  # observations refused (non-finite or outside the building's bounds)
        if path:
            self.load()

    # ------------------------------------------------------------ fusion
    def update(self, obs: list[Observation], t: float,
               should_see: Callable[[MemObject], bool] | None = None) -> UpdateResult:
        """Fuse one frame's observations; objects expected in view but not matched count a miss."""
        ids: list[str] = [""] * len(obs)
        jumps, matched = [], set()
        for i in sorted(range(len(obs)), key=lambda i: -obs[i].mask_area):
            o = obs[i]
            if self._refuse(o.position, o.size):
                self.rejected += 1
                if self.rejected == 1:  # once; the count is in self.rejected
                    log.warning("object memory refused a %s at %s (non-finite or outside the building)", o.label,
                                np.asarray(o.position).tolist())
                continue  # its id stays "" (the pipeline filters these before memory)
            m = self._associate(o, matched)
            if m is None:
                m = self._create(o, t)
            else:
                jump = self._fuse(m, o, t)
                if jump is not None and jump > self.cfg.instability_eps:
                    jumps.append((m.id, jump))
            m.last_obs_pos, m.last_obs_t = np.asarray(o.position, float).copy(), t
            matched.add(m.id)
            ids[i] = m.id
        became_stale, missing = [], []
        for m in self.objects.values():
            if m.id in matched or should_see is None:
                continue
            if should_see(m):
                m.misses += 1
                if not m.stale and m.misses >= self.cfg.stale_after:
                    m.stale = True
                    became_stale.append(m.id)
                elif not m.stale:
                    missing.append(m.id)
                self.dirty = True
        if obs:
            self.dirty = True
        return UpdateResult(ids, jumps, became_stale, missing)

    def _refuse(self, position, size) -> bool:
        """True for a position memory must never hold: non-finite, outside cfg.bound_xy / bound_z."""
        return (position_problem(position, getattr(self.cfg, "bound_xy", 200.0),
                                 getattr(self.cfg, "bound_z", (-1.0, 5.0))) is not None
                or not finite_size(size, getattr(self.cfg, "max_object_size", 50.0)))

    def _associate(self, o: Observation, taken: set[str]) -> MemObject | None:
        if o.object_id is not None:
            m = self.objects.get(o.object_id)
            return m if m is not None and m.id not in taken else None
        best, best_d = None, self.cfg.association_dist
        o_half = _half_extent(o)
        for m in self.objects.values():
            if m.label != o.label or m.id in taken:
                continue
            delta = np.abs(o.position[:2] - m.position[:2])
            d = float(np.hypot(*delta))
            gap = float(np.hypot(*np.maximum(0.0, delta - m.size[:2] / 2 - o_half)))
            if gap <= 0.05:  # footprints touch: another view of the same object
                d = min(d, best_d - 1e-9)
            if d < best_d:
                best, best_d = m, d
        return best

    def _new_id(self, label: str) -> str:
        n = self._counters.get(label, 0) + 1
        while f"{label}_{n}" in self.objects:
            n += 1
        self._counters[label] = n
        return f"{label}_{n}"

    def _create(self, o: Observation, t: float) -> MemObject:
        oid = o.object_id or self._new_id(o.label)
        known = o.size is not None
        m = MemObject(id=oid, label=o.label, position=np.asarray(o.position, float).copy(),
                      size=np.asarray(o.size if known else [0.0, 0.0, 0.0], float), confidence=o.confidence,
                      yaw=o.yaw, first_seen=t, room=o.room, size_known=known)
        self.objects[oid] = m
        self._fuse(m, o, t, first=True)
        return m

    def _fuse(self, m: MemObject, o: Observation, t: float, first: bool = False) -> float | None:
        """Fold one observation in; returns the jump vs the previous frame's estimate (or None)."""
        jump = None
        if m.last_obs_pos is not None and not first:
            jump = float(np.linalg.norm(np.asarray(o.position) - m.last_obs_pos))
        q = np.maximum(np.broadcast_to(np.asarray(o.quality, float), 3), 0.02)
        if o.evidence is not None:  # per-axis, reliability-ordered fusion (see vlmnode.boxfit)
            if m.fusion is None or first:
                m.fusion = AxisFusion.start(o.evidence)
            elif m.fusion.add(o.evidence, self.cfg.fusion_keep, self.cfg.move_tol):
                m.views = []  # it moved: the old viewpoints say nothing about where it is now
            m.position = m.fusion.centre_map()
            m.localised = m.fusion.localised(self.cfg.localised_spread)
            m.size, m.size_known = np.asarray(o.size, float), True
        elif m.fusion is not None and o.size is None:
            pass  # a size-less sighting (learned: unsure of its category this time) leaves the box fit as it is
        elif m.size_known or o.size is not None:
            m.fusion = None
            if first:
                m.weight = q.copy()
            else:
                a = q / (m.weight + q)
                m.position = m.position + a * (np.asarray(o.position, float) - m.position)
                m.weight = np.minimum(m.weight + q, 20.0)
            if o.size is not None:
                m.size, m.size_known = np.asarray(o.size, float), True
        elif o.points is not None and len(o.points):
            cloud = o.points if m.cloud is None else np.vstack([m.cloud, o.points])
            m.cloud = _thin(cloud, self.cfg.max_cloud_points)
            m.position, m.size = aabb(m.cloud)
            # a box round the visible surface: its hidden sides are not fixed by anything. (Flagging an axis once
            # a whole view lay across it was tried on training-range scenes: 1 of 112 objects, 21 cm off.)
            m.localised = False
        else:
            m.position = np.asarray(o.position, float).copy()
        if o.cam_pos is not None:
            _add_view(m.views, np.asarray(o.cam_pos, float), m.position, self.cfg.view_keep)
        m.count += 1
        m.confidence = o.confidence if first else m.confidence + (o.confidence - m.confidence) / m.count
        m.unsure += int(bool(o.uncertain))
        # uncertain when the mean confidence is below VlmConfig.threshold or most of its detections were
        # uncertain by the backend's own (possibly stricter) threshold: learned perception verifies at 0.85
        m.uncertain = bool(m.confidence < self.cfg.threshold or 2 * m.unsure > m.count)
        for a in o.attributes:
            m.attr_counts[a] = m.attr_counts.get(a, 0) + 1
        m.attributes = [a for a, c in m.attr_counts.items() if c * 2 >= m.count]
        m.yaw, m.last_seen, m.bbox = o.yaw, t, list(o.bbox)
        m.last_seen_wall = time.time()
        m.room = o.room if o.room is not None else m.room
        m.stale, m.misses = False, 0
        return jump

    def to_json(self) -> list[dict]:
        return [m.to_json() for m in self.objects.values()]

    # ------------------------------------------------------------ persistence
    def save(self, path: str | None = None) -> None:
        """Write atomically: temp file in the same directory, fsync, rename, fsync the directory."""
        path = path or self.path
        if not path:
            return
        d = os.path.dirname(os.path.abspath(path))
        os.makedirs(d, exist_ok=True)
        doc = {"version": FORMAT_VERSION, "counters": self._counters,
               "objects": [m.state() for m in self.objects.values()]}
        fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".", suffix=".tmp", dir=d)
        try:
            with os.fdopen(fd, "w") as f:
                json.dump(doc, f, separators=(",", ":"))
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        try:
            dfd = os.open(d, os.O_RDONLY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)
        except OSError:  # some filesystems cannot fsync a directory
            pass
        self.dirty = False

    def load(self, path: str | None = None) -> int:
        """Restore objects from disk; a missing file is an empty memory, a corrupt one is set aside."""
        path = path or self.path
        if not path or not os.path.exists(path):
            return 0
        try:
            with open(path) as f:
                doc = json.load(f)
            if not isinstance(doc, dict) or doc.get("version") not in READABLE_VERSIONS:
                raise ValueError(f"unsupported memory format version {doc.get('version') if isinstance(doc, dict) else doc!r}")
            objs = {o["id"]: MemObject.from_state(o) for o in doc.get("objects", [])}
            bad = [oid for oid, m in objs.items() if self._refuse(m.position, m.size if m.size_known else None)]
            for oid in bad:  # a file written before validation existed may hold a poisoned position
                log.warning("object memory %s: dropping %s at %s (non-finite or outside the building)", path, oid,
                            objs[oid].position.tolist())
                del objs[oid]
        except (ValueError, KeyError, TypeError) as e:
            bad = path + ".corrupt"
            os.replace(path, bad)
            log.error("object memory %s unreadable (%s); moved to %s, starting empty", path, e, bad)
            return 0
        self.objects = objs
        self._counters = {str(k): int(v) for k, v in (doc.get("counters") or {}).items()}
        return len(objs)


def _half_extent(o: Observation) -> np.ndarray:
    """Half the footprint extent of an observation (known size, or its points' spread)."""
    if o.size is not None:
        return np.asarray(o.size, float)[:2] / 2
    if o.points is not None and len(o.points):
        return (np.percentile(o.points[:, :2], 99, axis=0) - np.percentile(o.points[:, :2], 1, axis=0)) / 2
    return np.zeros(2)


def _add_view(views: list[list[float]], cam: np.ndarray, centre: np.ndarray, keep: int,
              same_deg: float = 10.0, same_dist: float = 0.25) -> None:
    """Remember a viewpoint; one nearly identical to a kept one (same bearing and range) replaces it."""
    b = np.arctan2(cam[1] - centre[1], cam[0] - centre[0])
    r = np.hypot(cam[0] - centre[0], cam[1] - centre[1])
    for i, v in enumerate(views):
        bv = np.arctan2(v[1] - centre[1], v[0] - centre[0])
        rv = np.hypot(v[0] - centre[0], v[1] - centre[1])
        if abs(np.degrees(np.remainder(b - bv + np.pi, 2 * np.pi) - np.pi)) < same_deg and abs(r - rv) < same_dist:
            del views[i]
            break
    views.append([float(v) for v in cam[:3]])
    del views[:-keep]


def _thin(cloud: np.ndarray, max_points: int, voxel: float = 0.02) -> np.ndarray:
    """Voxel-downsample (one point per 2 cm cell), then an even subsample to max_points."""
    keys = np.floor(cloud / voxel).astype(np.int64) & 0x1FFFFF  # 21 bits per axis, packed into one int
    packed = (keys[:, 0] << 42) | (keys[:, 1] << 21) | keys[:, 2]
    _, idx = np.unique(packed, return_index=True)
    cloud = cloud[np.sort(idx)]
    if len(cloud) > max_points:
        cloud = cloud[np.linspace(0, len(cloud) - 1, max_points).astype(int)]
    return cloud
