"""A tiny ray-cast RGB-D-segmentation camera over yawed boxes: hand-placed scenes for tests and the bench."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from agent.core.msgs import (CameraInfo, Header, Quaternion, TFMessage, Time, Transform, TransformStamped,
                        Vector3, image_from_array)
from agent.core.geometry import matrix_to_quat, planar

COLOURS = {"red": (200, 40, 40), "green": (40, 160, 60), "blue": (40, 70, 200), "yellow": (220, 200, 40),
           "white": (235, 235, 235), "black": (30, 30, 30), "brown": (120, 80, 40), "grey": (128, 128, 128),
           "orange": (240, 140, 30), "purple": (130, 50, 160), "wooden": (150, 100, 55)}


def intrinsics(width: int, height: int, hfov_deg: float) -> np.ndarray:
    """Pinhole K (3×3) with square pixels and the principal point at the image centre."""
    f = (width / 2.0) / math.tan(math.radians(hfov_deg) / 2.0)
    return np.array([[f, 0.0, (width - 1) / 2.0], [0.0, f, (height - 1) / 2.0], [0.0, 0.0, 1.0]])


def base_to_optical(cam_x: float = 0.03, cam_y: float = 0.0, cam_z: float = 1.00,
                    pitch_deg: float = 15.0) -> np.ndarray:
    """T_base_link→camera_link (optical: z forward, x right, y down), pitched down by pitch_deg; the defaults
    are the sim's mount (``SimConfig.cam_x`` .. ``cam_pitch_deg``: a 1.0 m mast, 15 deg down)."""
    r0 = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    p = math.radians(pitch_deg)
    ry = np.array([[math.cos(p), 0.0, math.sin(p)], [0.0, 1.0, 0.0], [-math.sin(p), 0.0, math.cos(p)]])
    t = np.eye(4)
    t[:3, :3] = ry @ r0
    t[:3, 3] = (cam_x, cam_y, cam_z)
    return t


@dataclass
class BoxScene:
    """Objects as yawed boxes (scene-metadata dicts) plus structure boxes (walls, seg_id 0) on a floor."""
    objects: list[dict]
    structure: list[dict] = field(default_factory=list)  # {"position","size","yaw"} walls etc.

    def metadata(self) -> dict:
        """The `/sim/objects` JSON payload for this scene."""
        keys = ("id", "seg_id", "category", "attributes", "position", "size", "yaw", "room")
        return {"objects": [{k: o.get(k) for k in keys} for o in self.objects]}

    def render(self, k: np.ndarray, width: int, height: int, t_map_cam: np.ndarray,
               max_range: float = 20.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rgb uint8 H×W×3, depth float32 metres (0 = no return), seg int32 ids)."""
        vs, us = np.mgrid[0:height, 0:width].astype(float)
        kinv = np.linalg.inv(k)
        rays_c = np.stack([us, vs, np.ones_like(us)], -1) @ kinv.T  # z = 1 in optical frame
        dirs = rays_c.reshape(-1, 3) @ t_map_cam[:3, :3].T
        origin = t_map_cam[:3, 3]
        n = dirs.shape[0]
        best = np.full(n, np.inf)
        seg = np.zeros(n, np.int32)
        rgb = np.full((n, 3), 180.0)
        # floor z = 0
        with np.errstate(divide="ignore", invalid="ignore"):
            tf = -origin[2] / dirs[:, 2]
        floor = (tf > 0) & np.isfinite(tf)
        best[floor] = tf[floor]
        rgb[floor] = (150, 150, 140)
        for box, sid in [(s, 0) for s in self.structure] + [(o, int(o["seg_id"])) for o in self.objects]:
            t = _ray_box(origin, dirs, box)
            hit = t < best
            best[hit] = t[hit]
            seg[hit] = sid
            col = np.array(_colour(box)) if sid else np.array((200.0, 195.0, 185.0))
            shade = 0.75 + 0.25 * np.clip(1.0 - t[hit] / 8.0, 0, 1)
            rgb[hit] = col[None, :] * shade[:, None]
        depth = np.where(best <= max_range, best, 0.0).astype(np.float32)  # t along z=1 rays is depth
        seg[depth == 0] = 0
        return (rgb.reshape(height, width, 3).clip(0, 255).astype(np.uint8),
                depth.reshape(height, width), seg.reshape(height, width))


def _colour(box: dict) -> tuple[int, int, int]:
    for a in box.get("attributes") or []:
        if a in COLOURS:
            return COLOURS[a]
    return (170, 170, 170)


def _ray_box(origin: np.ndarray, dirs: np.ndarray, box: dict) -> np.ndarray:
    """Ray parameter of the first hit of each ray with a yawed box (inf = miss)."""
    c = np.asarray(box["position"], float)
    h = np.asarray(box["size"], float) / 2.0
    yaw = float(box.get("yaw") or 0.0)
    cy, sy = math.cos(yaw), math.sin(yaw)
    r = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    o = (origin - c) @ r
    d = dirs @ r
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (-h - o) / d
        t2 = (h - o) / d
    tmin = np.nanmax(np.minimum(t1, t2), axis=1)
    tmax = np.nanmin(np.maximum(t1, t2), axis=1)
    hit = (tmax >= tmin) & (tmin > 1e-6)
    return np.where(hit, tmin, np.inf)


def _tf(parent: str, child: str, t: float, mat: np.ndarray) -> TransformStamped:
    q = matrix_to_quat(mat[:3, :3])
    return TransformStamped(header=Header(stamp=Time.from_sec(t), frame_id=parent), child_frame_id=child,
                            transform=Transform(Vector3(*map(float, mat[:3, 3])), Quaternion(*map(float, q))))


def frame_messages(scene: BoxScene, t: float, pose: tuple[float, float, float], k: np.ndarray,
                   width: int, height: int, t_base_cam: np.ndarray) -> list[tuple[str, object]]:
    """The (topic, message) list a SimNode would publish for one camera frame at time t."""
    t_map_cam = planar(*pose) @ t_base_cam
    rgb, depth, seg = scene.render(k, width, height, t_map_cam)
    hdr = Header(stamp=Time.from_sec(t), frame_id="camera_link")
    info = CameraInfo(header=hdr, height=height, width=width, k=[float(v) for v in np.asarray(k).ravel()])
    tf = TFMessage([_tf("map", "odom", t, np.eye(4)), _tf("odom", "base_link", t, planar(*pose)),
                    _tf("base_link", "camera_link", t, t_base_cam)])
    return [("/tf", tf), ("/camera/color/camera_info", info),
            ("/camera/color/image_raw", image_from_array(rgb, "rgb8", hdr)),
            ("/camera/depth/image_raw", image_from_array(depth, "32FC1", hdr)),
            ("/camera/segmentation/image_raw", image_from_array(seg, "32SC1", hdr))]


def objects_message(scene: BoxScene) -> str:
    """JSON text of `/sim/objects`."""
    return json.dumps(scene.metadata())


def demo_scene() -> BoxScene:
    """A hand-placed room: wooden table with a red box on it, two chairs beside it, a sofa, a plant."""
    objs = [
        {"id": "table_1", "seg_id": 1, "category": "table", "attributes": ["wooden", "brown"],
         "position": [3.0, 0.0, 0.375], "size": [1.2, 0.8, 0.75], "yaw": 0.0, "room": "kitchen"},
        {"id": "box_1", "seg_id": 2, "category": "box", "attributes": ["red"],
         "position": [3.0, 0.1, 0.85], "size": [0.2, 0.2, 0.2], "yaw": 0.3, "room": "kitchen"},
        {"id": "chair_1", "seg_id": 3, "category": "chair", "attributes": ["blue"],
         "position": [2.9, 0.9, 0.45], "size": [0.45, 0.45, 0.9], "yaw": 0.0, "room": "kitchen"},
        {"id": "chair_2", "seg_id": 4, "category": "chair", "attributes": ["blue"],
         "position": [2.9, -0.9, 0.45], "size": [0.45, 0.45, 0.9], "yaw": 0.2, "room": "kitchen"},
        {"id": "sofa_1", "seg_id": 5, "category": "sofa", "attributes": ["green"],
         "position": [5.5, 2.5, 0.4], "size": [2.0, 0.9, 0.8], "yaw": 0.5, "room": "living room"},
        {"id": "plant_1", "seg_id": 6, "category": "plant", "attributes": ["green"],
         "position": [-3.0, 2.0, 0.5], "size": [0.4, 0.4, 1.0], "yaw": 0.0, "room": "living room"},
    ]
    walls = [{"position": [8.0, 0.0, 1.25], "size": [0.1, 12.0, 2.5], "yaw": 0.0}]
    return BoxScene(objs, walls)
