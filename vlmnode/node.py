"""VLMNode: the robot's eyes — pairs RGB-D frames by stamp, perceives, localises, remembers, describes."""
from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from agent.core.bus.base import DEFAULT_QOS, LATCHED_QOS, SENSOR_QOS
from agent.core.msgs import CameraInfo, Image, String, TFMessage, image_from_array, json_msg, stamp
from agent.core.node import Node
from agent.core.payloads import PayloadError, Room, SimObjects, decode_entries
from vlmnode.backends import make_backend
from vlmnode.config import VlmConfig
from vlmnode.describe import describe
from vlmnode.draw import annotate, png_b64
from vlmnode.frame import Frame
from vlmnode.memory import ObjectMemory
from vlmnode.nextview import CameraModel, candidate_views
from vlmnode.pipeline import FrameResult, Pipeline
from agent.core.tf import TFBuffer
from vlmnode.validate import (CameraModelInfo, SensorError, check_camera_info, colour_array, depth_array,
                              seg_array)

CAMERA_FRAME = "camera_link"


class VLMNode(Node):
    """Subscribes to camera, depth, camera_info and TF (and the oracle's segmentation and metadata);
    publishes /vlm/objects, /vlm/detections, /vlm/annotated, /vlm/request_scan, /vlm/status; serves /vlm/describe.

    Every sensor message is validated (vlmnode.validate): a rejected one is logged once per reason and
    counted on /vlm/status; the last good camera_info is kept (a bad one never replaces it)."""

    def __init__(self, bus, cfg: VlmConfig | None = None):
        super().__init__("vlm", bus)
        self.cfg = (cfg or VlmConfig()).validate()
        self.backend = make_backend(self.cfg.backend, self.cfg)
        self.memory = ObjectMemory(self.cfg, self.cfg.memory_path)
        self.pipeline = Pipeline(self.cfg, self.backend, self.memory)
        self.tf = TFBuffer(self.cfg.tf_cache, self.cfg.tf_tolerance)
        self.k: np.ndarray | None = None
        self.info: CameraModelInfo | None = None  # the last good camera_info
        self._info_candidate: CameraModelInfo | None = None  # a valid one for another size than the images
        self._img_size: tuple[int, int] | None = None  # (h, w) of the last accepted colour image
        self.rejected: dict[str, int] = {}  # reason -> messages (or observations) rejected
        self.repaired: dict[str, int] = {}  # reason -> frames used after repair (e.g. NaN depth -> no return)
        self.last_frame_stamp: float | None = None  # bus time of the newest processed frame (repeats included)
        self._pending: dict[float, dict[str, Any]] = {}
        self._last_processed = -math.inf
        self._last_save = -math.inf
        self._last_scan: dict[str, float] = {}
        self._warned: dict[str, float] = {}
        self.frames_processed = 0
        self.frames_repeated = 0  # of those, frames identical to the one before (robot still): detections re-sent, not recomputed
        self.last: FrameResult | None = None
        self.last_frame: Frame | None = None
        self.last_robot: tuple[float, float, float] | None = None
        self._annotated: np.ndarray | None = None
        self._annotated_for: object = None  # the result the cached drawing belongs to
        self._last_annot_t = -1e9

        self.pub_objects = self.create_publisher(String, "/vlm/objects", LATCHED_QOS)
        self.pub_dets = self.create_publisher(String, "/vlm/detections", DEFAULT_QOS)
        self.pub_annot = self.create_publisher(Image, "/vlm/annotated", SENSOR_QOS)
        self.pub_scan = self.create_publisher(String, "/vlm/request_scan", DEFAULT_QOS)
        self.pub_status = self.create_publisher(String, "/vlm/status", LATCHED_QOS)
        self.create_subscription(Image, "/camera/color/image_raw", lambda m: self._on_image("rgb", m), SENSOR_QOS)
        self.create_subscription(Image, "/camera/depth/image_raw", lambda m: self._on_image("depth", m), SENSOR_QOS)
        self.create_subscription(CameraInfo, "/camera/color/camera_info", self._on_info, SENSOR_QOS)
        self.create_subscription(TFMessage, "/tf", self._on_tf, DEFAULT_QOS)
        self.needed = ("rgb", "depth") + (("seg",) if self.backend.needs_segmentation else ())
        if self.backend.needs_segmentation:
            self.create_subscription(Image, "/camera/segmentation/image_raw", lambda m: self._on_image("seg", m),
                                     SENSOR_QOS)
            self.create_subscription(String, "/sim/objects", self._on_sim_objects, LATCHED_QOS)
        if hasattr(self.backend, "set_rooms"):  # rooms of objects from the floor plan (learned perception)
            self.create_subscription(String, "/map/rooms", self._on_rooms, LATCHED_QOS)
        self.create_service("/vlm/describe", self._describe)
        self._last_status_t = -math.inf
        if self.memory.objects:
            self.pub_objects.publish(json_msg(self.memory.to_json()))

    # ------------------------------------------------------------ inputs
    def _warn(self, key: str, msg: str, *args) -> None:
        """Log a bad-input warning at most once per 5 s of wall time per kind."""
        now = time.monotonic()
        if now - self._warned.get(key, -1e9) > 5.0:
            self._warned[key] = now
            self.log.warning(msg, *args)

    def reject(self, reason: str, detail: str, n: int = 1) -> None:
        """Count a rejected input under `reason`; the first of each reason is logged (not every frame)
        and published on /vlm/status at once."""
        first = reason not in self.rejected
        self.rejected[reason] = self.rejected.get(reason, 0) + n
        if first:
            self.log.warning("rejecting %s: %s (further ones are counted on /vlm/status)", reason, detail)
            self.publish_status()

    def status(self) -> dict:
        """The /vlm/status document: rejections by reason, frames processed, the newest frame's stamp
        and its age in bus seconds, whether perception is stale, whether a good camera_info is held."""
        age = None if self.last_frame_stamp is None else max(0.0, self.now() - self.last_frame_stamp)
        return {"perception": self.backend.perception, "frames": int(self.frames_processed),
                "last_frame_stamp": self.last_frame_stamp, "age_s": None if age is None else round(age, 3),
                "stale": age is None or age > self.cfg.stale_frame_s, "camera_info": self.info is not None,
                "rejected": dict(sorted({**self.rejected, **self.pipeline.rejected}.items())),
                "repaired": dict(sorted(self.repaired.items()))}

    def publish_status(self) -> None:
        self._last_status_t = self.now()
        self.pub_status.publish(json_msg(self.status()))

    def _maybe_status(self) -> None:
        """/vlm/status every `status_period` s of bus time, driven by the sensor callbacks (/tf keeps
        arriving when the camera stops). Not a timer of its own: an extra timer would add stops to the
        bus clock and shift when a bench runner's bus-time waits end (episodes must stay bit-identical)."""
        if self.now() - self._last_status_t >= self.cfg.status_period:
            self.publish_status()

    def _on_info(self, msg: CameraInfo) -> None:
        try:
            info = check_camera_info(msg, self.cfg.focal_range, self.cfg.max_image_px)
        except SensorError as e:
            return self.reject(e.reason, str(e))
        if self._img_size is not None and info.size != self._img_size:
            # a matrix for another resolution would shift every object: keep the last good one unless
            # the images themselves change to this size (see _size_ok)
            self._info_candidate = info
            return self.reject("info_size_mismatch", f"camera_info is for {info.width}×{info.height} px but the "
                                                     f"colour images are {self._img_size[1]}×{self._img_size[0]} px")
        self.info, self.k, self._info_candidate = info, info.k, None
        self._try_process()

    def _on_tf(self, msg: TFMessage) -> None:
        self._maybe_status()
        try:
            self.tf.add_message(msg)
        except (AttributeError, TypeError, ValueError) as e:
            self._warn("tf", "ignoring malformed /tf message: %s", e)
            return
        self._try_process()

    def _on_sim_objects(self, msg: String) -> None:
        try:
            objs = SimObjects.decode(msg.data).objects
        except PayloadError as e:
            self._warn("simobj", "ignoring unusable /sim/objects: %s", e)
            return
        self.backend.set_scene_objects(list(objs))

    def _on_rooms(self, msg: String) -> None:
        """The floor plan (DESIGN §2: a JSON list of rooms); a malformed entry is skipped, not the plan."""
        try:
            rooms, bad = decode_entries(Room, msg.data)
        except PayloadError as e:
            self._warn("rooms", "ignoring unusable /map/rooms: %s", e)
            return
        if bad:
            self._warn("rooms", "skipping malformed /map/rooms entries: %s", "; ".join(bad))
        self.backend.set_rooms(rooms)

    def _on_image(self, kind: str, msg: Image) -> None:
        self._maybe_status()
        mx = self.cfg.max_image_px
        try:
            t = round(float(msg.header.stamp.to_sec()), 6)
            if not math.isfinite(t):
                raise SensorError(kind + "_stamp", f"{kind} image stamp is not finite")
            if kind == "rgb":
                arr = colour_array(msg, mx)
                self._img_size = arr.shape[:2]
            elif kind == "depth":
                arr, bad = depth_array(msg, mx)
                if bad:
                    self.repaired["depth_invalid_values"] = self.repaired.get("depth_invalid_values", 0) + 1
            else:
                arr = seg_array(msg, mx)
        except SensorError as e:
            return self.reject(e.reason, str(e))
        except (AttributeError, TypeError, ValueError) as e:
            return self.reject(kind + "_malformed", f"malformed {kind} image: {e}")
        self._pending.setdefault(t, {})[kind] = arr
        newest = max(self._pending)
        for old in [s for s in self._pending if s < newest - self.cfg.frame_wait]:
            del self._pending[old]
        self._try_process()

    # ------------------------------------------------------------ processing
    def _try_process(self) -> None:
        if self.k is None:
            return
        ready = sorted((t for t, p in self._pending.items() if all(k in p for k in self.needed)), reverse=True)
        for t in ready:
            try:
                t_map_cam = self.tf.lookup("map", CAMERA_FRAME, t)
            except LookupError:
                continue  # TF for this stamp not here yet; retried on the next /tf
            imgs = self._pending.pop(t)
            for older in [s for s in self._pending if s <= t]:
                del self._pending[older]
            if t - self._last_processed < self.cfg.min_frame_period - 1e-9:
                return
            if not self._size_ok(imgs):
                return
            self._last_processed = t
            frame = Frame(stamp=t, rgb=imgs["rgb"], depth=np.asarray(imgs["depth"], np.float32), k=self.k,
                          t_map_cam=t_map_cam, seg=imgs.get("seg"))
            self._process(frame)
            return

    def _size_ok(self, imgs: dict[str, np.ndarray]) -> bool:
        """The frame's images agree in size with each other and with the kept camera_info (a valid
        camera_info for the images' new size, held back until now, is adopted: a real resolution change)."""
        size = imgs["rgb"].shape[:2]
        if imgs["depth"].shape != size or ("seg" in imgs and imgs["seg"].shape != size):
            self.reject("frame_size_mismatch", f"colour {size}, depth {imgs['depth'].shape} and segmentation "
                                               f"{imgs['seg'].shape if 'seg' in imgs else None} sizes differ")
            return False
        if self.info is not None and self.info.size != size:
            if self._info_candidate is not None and self._info_candidate.size == size:
                self.log.warning("camera resolution changed to %d×%d px; using its camera_info", size[1], size[0])
                self.info, self.k, self._info_candidate = self._info_candidate, self._info_candidate.k, None
                return True
            self.reject("image_size_mismatch", f"images are {size[1]}×{size[0]} px but the camera_info is for "
                                               f"{self.info.width}×{self.info.height} px")
            return False
        return True

    def _same_as_last(self, frame: Frame) -> bool:
        """The camera has not moved and sees exactly what it saw last frame (a robot standing still), and the
        last frame left nothing pending in memory."""
        last = self.last_frame
        if last is None or self.last is None or self.last.update.missing:
            return False  # (an object still counting misses toward "stale" needs every frame)
        if not np.allclose(frame.t_map_cam, last.t_map_cam, rtol=0.0, atol=1e-6):
            return False
        return (np.array_equal(frame.depth, last.depth) and np.array_equal(frame.rgb, last.rgb)
                and (frame.seg is None) == (last.seg is None) and (frame.seg is None or np.array_equal(frame.seg, last.seg)))

    def _publish_detections(self, t: float, res: FrameResult) -> None:
        self.pub_dets.publish(json_msg({"stamp": t, "perception": self.backend.perception,
                                        "objects": res.current_objects()}))

    def _process(self, frame: Frame) -> None:
        if self._same_as_last(frame):
            # nothing new to perceive: the same detections again under the new stamp, no pipeline run
            self.frames_processed += 1
            self.frames_repeated += 1
            self.last_frame_stamp = frame.stamp
            self._publish_detections(frame.stamp, self.last)
            return
        try:
            res = self.pipeline.run(frame)
        except ValueError as e:
            self.reject("frame_unprocessable", f"frame at t={frame.stamp:.3f} not processed: {e}")
            return
        self.frames_processed += 1
        self.last_frame_stamp = frame.stamp
        self.last, self.last_frame = res, frame
        try:
            t_map_base = self.tf.lookup("map", "base_link", frame.stamp)
            self.last_robot = (float(t_map_base[0, 3]), float(t_map_base[1, 3]),
                               math.atan2(t_map_base[1, 0], t_map_base[0, 0]))
        except LookupError:
            c = frame.t_map_cam
            self.last_robot = (float(c[0, 3]), float(c[1, 3]), math.atan2(c[1, 2], c[0, 2]))
        hdr = stamp(frame.stamp, CAMERA_FRAME)
        self.pub_objects.publish(json_msg(self.memory.to_json()))
        self._publish_detections(frame.stamp, res)
        # drawn on demand (describe) or at `annotate_period` for the page, not for every frame
        if frame.stamp - self._last_annot_t >= self.cfg.annotate_period and self.pub_annot.has_subscribers():
            self._last_annot_t = frame.stamp
            self.pub_annot.publish(image_from_array(self.annotated(), "rgb8", hdr))
        for oid, jump in res.update.jumps:
            if frame.stamp - self._last_scan.get(oid, -math.inf) >= self.cfg.scan_cooldown:
                self._last_scan[oid] = frame.stamp
                self.pub_scan.publish(json_msg({"object_id": oid, "reason": (
                    f"projected position jumped {jump:.2f} m between frames (> {self.cfg.instability_eps} m)"),
                    "jump": round(jump, 3), "stamp": frame.stamp, **self._next_views(oid, frame)}))
        if self.cfg.memory_path and self.memory.dirty and frame.stamp - self._last_save >= self.cfg.save_period:
            self._save()
            self._last_save = frame.stamp

    def annotated(self) -> np.ndarray | None:
        """The latest frame with masks and labels drawn (drawn once per frame, only when wanted)."""
        if self.last is None or self.last_frame is None:
            return self._annotated
        if self._annotated_for is not self.last:
            self._annotated = annotate(self.last_frame.rgb, self.last.detections)
            self._annotated_for = self.last
        return self._annotated

    def _next_views(self, oid: str, frame: Frame, n: int = 3) -> dict:
        """Where to look at `oid` from next (vlmnode.nextview, memory's own estimate): `localised` and up to n
        base poses, best first, as `next_views` [{x, y, yaw, distance, ...}]; not checked against the
        map (the TEN's job: take the first one that is free and reachable)."""
        m = self.memory.objects.get(oid)
        if m is None:
            return {}
        fwd = 0.0
        if self.last_robot is not None:
            fwd = float(np.hypot(frame.t_map_cam[0, 3] - self.last_robot[0], frame.t_map_cam[1, 3] - self.last_robot[1]))
        cam = CameraModel.from_frame(frame.k, frame.depth.shape, frame.t_map_cam, forward=fwd)
        # on the bus thread: only objects that can stand between a ring pose (<= 5 m) and the target, and
        # 30° bearings (the request is a hint for the TEN, re-ranked by its map), keep this to a few ms
        near = [o for o in self.memory.objects.values()
                if float(np.hypot(o.position[0] - m.position[0], o.position[1] - m.position[1])) < 6.0]
        views = candidate_views(m, others=near, camera=cam, limit=n, bearing_step_deg=30.0)
        return {"localised": bool(m.localised), "next_views": [v.to_json() for v in views]}

    def _save(self) -> None:
        try:
            self.memory.save()
        except OSError as e:
            self._warn("save", "object memory not saved to %s: %s", self.cfg.memory_path, e)

    # ------------------------------------------------------------ describe
    def current_view(self) -> list[dict]:
        """Verified objects of the latest frame (with memory geometry) for answers."""
        if self.last is None:
            return []
        out = []
        for d in self.last.current_objects():
            m = self.memory.objects.get(d["id"])
            if m is not None:
                d = dict(d, position=[float(v) for v in m.position], size=[float(v) for v in m.size], yaw=m.yaw)
            out.append(d)
        return out

    def _describe(self, req: Any = None) -> dict:
        """/vlm/describe: a sentence about the current view, its objects and the annotated image, with
        the status (`age_s` of the newest frame, `stale`, `rejected`) so answers can say when it is old."""
        st = self.status()
        meta = {"age_s": st["age_s"], "stale": st["stale"], "rejected": st["rejected"]}
        if self.last is None or self.last_frame is None:
            why = ""
            if st["rejected"]:
                why = " (rejected: " + ", ".join(f"{k} ×{v}" for k, v in st["rejected"].items()) + ")"
            return {"text": "I have not received a usable camera image yet" + why + ".", "objects": [],
                    "perception": self.backend.perception, "image_png_b64": "", **meta}
        objs = self.current_view()
        verified = [o for o in objs if not o["uncertain"]]
        text = describe(verified, self.last_robot, n_uncertain=len(objs) - len(verified))
        text += f" (perception: {self.backend.perception})"
        return {"text": text, "objects": objs, "perception": self.backend.perception,
                "image_png_b64": png_b64(self.annotated()), "stamp": self.last_frame.stamp, **meta}

    def destroy(self) -> None:
        if self.cfg.memory_path and self.memory.dirty:
            self._save()
        super().destroy()
