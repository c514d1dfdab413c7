"""TaskExecutionNode: directives and goals -> map, A* plan, TEB control, recovery, safety -> /cmd_vel."""
from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from agent.bus import LATCHED_QOS, SENSOR_QOS
from agent.msgs import (Bool, LaserScan, OccupancyGrid, Odometry, Path, Pose, PoseStamped, Quaternion, String,
                        TFMessage, Twist, json_msg, stamp)
from agent.node import Node
from ten.config import TenConfig
from ten.controllers import make_controller
from ten.costmap import Costmap, build_costmap
from ten.goals import GoalPose, object_goal_candidates
from ten.mapping import OccupancyMap
from ten.planning import astar_result
from ten.primitives import Primitive, approach, from_motion, wrap
from ten.recovery import ProgressMonitor, Recovery
from ten.safety import SafetyFilter
from ten.smoothing import path_length, smooth_path

ACTIVE = ("planning", "navigating", "rotating", "moving", "recovering", "searching")
TERMINAL = ("succeeded", "failed", "canceled")


def compose(a, b) -> tuple[float, float, float]:
    """Planar pose a ∘ b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


@dataclass
class Task:
    """One directive or goal being executed."""
    id: str
    kind: str                      # goto | move | search
    target_id: str | None = None
    goal: GoalPose | None = None
    candidates: list = field(default_factory=list)
    primitive: Primitive | None = None
    state: str = "planning"
    handle: Any = None             # action GoalHandle, if from the action server
    path: np.ndarray | None = None
    initial_len: float = 0.0
    label: str | None = None       # for search: category to look for
    steps: list = field(default_factory=list)  # remaining sequence steps
    blocked_since: float | None = None


class TaskExecutionNode(Node):
    """The TEN (DESIGN §1): owns the occupancy map, plans, drives and reports."""

    def __init__(self, bus, cfg: TenConfig | None = None):
        super().__init__("ten", bus)
        self.cfg = cfg or TenConfig()
        self.controller = make_controller(self.cfg.controller, self.cfg)
        self.safety = SafetyFilter(self.cfg)
        self.monitor = ProgressMonitor(self.cfg)
        self.recovery = Recovery(self.cfg)
        self.map: OccupancyMap | None = None
        self.costmap: Costmap | None = None
        self._cm_version = -1
        self._cm_t = -1e9
        self.odom_pose: tuple[float, float, float] | None = None
        self.odom_vel = (0.0, 0.0)
        self.T_map_odom = (0.0, 0.0, 0.0)
        self.laser_offset: dict[str, tuple[float, float, float]] = {}
        self.objects: dict[str, dict] = {}
        self.task: Task | None = None
        self._last_plan_t = -1e9
        self._last_status_t = -1e9
        self._ids = itertools.count(1)
        self.last_safety = ""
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
        self.action = self.create_action_server("navigate_to_pose", self._on_action_goal, self._on_action_cancel)
        self.create_timer(1.0 / self.cfg.control_rate, self._on_control)
        self.create_timer(self.cfg.map_publish_period, self._publish_map)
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
        self.odom_vel = vals[3:]
        self.safety.on_odom(self.now())

    def _on_tf(self, msg: TFMessage) -> None:
        for tf in msg.transforms:
            tr, q = tf.transform.translation, tf.transform.rotation
            T = (tr.x, tr.y, Quaternion(q.x, q.y, q.z, q.w).yaw())
            if not all(math.isfinite(v) for v in T):
                continue
            parent, child = tf.header.frame_id.lstrip("/"), tf.child_frame_id.lstrip("/")
            if parent == "map" and child == "odom":
                self.T_map_odom = T
            elif parent == "base_link":
                self.laser_offset[child] = T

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

    # ================================================================ goals in
    def _on_directive(self, msg: String) -> None:
        try:
            d = json.loads(msg.data)
            if not isinstance(d, dict):
                raise ValueError("directive is not a JSON object")
        except ValueError as e:
            self._publish_status("failed", None, f"invalid directive: {e}", reason=str(e))
            return
        tid = str(d.get("id") or f"directive-{next(self._ids)}")
        intent = d.get("intent")
        if intent == "stop":
            if self.task is not None:
                self._finish("canceled", "stopped by request")
            self._send_cmd(0.0, 0.0)
            self._status_for(Task(tid, "stop"), "succeeded", "stopped")
            self._publish_status("idle", None, "stopped")
            return
        if intent not in ("navigate", "find", "move", "sequence"):
            return  # describe, chat, ... are not the TEN's
        self._start(self._task_from_directive(d, tid))

    def _task_from_directive(self, d: dict, tid: str) -> Task:
        intent = d.get("intent")
        if intent == "sequence":
            steps = [s for s in (d.get("steps") or []) if isinstance(s, dict)]
            if not steps:
                return Task(tid, "invalid", label="sequence directive has no steps")
            t = self._task_from_directive(steps[0], tid)
            t.steps = steps[1:]
            return t
        if intent == "move":
            try:
                return Task(tid, "move", primitive=from_motion(d.get("motion"), self.cfg))
            except ValueError as e:
                return Task(tid, "invalid", label=str(e))
        target = d.get("target") if isinstance(d.get("target"), dict) else {}
        oid = d.get("target_id")
        if intent in ("navigate", "find") and oid is not None and str(oid) in self.objects:
            return Task(tid, "goto", target_id=str(oid))
        if intent == "find" and self.cfg.find_search:
            return Task(tid, "search", target_id=None if oid is None else str(oid), label=target.get("category"),
                        primitive=Primitive("rotate", 2 * math.pi, self.cfg))
        why = "no target_id in the directive" if oid is None else f"object {oid!r} is not among the objects I know"
        return Task(tid, "invalid", target_id=None if oid is None else str(oid), label=why)

    def _on_goal_pose(self, msg: PoseStamped) -> None:
        p = msg.pose
        g = (p.position.x, p.position.y, p.orientation.yaw())
        tid = f"goal_pose-{next(self._ids)}"
        if not all(math.isfinite(v) for v in g):
            self._status_for(Task(tid, "goto"), "failed", "goal pose is not finite", reason="goal pose is not finite")
            return
        if msg.header.frame_id.lstrip("/") == "odom":
            g = compose(self.T_map_odom, g)
        self._start(Task(tid, "goto", goal=GoalPose(*g, kind="pose")))

    def _on_action_goal(self, handle) -> str | None:
        goal = handle.goal if isinstance(handle.goal, dict) else {}
        if self.safety.estop:
            return "emergency stop is active"
        tid = str(goal.get("id") or f"action-{handle.goal_id}")
        if "pose" in goal:
            try:
                x, y, yaw = (float(v) for v in goal["pose"])
            except (TypeError, ValueError):
                return "goal 'pose' must be [x, y, yaw]"
            if not all(math.isfinite(v) for v in (x, y, yaw)):
                return "goal pose is not finite"
            task = Task(tid, "goto", goal=GoalPose(x, y, yaw, kind="pose"), handle=handle)
        elif "object_id" in goal:
            oid = str(goal["object_id"])
            if oid not in self.objects:
                return f"unknown object {oid!r}"
            task = Task(tid, "goto", target_id=oid, handle=handle)
        else:
            return "goal needs 'pose': [x, y, yaw] or 'object_id'"
        self.bus.call_soon(lambda: self._start(task))
        return None

    def _on_action_cancel(self, handle) -> None:
        if self.task is not None and self.task.handle is handle:
            self._finish("canceled", "canceled by the client")
        else:
            handle.canceled()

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
        self.task = task
        self.controller.reset()
        self.monitor.reset(self.now())
        self.recovery.reset()
        if task.kind in ("move", "search"):
            self._set_state(task.primitive.state_name if task.kind == "move" else "searching", "started")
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

    # ================================================================ planning
    def _ensure_costmap(self, force: bool = False) -> Costmap | None:
        m = self.map
        if m is None:
            return None
        now = self.now()
        if force or self.costmap is None or (m.version != self._cm_version and now - self._cm_t >= self.cfg.costmap_period):
            self.costmap = build_costmap(m.occupied(), m.resolution, m.origin, self.cfg, m.unknown())
            self._cm_version, self._cm_t = m.version, now
        return self.costmap

    def _goal_desc(self, t: Task) -> str:
        if t.target_id:
            o = self.objects.get(t.target_id, {})
            return f"the {o.get('label') or o.get('category') or t.target_id}"
        return "the goal pose"

    def _plan(self) -> None:
        """(Re)plan the global path for the current goto task; may fail the task."""
        t = self.task
        pose = self.pose
        cm = self._ensure_costmap(force=True)
        self._last_plan_t = self.now()
        if t is None or pose is None or cm is None:
            return  # wait for odometry and the first scan
        if t.target_id:
            obj = self.objects.get(t.target_id)
            if obj is None:
                self._finish("failed", f"object {t.target_id!r} is no longer known")
                return
            try:
                t.candidates = object_goal_candidates(obj, cm, pose, self.cfg)
            except ValueError as e:
                self._finish("failed", str(e))
                return
            if not t.candidates:
                self._finish("failed", f"there is no free spot from which I can see {self._goal_desc(t)}")
                return
        else:
            t.candidates = [t.goal]
        start = cm.world_to_cell(pose[0], pose[1])
        if not cm.inside(*start):
            self._finish("failed", "I am outside my map")
            return
        w = cm.weights
        if not np.isfinite(w[start]):  # starting inside the inflated zone: let it escape
            w = w.copy()
            r0, c0 = start
            k = int(math.ceil((self.cfg.robot_radius + 0.1) / cm.resolution))
            sl = (slice(max(r0 - k, 0), r0 + k + 1), slice(max(c0 - k, 0), c0 + k + 1))
            blk = w[sl]
            blk[~np.isfinite(blk) & (cm.dist[sl] > 0)] = 50.0
        reasons = []
        for g in t.candidates:
            gc = cm.world_to_cell(g.x, g.y)
            if not cm.inside(*gc):
                reasons.append("the goal is outside my map")
                continue
            if not np.isfinite(w[gc]):
                reasons.append("the goal is inside or too close to an obstacle")
                continue
            cap = self.cfg.max_expansions or w.size
            res = astar_result(w, start, gc, max_expansions=cap)
            if res.path is not None:
                t.goal = g
                t.path = smooth_path(cm, res.path, use_shortcut=self.cfg.shortcut)
                t.path[-1] = (g.x, g.y)
                if t.initial_len <= 0:
                    t.initial_len = max(path_length(t.path), 1e-3)
                self._publish_plan(t.path, g)
                if t.state in ("planning", "recovering"):
                    self._set_state("navigating", "following the path")
                return
            reasons.append(res.reason)
        t.path = None
        self._start_recovery(f"no path ({reasons[0] if reasons else 'no goal'})")

    def _start_recovery(self, cause: str) -> None:
        t = self.task
        if t is None:
            return
        back_ok = self.safety.obstacle_ahead(-0.1) is None
        if not self.recovery.start(cause, back_ok):
            self._finish("failed", self.recovery.give_up_reason(self._goal_desc(t)) + f" [{cause}]")
            return
        self.controller.reset()
        self._set_state("recovering", f"recovery {self.recovery.tries}/{self.cfg.recovery_tries}: {cause}")

    # ================================================================ control
    def _on_control(self) -> None:
        now = self.now()
        t = self.task
        v = w = 0.0
        try:
            if t is not None and t.state in ACTIVE and self.odom_pose is not None:
                v, w = self._step(t, now)
        except Exception as e:  # never crash the node: stop and fail the task
            self.log.exception("control step failed")
            self._finish("failed", f"internal error in the controller: {e}")
            v = w = 0.0
        self.safety.on_command(now)
        self._send_cmd(v, w)
        if self.task is not None and now - self._last_status_t >= self.cfg.status_period:
            self._status_for(self.task, self.task.state, "")

    def _step(self, t: Task, now: float) -> tuple[float, float]:
        if t.state == "recovering":
            if not self.recovery.queue:
                self._plan()
                self.monitor.reset(now)
                return 0.0, 0.0
            prim = self.recovery.queue[0]
            v, w, done = prim.step(self.odom_pose)
            if done or (prim.kind == "drive" and self.safety.obstacle_ahead(v) is not None):
                self.recovery.queue.pop(0)
            return v, w
        if t.kind in ("move", "search"):
            if t.kind == "search":
                hit = self._find_target(t)
                if hit is not None:
                    t.kind, t.target_id, t.primitive = "goto", hit, None
                    self._set_state("planning", f"found {hit}")
                    self._plan()
                    return 0.0, 0.0
            v, w, done = t.primitive.step(self.odom_pose)
            if done:
                if t.kind == "search":
                    self._finish("failed", f"I looked around but did not see {'the ' + t.label if t.label else t.target_id}")
                else:
                    self._finish("succeeded", "motion done")
                return 0.0, 0.0
            if v != 0.0 and self.safety.obstacle_ahead(v) is not None:
                t.blocked_since = t.blocked_since if t.blocked_since is not None else now
                if now - t.blocked_since > 3.0:
                    self._finish("failed", "an obstacle blocks the motion")
                    return 0.0, 0.0
            else:
                t.blocked_since = None
            return v, w
        # goto
        if t.path is None or t.goal is None:
            if now - self._last_plan_t > 0.5:
                self._plan()
            return 0.0, 0.0
        if now - self._last_plan_t >= self.cfg.replan_period:
            self._plan()
            if self.task is not t or t.path is None or t.state != "navigating":
                return 0.0, 0.0
        pose = self.pose
        g = t.goal
        dist = math.hypot(g.x - pose[0], g.y - pose[1])
        remaining = self._remaining(t, pose)
        if dist < self.cfg.approach_dist:
            v, w, done = approach(pose, (g.x, g.y, g.yaw), self.cfg)
            if done:
                self._finish("succeeded", "arrived")
                return 0.0, 0.0
        else:
            cm = self._ensure_costmap()
            ahead = t.path[min(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)) + 6, len(t.path) - 1)]
            err = wrap(math.atan2(ahead[1] - pose[1], ahead[0] - pose[0]) - pose[2])
            if abs(err) > 1.0:  # face the path first (rotation shim)
                v, w = 0.0, max(-1.5, min(1.5, 2.0 * err))
            else:
                res = self.controller.plan(pose, self.odom_vel, t.path, cm, goal_yaw=g.yaw)
                v, w = res.v, res.w
                if not res.feasible:
                    v = 0.0
                    self._plan()
        problem = self.monitor.update(now, remaining, w)
        if problem:
            self._start_recovery(problem)
            return 0.0, 0.0
        return v, w

    def _remaining(self, t: Task, pose) -> float:
        if t.path is None or len(t.path) < 2:
            return math.hypot(t.goal.x - pose[0], t.goal.y - pose[1]) if t.goal else 0.0
        i = int(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)))
        return float(np.linalg.norm(t.path[i] - pose[:2]) + path_length(t.path[i:]))

    def _find_target(self, t: Task) -> str | None:
        if t.target_id and t.target_id in self.objects:
            return t.target_id
        if t.label:
            hits = [o for o in self.objects.values() if (o.get("label") or o.get("category")) == t.label]
            if hits:
                return str(max(hits, key=lambda o: float(o.get("confidence") or 0.0))["id"])
        return None

    # ================================================================ outputs
    def _send_cmd(self, v: float, w: float) -> None:
        out = self.safety.filter(v, w, self.now())
        self.last_safety = out.reason
        msg = Twist()
        msg.linear.x, msg.angular.z = float(out.v), float(out.w)
        self.pub_cmd.publish(msg)

    def _status_for(self, t: Task, state: str, message: str, reason: str | None = None) -> None:
        pose = self.pose
        goal = {"id": t.id, "target_id": t.target_id, "pose": t.goal.as_list() if t.goal else None}
        d: dict[str, Any] = {}
        if t.goal is not None and pose is not None and t.kind == "goto":
            rem = self._remaining(t, pose)
            d["distance_remaining"] = round(rem, 3)
            d["eta"] = round(rem / (0.8 * self.cfg.max_vel), 2)
            progress = 1.0 - rem / t.initial_len if t.initial_len > 0 else 0.0
        elif t.primitive is not None and self.odom_pose is not None and t.primitive.start is not None:
            total = abs(t.primitive.amount) or 1.0
            progress = 1.0 - abs(t.primitive.remaining(self.odom_pose)) / total
        else:
            progress = 0.0
        if state == "succeeded":
            progress = 1.0
        self._publish_status(state, goal, message, progress=progress, reason=reason, **d)
        if t.handle is not None and t.handle.active and state in ACTIVE:
            t.handle.publish_feedback({"state": state, "progress": progress, **d})

    def _publish_status(self, state: str, goal: dict | None, message: str, progress: float = 0.0,
                        reason: str | None = None, **extra: Any) -> None:
        d = {"state": state, "goal": goal, "progress": round(max(0.0, min(1.0, progress)), 3), "message": message}
        if reason:
            d["reason"] = reason
        d.update(extra)
        self._last_status_t = self.now()
        self.pub_status.publish(json_msg(d))

    def _publish_plan(self, pts: np.ndarray, g: GoalPose) -> None:
        msg = Path(header=stamp(self.now(), "map"))
        for i, (x, y) in enumerate(pts):
            yaw = g.yaw if i == len(pts) - 1 else math.atan2(pts[min(i + 1, len(pts) - 1)][1] - y,
                                                             pts[min(i + 1, len(pts) - 1)][0] - x)
            ps = PoseStamped(header=stamp(self.now(), "map"))
            ps.pose = Pose()
            ps.pose.position.x, ps.pose.position.y = float(x), float(y)
            ps.pose.orientation = Quaternion.from_yaw(yaw)
            msg.poses.append(ps)
        self.pub_plan.publish(msg)

    def map_message(self) -> OccupancyGrid | None:
        """The current map as a nav_msgs/OccupancyGrid (None before the first scan)."""
        m = self.map
        if m is None:
            return None
        msg = OccupancyGrid(header=stamp(self.now(), "map"))
        msg.info.resolution = m.resolution
        msg.info.height, msg.info.width = m.shape
        msg.info.origin.position.x, msg.info.origin.position.y = m.origin
        msg.data = m.to_ros_data()
        return msg

    def _publish_map(self) -> None:
        msg = self.map_message()
        if msg is not None:
            self.pub_map.publish(msg)

    def save_map(self, path_yaml: str) -> tuple[str, str]:
        """Write the map as Nav2 map_server PGM + YAML."""
        from ten.mapio import save_map
        msg = self.map_message()
        if msg is None:
            raise RuntimeError("no map yet: no scan has been received")
        return save_map(path_yaml, msg.data, msg.info.width, msg.info.height, msg.info.resolution,
                        (*self.map.origin, 0.0))

    def load_map(self, path_yaml: str) -> None:
        """Start from a saved map (replaces the current grid)."""
        from ten.mapio import load_map
        d = load_map(path_yaml)
        if self.map is None:
            self.map = OccupancyMap(self.cfg)
        self.map.load_ros_data(d["data"], d["width"], d["height"], d["resolution"], d["origin"][:2])
        self._ensure_costmap(force=True)
