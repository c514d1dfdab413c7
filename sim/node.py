"""SimNode: the simulated robot on the bus (cmd_vel in; odom, tf, scan, camera, ground truth out).

It is also the robot's base driver, so the two base safeties live here, in front of the motors, where no
other node can bypass them (issue K):

- **watchdog**: no ``/cmd_vel`` for ``SimConfig.cmd_timeout`` (0.5 s, like Nav2's diff_drive) -> zero
  velocity, until the next command;
- **e-stop latch** (a ``twist_mux``-style lock): ``/estop`` true (std_msgs/Bool) latches it; while latched
  every ``/cmd_vel`` from anyone is ignored and the base is held at zero; only an explicit ``/estop`` false
  releases it (a message that is neither true nor false latches it too: fail safe).

The latch state is published, latched, on ``/sim/base_status`` as JSON
``{"estop": bool, "watchdog_stopped": bool, "ignored_cmds": n, "bad_cmds": n, "t": bus time}`` whenever it
changes (``ignored_cmds`` counts non-zero commands dropped by the latch).
"""
from __future__ import annotations

import math
import time

import numpy as np

from agent.core.bus.base import Bus
from agent.core.geometry import planar, translation_quaternion
from agent.core.msgs import (CameraInfo, LaserScan, Odometry, Quaternion, TFMessage, Transform, TransformStamped,
                             Vector3, image_from_array, json_msg, stamp)
from agent.core.node import Node
from sim.camera import view_change
from sim.config import SimConfig
from sim.scene import Scene
from sim.world import World


def _tf(t: float, parent: str, child: str, T: np.ndarray) -> TransformStamped:
    """A TransformStamped from a 4x4 matrix (rotation must be proper)."""
    tr, q = translation_quaternion(T)
    return TransformStamped(header=stamp(t, parent), child_frame_id=child,
                            transform=Transform(Vector3(*tr), Quaternion(*q)))


class SimNode(Node):
    """Owns the World; steps physics on a bus timer and publishes the sensors at their rates."""

    def __init__(self, bus: Bus, scene: Scene | str, cfg: SimConfig | None = None, start=None,
                 world: World | None = None):
        super().__init__("sim", bus)
        self.cfg = (cfg or SimConfig()).validate()
        self.world = world if world is not None else World(scene, self.cfg, start=start)
        if world is not None and start is not None:
            self.world.set_pose(*start)
        self.timing = {"render_s": 0.0, "renders": 0, "step_s": 0.0, "steps": 0, "scan_s": 0.0, "scans": 0,
                       "camera_skipped": 0}
        self._last_frame: tuple[float, tuple[float, float, float]] | None = None  # (bus time, odom pose) of the last frame
        self._last_cmd_t = self.now()
        self._n_collisions = len(self.world.collisions)
        self._bad_cmds = 0
        self.estop = False  # the base's e-stop latch: only an explicit /estop false clears it
        self.ignored_cmds = 0  # non-zero /cmd_vel dropped while the latch was set
        self.watchdog_stopped = False  # True while the base holds zero because /cmd_vel went silent
        self.muted: set[str] = set()  # fault injection (faults bench, tests): topics of /odom, /tf, /scan not sent
        c = self.cfg
        self.pub_odom = self.create_topic_publisher("/odom")
        self.pub_tf = self.create_topic_publisher("/tf")
        self.pub_scan = self.create_topic_publisher("/scan")
        self.pub_rgb = self.create_topic_publisher("/camera/color/image_raw")
        self.pub_depth = self.create_topic_publisher("/camera/depth/image_raw")
        self.pub_seg = self.create_topic_publisher("/camera/segmentation/image_raw")
        self.pub_info = self.create_topic_publisher("/camera/color/camera_info")
        self.pub_objects = self.create_topic_publisher("/sim/objects")
        self.pub_collisions = self.create_topic_publisher("/sim/collisions")
        self.pub_pose = self.create_topic_publisher("/sim/pose")
        self.pub_base = self.create_topic_publisher("/sim/base_status")
        self.create_topic_subscription("/cmd_vel", self._on_cmd_vel)
        # the latch runs on the publisher's thread (in-process bus): an e-stop never waits behind a busy
        # executor; _on_physics re-asserts zero in case a /cmd_vel handler raced it
        self.create_topic_subscription("/estop", self._on_estop, concurrent=True)
        self.create_timer(c.physics_dt, self._on_physics)
        self.create_timer(1.0 / c.odom_hz, self._on_odom)
        self.create_timer(1.0 / c.lidar_hz, self._on_scan)
        self.create_timer(1.0 / c.camera_hz, self._on_camera)
        self.pub_objects.publish(json_msg(self.world.scene.objects_json()))
        self._info = self._camera_info()
        T_base_laser = np.eye(4)
        T_base_laser[2, 3] = c.lidar_z
        # the mounts never move: their translation and quaternion are computed once (sent with each odom)
        self._mounts = [(child, *translation_quaternion(T)) for child, T in
                        (("camera_link", self.world.T_base_camera), ("laser_link", T_base_laser))]
        self._publish_base()

    # ---------------------------------------------------------------- inputs
    def base_status(self) -> dict:
        """The base's safety state (what ``/sim/base_status`` carries)."""
        return {"estop": self.estop, "watchdog_stopped": self.watchdog_stopped,
                "ignored_cmds": self.ignored_cmds, "bad_cmds": self._bad_cmds, "t": round(self.now(), 4)}

    def _publish_base(self) -> None:
        self.pub_base.publish(json_msg(self.base_status()))

    def _on_estop(self, msg) -> None:
        """Latch on true (or anything that is not an explicit false); release only on false."""
        data = getattr(msg, "data", None)
        if data is False or (type(data) is int and data == 0):
            if self.estop:
                self.estop = False
                self.log.warning("e-stop released at the base")
                self._publish_base()
            return
        if data is not True and not (type(data) is int and data == 1):
            self.log.warning("malformed /estop %r: latching the e-stop (only /estop false releases it)", msg)
        self.world.set_cmd_vel(0.0, 0.0)
        if not self.estop:
            self.estop = True
            self.log.warning("e-stop latched at the base: every /cmd_vel is ignored until /estop false")
            self._publish_base()

    def _on_cmd_vel(self, msg) -> None:
        """Accept finite Twist commands; anything else stops the robot with a warning.

        While the e-stop is latched every command is dropped (the base holds zero) and a non-zero one is
        counted in ``ignored_cmds``."""
        try:
            v, w = float(msg.linear.x), float(msg.angular.z)
            ok = math.isfinite(v) and math.isfinite(w)
        except (AttributeError, TypeError, ValueError):
            ok = False
        if self.estop:
            if not ok or v != 0.0 or w != 0.0:
                self.ignored_cmds += 1
                self._publish_base()
            self.world.set_cmd_vel(0.0, 0.0)
            return
        if not ok:
            self._bad_cmds += 1
            self.log.warning("ignoring invalid /cmd_vel %r; stopping", msg)
            self.world.set_cmd_vel(0.0, 0.0)
            return
        self.world.set_cmd_vel(v, w)
        self._last_cmd_t = self.now()
        if self.watchdog_stopped:
            self.watchdog_stopped = False
            self._publish_base()

    # ---------------------------------------------------------------- timers
    def _on_physics(self) -> None:
        c = self.cfg
        if self.estop and self.world.cmd != (0.0, 0.0):
            self.world.set_cmd_vel(0.0, 0.0)
        if not self.watchdog_stopped and self.now() - self._last_cmd_t > c.cmd_timeout:
            self.watchdog_stopped = True  # the watchdog: no /cmd_vel for cmd_timeout -> zero until the next one
            if self.world.cmd != (0.0, 0.0):
                self.log.warning("no /cmd_vel for %.2f s: base stopped by the watchdog", c.cmd_timeout)
                self.world.set_cmd_vel(0.0, 0.0)
            self._publish_base()
        t0 = time.perf_counter()
        self.world.step(c.physics_dt)
        self.timing["step_s"] += time.perf_counter() - t0
        self.timing["steps"] += 1
        new = self.world.collisions[self._n_collisions:]
        self._n_collisions = len(self.world.collisions)
        for ev in new:
            d = ev.to_json()
            d["t"] = round(self.now(), 4)
            self.pub_collisions.publish(json_msg(d))

    def _on_odom(self) -> None:
        t = self.now()
        x, y, yaw = self.world.odom_pose
        v, w = self.world.odom_twist()
        od = Odometry(header=stamp(t, "odom"), child_frame_id="base_link")
        od.pose.pose.position.x, od.pose.pose.position.y = float(x), float(y)
        od.pose.pose.orientation = Quaternion.from_yaw(yaw)
        var = max(self.cfg.odom_noise, 1e-3) ** 2
        od.pose.covariance = [var if i in (0, 7, 35) else 0.0 for i in range(36)]
        od.twist.twist.linear.x, od.twist.twist.angular.z = float(v), float(w)
        if "/odom" not in self.muted:
            self.pub_odom.publish(od)
        tfs = [_tf(t, "map", "odom", self.world.map_to_odom()),
               _tf(t, "odom", "base_link", planar(x, y, yaw)),
               *(TransformStamped(header=stamp(t, "base_link"), child_frame_id=child,
                                  transform=Transform(Vector3(*tr), Quaternion(*q)))
                 for child, tr, q in self._mounts)]
        if "/tf" not in self.muted:
            self.pub_tf.publish(TFMessage(transforms=tfs))
        gx, gy, gyaw = self.world.pose
        self.pub_pose.publish(json_msg({"t": round(t, 4), "pose": [round(gx, 5), round(gy, 5), round(gyaw, 5)]}))

    def _on_scan(self) -> None:
        c = self.cfg
        if "/scan" in self.muted:
            return
        t0 = time.perf_counter()
        ranges = self.world.scan()
        self.timing["scan_s"] += time.perf_counter() - t0
        self.timing["scans"] += 1
        inc = 2.0 * math.pi / c.lidar_rays
        self.pub_scan.publish(LaserScan(header=stamp(self.now(), "laser_link"), angle_min=0.0,
                                        angle_max=inc * (c.lidar_rays - 1), angle_increment=inc,
                                        time_increment=0.0, scan_time=1.0 / c.lidar_hz,
                                        range_min=c.lidar_range_min, range_max=c.lidar_range_max,
                                        ranges=ranges, intensities=np.zeros(0, np.float32)))

    def _camera_info(self) -> CameraInfo:
        K = self.world.K
        c = self.cfg
        return CameraInfo(height=c.height, width=c.width, k=[float(v) for v in K.ravel()],
                          p=[K[0, 0], 0.0, K[0, 2], 0.0, 0.0, K[1, 1], K[1, 2], 0.0, 0.0, 0.0, 1.0, 0.0])

    def _frame_due(self, t: float, pose: tuple[float, float, float]) -> bool:
        """Whether this camera tick is a frame (SimConfig.camera_adaptive): always when not adaptive or for the
        first one; when standing still (the same picture, from the world's cache); when the view changed by
        ``view_change`` >= 1 since the last frame; and at least every 1 / camera_min_hz. The camera's own wheel
        odometry decides, as a real driver could (no ground truth)."""
        c, last = self.cfg, self._last_frame
        if not c.camera_adaptive or last is None or pose == last[1]:
            return True
        if t - last[0] >= 1.0 / c.camera_min_hz - 1e-9:
            return True
        return view_change(last[1], pose, c.camera_move_m, c.camera_turn_deg) >= 1.0

    def _on_camera(self) -> None:
        t, pose = self.now(), tuple(float(v) for v in self.world.odom_pose)
        if not self._frame_due(t, pose):
            self.timing["camera_skipped"] += 1
            return
        self._last_frame = (t, pose)
        t0 = time.perf_counter()
        rgb, depth, seg = self.world.render()
        self.timing["render_s"] += time.perf_counter() - t0
        self.timing["renders"] += 1
        self.pub_rgb.publish(image_from_array(rgb, "rgb8", stamp(t, "camera_link")))
        self.pub_depth.publish(image_from_array(depth, "32FC1", stamp(t, "camera_link")))
        self.pub_seg.publish(image_from_array(seg, "32SC1", stamp(t, "camera_link")))
        info = CameraInfo(**{**self._info.__dict__, "header": stamp(t, "camera_link")})
        self.pub_info.publish(info)

    def destroy(self) -> None:
        """Stop timers and subscriptions; the World stays open for ground-truth queries until closed."""
        super().destroy()

    def close(self) -> None:
        """Destroy the node and release the World."""
        self.destroy()
        self.world.close()
