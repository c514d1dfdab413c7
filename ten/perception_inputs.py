"""TEN inputs from perception and the floor plan: the object memory (/vlm/objects), the room outlines
(/map/rooms), the camera intrinsics, detections for the search's interest map and scan requests for an
unstable goal object (thesis §3.8.2: look around before committing to a jumpy position)."""
from __future__ import annotations

import logging
import math

import numpy as np

from agent.core.msgs import CameraInfo, String
from agent.core.payloads import Detections, Objects, PayloadError, ScanRequest, decode_dict
from ten.camera import CameraMount
from ten.search import SearchBehaviour
from ten.config import TenConfig
from ten.map_state import MapState
from ten.robot_state import RobotState
from ten.rooms import RoomArea, parse_plan


class PerceptionIntake:
    """What the TEN knows from the VLMNode and the floor plan; decodes their messages with the typed
    payloads of agent.core.payloads (a malformed one is logged and changes nothing)."""

    def __init__(self, cfg: TenConfig, robot: RobotState, maps: MapState, log: logging.Logger):
        self.cfg = cfg
        self._robot = robot
        self._maps = maps
        self._log = log
        self.objects: dict[str, dict] = {}   # /vlm/objects entries by id (the DESIGN fields plus extras)
        self.rooms: list[RoomArea] = []      # /map/rooms outlines and doors; empty without a floor plan
        self.cam_k: np.ndarray | None = None  # 3x3 colour camera intrinsics
        self.cam_width = 0                   # px, colour image width
        self.cam_height = 0                  # px, colour image height
        self._cam_key: tuple | None = None   # the inputs self._cam was made from
        self._cam: CameraMount | None = None

    def label(self, oid: str) -> str:
        """How to name an object in a status message (its label, else its id)."""
        return (self.objects.get(oid) or {}).get("label") or oid

    def on_objects(self, msg: String) -> None:
        try:
            data = decode_dict(Objects, msg.data)
        except PayloadError as e:
            self._log.warning("ignoring malformed /vlm/objects: %s", e)
            return
        self.objects = {str(o["id"]): o for o in data}

    def on_rooms(self, msg: String) -> None:
        """The floor plan: room outlines and doors a search goes through (malformed entries skipped)."""
        self.rooms = parse_plan(msg.data)
        self._maps.set_plan_rooms(self.rooms)
        if self._maps.map is None:
            self._maps.set_plan([r.polygon for r in self.rooms])

    def on_camera_info(self, msg: CameraInfo) -> None:
        k = np.asarray(msg.k, float)
        if k.size == 9 and np.all(np.isfinite(k)) and k[0] > 0 and msg.width > 0:
            self.cam_k, self.cam_width, self.cam_height = k.reshape(3, 3), int(msg.width), int(msg.height)

    def camera(self) -> CameraMount | None:
        """The colour camera's mount (TF base_link -> camera_link) and view (camera_info); None until both came."""
        T = self._robot.T_base_cam
        if self.cam_k is None or T is None:
            return None
        key = (T.tobytes(), self.cam_k.tobytes(), self.cam_width, self.cam_height)
        if self._cam_key != key:
            self._cam_key, self._cam = key, CameraMount.from_model(T, self.cam_k, self.cam_width, self.cam_height)
        return self._cam

    def scan_request(self, msg: String) -> str | None:
        """The object id of a /vlm/request_scan (None when malformed)."""
        try:
            return str(ScanRequest.decode(msg.data).object_id)
        except PayloadError as e:
            self._log.warning("ignoring malformed /vlm/request_scan: %s", e)
            return None

    def feed_detections(self, msg: String, behaviour: SearchBehaviour, now: float) -> None:
        """Feed a search's interest map with the current frame's verified objects (/vlm/detections), placed
        with the robot pose at the frame's stamp."""
        m = self._maps.map
        T_base_cam = self._robot.T_base_cam
        if self.cam_k is None or T_base_cam is None or m is None:
            return
        try:
            d = decode_dict(Detections, msg.data)
            objs = d.get("objects", [])
            stamp_t = float(d.get("stamp", now))
        except (PayloadError, TypeError) as e:
            self._log.warning("ignoring malformed /vlm/detections: %s", e)
            return
        pose = self._robot.pose_at(stamp_t)
        if pose is None:
            return
        c, s = math.cos(pose[2]), math.sin(pose[2])
        T_map_base = np.array([[c, -s, 0, pose[0]], [s, c, 0, pose[1]], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        try:
            behaviour.on_detections(objs, T_map_base @ T_base_cam, self.cam_k, self.cam_width,
                                    m.logodds < self.cfg.free_threshold, m.occupied(), m.resolution, m.origin,
                                    self.cam_height)
        except (ValueError, TypeError, KeyError) as e:
            self._log.warning("detections not used for the interest map: %s", e)
