"""TaskExecutionNode: directives and goals -> map, A* plan, TEB control, recovery, safety -> /cmd_vel.

Search (find / navigate to an unseen object) and route directions run as
behaviours (:mod:`ten.search`, :mod:`ten.route`) that ask this node for sub-steps:
rotate in place, drive a distance, go to a pose, or hand over a found object.
"""
from __future__ import annotations

import itertools
import json
import math
from collections import deque

import numpy as np

from agent.core.bus import LATCHED_QOS, SENSOR_QOS
from agent.core.msgs import (Bool, CameraInfo, LaserScan, OccupancyGrid, Odometry, Path, PoseStamped, Quaternion, String,
                        TFMessage, Twist)
from agent.core.node import Node
from ten.behaviour import Action
from ten.config import TenConfig
from ten.controllers import make_controller
from ten.costmap import Costmap, CostmapBuilder
from ten.drive import Driving
from ten.goal_inputs import GoalInputs, compose
from ten.mapping import OccupancyMap
from ten.perception_inputs import PerceptionInputs
from ten.primitives import Primitive
from ten.recovery import ProgressMonitor, Recovery
from ten.rooms import parse_plan
from ten.route import PlanError, RouteBehaviour
from ten.safety import SafetyFilter
from ten.search import SearchBehaviour
from ten.status import StatusOutputs
from ten.tasks import ACTIVE, TERMINAL, Task

__all__ = ["TaskExecutionNode", "Task", "ACTIVE", "TERMINAL", "compose"]


def _matrix(tr, q) -> np.ndarray:
    """4x4 transform from a translation and an (x, y, z, w) quaternion."""
    x, y, z, w = q.x, q.y, q.z, q.w
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = (tr.x, tr.y, tr.z)
    return T


class TaskExecutionNode(GoalInputs, PerceptionInputs, StatusOutputs, Driving, Node):
    """The TEN (DESIGN §1): owns the occupancy map, plans, drives and reports."""

    def __init__(self, bus, cfg: TenConfig | None = None):
        super().__init__("ten", bus)
        self.cfg = (cfg or TenConfig()).validate()
        self.controller = make_controller(self.cfg.controller, self.cfg)
        self.safety = SafetyFilter(self.cfg)
        self.monitor = ProgressMonitor(self.cfg)
        self.recovery = Recovery(self.cfg)
        self.map: OccupancyMap | None = None
        self.costmap: Costmap | None = None
        self._cm_builder = CostmapBuilder(self.cfg)  # incremental: only the window a scan changed
        self._cm_version = -1
        self._cm_t = -1e9
        self.odom_pose: tuple[float, float, float] | None = None
        self.odom_vel = (0.0, 0.0)
        self.T_map_odom = (0.0, 0.0, 0.0)
        self.laser_offset: dict[str, tuple[float, float, float]] = {}
        self.objects: dict[str, dict] = {}
        self.rooms: list = []  # ten.rooms.RoomArea from /map/rooms (the floor plan), empty without one
        self.task: Task | None = None
        self._last_plan_t = -1e9
        self._last_status_t = -1e9
        self._ids = itertools.count(1)
        self.last_safety = ""
        self.cam_k: np.ndarray | None = None
        self.cam_width = 0
        self.T_base_cam: np.ndarray | None = None
        self.pose_hist: deque = deque(maxlen=200)  # (t, odom pose) for stamping camera frames
        self.fault: str | None = None  # e.g. "lost /scan for 0.4 s" while a sensor that was flowing is silent
        self._fault_topic: str | None = None
        self._fault_since = 0.0  # bus time the current fault was detected
        self._last_tf_t: float | None = None  # bus time of the last finite /tf transform
        self._last_status: dict | None = None  # what /ten/status last carried (the heartbeat repeats it)
        self.pub_cmd = self.create_publisher(Twist, "/cmd_vel")
        self.pub_map = self.create_publisher(OccupancyGrid, "/map", LATCHED_QOS)
        self.pub_plan = self.create_publisher(Path, "/plan")
        self.pub_status = self.create_publisher(String, "/ten/status")
        self.create_subscription(String, "/llm/directive", self._on_directive)
        self.create_subscription(PoseStamped, "/goal_pose", self._on_goal_pose)
        self.create_subscription(Bool, "/estop", self._on_estop)
        self.create_subscription(Odometry, "/odom", self._on_odom)
        self.create_subscription(LaserScan, "/scan", self._on_scan, SENSOR_QOS)
        self.create_subscription(TFMessage, "/tf", self._on_tf)
        self.create_subscription(String, "/vlm/objects", self._on_objects)
        self.create_subscription(String, "/vlm/detections", self._on_detections)
        self.create_subscription(String, "/vlm/request_scan", self._on_request_scan)
        self.create_subscription(String, "/map/rooms", self._on_rooms, LATCHED_QOS)
        self.create_subscription(CameraInfo, "/camera/color/camera_info", self._on_camera_info, SENSOR_QOS)
        self.action = self.create_action_server("navigate_to_pose", self._on_action_goal, self._on_action_cancel)
        self.create_timer(1.0 / self.cfg.control_rate, self._on_control)
        self.create_timer(self.cfg.map_publish_period, self._publish_map)
        self.create_timer(self.cfg.status_heartbeat_period, self._on_heartbeat)
        self._publish_status("idle", None, "ready")


    # ================================================================ inputs
    @property
    def pose(self) -> tuple[float, float, float] | None:
        """Robot pose in the map frame (map→odom ∘ odom→base_link)."""
        return None if self.odom_pose is None else compose(self.T_map_odom, self.odom_pose)

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose
        vals = (p.position.x, p.position.y, p.orientation.yaw(), msg.twist.twist.linear.x, msg.twist.twist.angular.z)
        if not all(math.isfinite(v) for v in vals):
            self.log.warning("ignoring non-finite odometry")
            return
        self.odom_pose = vals[:3]
        self.pose_hist.append((self.now(), vals[:3]))
        self.odom_vel = vals[3:]
        self.safety.on_odom(self.now())

    def _on_tf(self, msg: TFMessage) -> None:
        for tf in msg.transforms:
            tr, q = tf.transform.translation, tf.transform.rotation
            T = (tr.x, tr.y, Quaternion(q.x, q.y, q.z, q.w).yaw())
            if not all(math.isfinite(v) for v in T):
                continue
            self._last_tf_t = self.now()
            parent, child = tf.header.frame_id.lstrip("/"), tf.child_frame_id.lstrip("/")
            if parent == "map" and child == "odom":
                self.T_map_odom = T
            elif parent == "base_link":
                self.laser_offset[child] = T
                if child == "camera_link":
                    self.T_base_cam = _matrix(tr, q)

    def _on_scan(self, msg: LaserScan) -> None:
        ranges = np.asarray(msg.ranges, np.float32)
        if ranges.size == 0 or not math.isfinite(msg.angle_increment):
            self.log.warning("ignoring empty or malformed scan")
            return
        off = self.laser_offset.get(msg.header.frame_id.lstrip("/"), (0.0, 0.0, 0.0))
        angles = msg.angle_min + msg.angle_increment * np.arange(ranges.size)
        self.safety.on_scan(self.now(), angles, ranges, off)
        pose = self.pose
        if pose is None:
            return
        if self.map is None:
            r = self.cfg.resolution
            self.map = OccupancyMap(self.cfg, (round(pose[0] / r) * r, round(pose[1] / r) * r))
        self.map.integrate_scan(compose(pose, off), msg.angle_min, msg.angle_increment, ranges,
                                msg.range_min, msg.range_max)

    def _on_rooms(self, msg: String) -> None:
        """The floor plan: room outlines and doors a search goes through (malformed entries skipped)."""
        self.rooms = parse_plan(msg.data)

    def _on_objects(self, msg: String) -> None:
        try:
            data = json.loads(msg.data)
            if isinstance(data, dict):
                data = data.get("objects", [])
            self.objects = {str(o["id"]): o for o in data if isinstance(o, dict) and "id" in o}
        except (ValueError, TypeError, KeyError) as e:
            self.log.warning("ignoring malformed /vlm/objects: %s", e)

    def _on_estop(self, msg: Bool) -> None:
        on = bool(msg.data)
        if on and not self.safety.estop:
            self.safety.estop = True
            self._send_cmd(0.0, 0.0)
            if self.task is not None:
                self._finish("canceled", "emergency stop")
            self._publish_status("idle", None, "emergency stop active")
        elif not on and self.safety.estop:
            self.safety.estop = False
            self._publish_status("idle", None, "emergency stop released")

    def _on_camera_info(self, msg: CameraInfo) -> None:
        k = np.asarray(msg.k, float)
        if k.size == 9 and np.all(np.isfinite(k)) and k[0] > 0 and msg.width > 0:
            self.cam_k, self.cam_width = k.reshape(3, 3), int(msg.width)

    # ================================================================ task life
    def _start(self, task: Task) -> None:
        if self.task is not None:
            self._finish("canceled", f"preempted by {task.id}")
        if self.safety.estop:
            self.task = task
            self._finish("canceled", "emergency stop is active")
            return
        if task.kind == "invalid":
            self.task = task
            self._finish("failed", task.label or "invalid directive")
            return
        if task.kind in ("search", "route"):
            try:
                task.primitive = None
                task.behaviour = (SearchBehaviour(task.target, self.cfg, self.now(), task.target_id)
                                  if task.kind == "search" else RouteBehaviour(task.plan, self.cfg))
            except (PlanError, ValueError) as e:
                self.task = task
                self._finish("failed", str(e))
                return
        self.task = task
        self.controller.reset()
        self.monitor.reset(self.now())
        self.recovery.reset()
        if task.behaviour is not None:
            task.state = task.behaviour.state_name
            self._status_for(task, task.state, task.behaviour.message)
        elif task.kind == "move":
            self._set_state(task.primitive.state_name, "started")
        else:
            self._set_state("planning", "planning a path")
            self._plan()

    def _finish(self, state: str, message: str) -> None:
        t = self.task
        if t is None:
            return
        if state == "succeeded" and t.steps:
            nxt = self._task_from_directive(t.steps[0], t.id)
            nxt.steps, nxt.handle = t.steps[1:], t.handle
            self._status_for(t, "navigating", f"step done: {message}")
            self.task = None
            self._start(nxt)
            return
        self.task = None
        self.controller.reset()
        self._send_cmd(0.0, 0.0)
        self._status_for(t, state, message, reason=message if state == "failed" else None)
        if t.handle is not None and t.handle.active:
            if state == "succeeded":
                t.handle.succeed({"pose": list(self.pose or (0, 0, 0))})
            elif state == "failed":
                t.handle.abort(message)
            else:
                t.handle.canceled({"reason": message})

    def _set_state(self, state: str, message: str) -> None:
        t = self.task
        if t is None:
            return
        changed = state != t.state
        t.state = state
        if changed or message:
            self._status_for(t, state, message)

    # ================================================================ control
    def _on_control(self) -> None:
        now = self.now()
        self._check_sensors(now)
        t = self.task
        v = w = 0.0
        try:
            if t is not None and t.state in ACTIVE and self.odom_pose is not None and self.fault is None:
                v, w = self._step(t, now)
        except Exception as e:  # never crash the node: stop and fail the task
            self.log.exception("control step failed")
            self._finish("failed", f"internal error in the controller: {e}")
            v = w = 0.0
        self.safety.on_command(now)
        self._send_cmd(v, w)
        if self.task is not None and now - self._last_status_t >= self.cfg.status_period:
            self._status_for(self.task, self.task.state, "")

    def _check_sensors(self, now: float) -> None:
        """Fault when /scan, /odom or /tf, once flowing, is silent past its TenConfig limit: the robot is held
        at zero from this control cycle on and the status says so ("lost /scan for 0.4 s: stopped", "fault");
        the running task is paused, resumes when every sensor is back, and fails when the loss lasts
        ``fault_fail_after``; new goals are refused meanwhile. A sensor never heard from is no fault (the
        safety filter holds zero then)."""
        c = self.cfg
        lost = None
        for topic, ts, limit in (("/scan", self.safety.last_scan_t, c.scan_loss_timeout),
                                 ("/odom", self.safety.last_odom_t, c.odom_loss_timeout),
                                 ("/tf", self._last_tf_t, c.tf_loss_timeout)):
            if ts is not None and now - ts > limit:
                lost = (topic, now - ts)
                break
        t = self.task
        if lost is not None:
            if self.fault is None:
                self.fault, self._fault_topic, self._fault_since = f"lost {lost[0]} for {lost[1]:.1f} s", lost[0], now
                self.log.warning("%s: stopping", self.fault)
                if t is not None:
                    self._status_for(t, t.state, f"{self.fault}: stopped")
                else:
                    self._publish_status("idle", None, f"{self.fault}: stopped")
            elif t is not None and now - self._fault_since >= c.fault_fail_after:
                self._finish("failed", f"lost {lost[0]} for {lost[1]:.1f} s: stopped")
        elif self.fault is not None:
            topic, self.fault, self._fault_topic = self._fault_topic, None, None
            self.log.warning("%s is back", topic)
            if t is not None:  # the paused task goes on from where it is
                self.controller.reset()
                self.monitor.reset(now)
                self._status_for(t, t.state, f"{topic} is back: going on")
            else:
                self._publish_status("idle", None, f"{topic} is back: ready")

    def _on_heartbeat(self) -> None:
        """Republish the last status (fresh stamp, "heartbeat": true) when nothing was published for a
        heartbeat period, so a listener can tell a quiet TEN from a dead one."""
        if self._last_status is not None and \
                self.now() - self._last_status_t >= self.cfg.status_heartbeat_period - 1e-6:
            self._publish_status(**self._last_status, heartbeat=True)

    def _step(self, t: Task, now: float) -> tuple[float, float]:
        if t.state == "recovering":
            if t.behaviour is not None and (t.goal is None or t.sub != "goto"):
                t.state = t.behaviour.state_name  # the sub-goal was dropped: back to the behaviour
                self.recovery.reset()
                return 0.0, 0.0
            if not self.recovery.queue:
                self._plan()
                self.monitor.reset(now)
                return 0.0, 0.0
            prim = self.recovery.queue[0]
            v, w, done = prim.step(self.odom_pose)
            if done or (prim.kind == "drive" and self.safety.obstacle_ahead(v) is not None):
                self.recovery.queue.pop(0)
            return v, w
        if t.behaviour is not None:
            return self._step_behaviour(t, now)
        if t.kind == "move":
            return self._step_primitive(t, now)
        if t.scan is not None:
            return self._step_lookaround(t, now)
        return self._step_goto(t, now)

    def _step_primitive(self, t: Task, now: float) -> tuple[float, float]:
        v, w, done = t.primitive.step(self.odom_pose)
        if done:
            if t.behaviour is not None:
                t.sub, t.primitive = None, None
                view = self._view(t)
                if view is not None:
                    t.behaviour.on_sub_done(view, "primitive", True)
            else:
                self._finish("succeeded", "motion done")
            return 0.0, 0.0
        if v != 0.0 and self.safety.obstacle_ahead(v) is not None:
            t.blocked_since = t.blocked_since if t.blocked_since is not None else now
            if now - t.blocked_since > 3.0:
                if t.behaviour is not None:
                    t.sub, t.primitive, t.blocked_since = None, None, None
                    t.behaviour.on_sub_done(self._view(t), "primitive", False, "an obstacle blocks the motion")
                    return 0.0, 0.0
                self._finish("failed", "an obstacle blocks the motion")
                return 0.0, 0.0
        else:
            t.blocked_since = None
        return v, w

    def _step_behaviour(self, t: Task, now: float) -> tuple[float, float]:
        """Ask the behaviour what to do, then run its current sub-step (primitive or goto)."""
        view = self._view(t)
        if view is None:
            return 0.0, 0.0
        act = t.behaviour.tick(view)
        if act is not None and self._apply(t, act, now):
            return 0.0, 0.0
        if self.task is not t:
            return 0.0, 0.0
        if t.sub == "primitive":
            return self._step_primitive(t, now)
        if t.sub == "goto":
            return self._step_goto(t, now)
        return 0.0, 0.0

    def _apply(self, t: Task, act: Action, now: float) -> bool:
        """Carry out a behaviour's request; True when this cycle should command zero velocity."""
        msg = act.message or t.behaviour.message
        if act.kind == "succeed":
            self._finish("succeeded", msg)
            return True
        if act.kind == "fail":
            self._finish("failed", msg)
            return True
        if act.kind == "found":
            t.kind, t.target_id, t.behaviour, t.sub = "goto", act.target_id, None, None
            t.goal, t.path, t.primitive, t.initial_len = None, None, None, 0.0
            o = self.objects.get(act.target_id, {})
            self._set_state("planning", f"found the {o.get('label') or act.target_id}; going there")
            self.monitor.reset(now)  # progress toward the object starts now, not with the search
            self.recovery.reset()
            self._plan()
            return True
        if act.kind == "wait":
            t.sub, t.path, t.primitive = None, None, None
            return True
        if act.kind in ("rotate", "drive"):
            t.primitive = Primitive(act.kind, float(act.amount), self.cfg)
            t.sub, t.path = "primitive", None
        elif act.kind == "goto" and act.goal is not None:
            t.goal, t.sub, t.initial_len = act.goal, "goto", 0.0
            self.monitor.reset(now)
            self.recovery.reset()
            self._plan()
        else:
            raise ValueError(f"unknown behaviour action {act.kind!r}")
        if msg and msg != getattr(t, "last_message", None):
            t.last_message = msg
            self._status_for(t, t.state, msg)
        return False

    # ================================================================ outputs
    def _send_cmd(self, v: float, w: float) -> None:
        out = self.safety.filter(v, w, self.now())
        self.last_safety = out.reason
        msg = Twist()
        msg.linear.x, msg.angular.z = float(out.v), float(out.w)
        self.pub_cmd.publish(msg)
