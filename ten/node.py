"""TaskExecutionNode: directives and goals -> map, A* plan, TEB control, recovery, safety -> /cmd_vel.

The node holds only its subscriptions, timers and publishers and wires small collaborators, each with
its own declared state, that receive what they need explicitly:

- :class:`ten.robot_state.RobotState`  odometry, map->odom and the sensor mounts from /tf, pose history
- :class:`ten.map_state.MapState`      occupancy map from /scan, costmap upkeep, /map, map files
- :class:`ten.perception_inputs.PerceptionIntake`  /vlm/objects, /map/rooms, camera info, detections
- :class:`ten.safety.SafetyFilter` + :class:`ten.safety.CommandOutput`  the last stage before /cmd_vel
- :class:`ten.health.SensorWatch`      lost /scan, /odom, /tf
- :class:`ten.status.StatusPublisher`  /ten/status (heartbeat, action feedback) and /plan
- :class:`ten.executor.TaskExecutor`   the running task's life and control step, with its
  :class:`ten.drive.Driver` (planning, recovery, path following)
- :class:`ten.goal_inputs.GoalIntake`  /llm/directive, /goal_pose and action goals -> tasks
"""
from __future__ import annotations

import math

import numpy as np

from agent.core.bus import LATCHED_QOS, SENSOR_QOS
from agent.core.msgs import (Bool, CameraInfo, LaserScan, OccupancyGrid, Odometry, Path, PoseStamped, String,
                             TFMessage, Twist)
from agent.core.node import Node
from ten.config import TenConfig
from ten.costmap import Costmap
from ten.executor import TaskExecutor
from ten.goal_inputs import GoalIntake, compose
from ten.health import SensorWatch
from ten.map_state import MapState
from ten.mapping import OccupancyMap
from ten.perception_inputs import PerceptionIntake
from ten.robot_state import Pose2, RobotState
from ten.safety import CommandOutput, SafetyFilter
from ten.status import StatusPublisher
from ten.tasks import ACTIVE, TERMINAL, Task

__all__ = ["TaskExecutionNode", "Task", "ACTIVE", "TERMINAL", "compose"]


class TaskExecutionNode(Node):
    """The TEN (DESIGN §1): owns the occupancy map, plans, drives and reports."""

    def __init__(self, bus, cfg: TenConfig | None = None):
        super().__init__("ten", bus)
        self.cfg = (cfg or TenConfig()).validate()
        self.robot = RobotState()
        self.maps = MapState(self.cfg)
        self.perception = PerceptionIntake(self.cfg, self.robot, self.maps, self.log)
        self.safety = SafetyFilter(self.cfg)
        self.health = SensorWatch(self.cfg)
        self.cmd = CommandOutput(self.create_publisher(Twist, "/cmd_vel"), self.safety, self.now)
        self.pub_map = self.create_publisher(OccupancyGrid, "/map", LATCHED_QOS)
        pub_plan = self.create_publisher(Path, "/plan")
        self.status = StatusPublisher(self.create_publisher(String, "/ten/status"), pub_plan, self.now, self.cfg,
                                      self.robot, self.health)
        self.executor = TaskExecutor(self.cfg, self.now, self.log, self.robot, self.maps, self.perception,
                                     self.safety, self.cmd, self.status, self.health)
        self.goals = GoalIntake(self.cfg, self.log, self.bus.call_soon, self.robot, self.maps, self.perception,
                                self.safety, self.health, self.status, self.executor)
        self.create_subscription(String, "/llm/directive", self.goals.on_directive)
        self.create_subscription(PoseStamped, "/goal_pose", self.goals.on_goal_pose)
        self.create_subscription(Bool, "/estop", self._on_estop)
        self.create_subscription(Odometry, "/odom", self._on_odom)
        self.create_subscription(LaserScan, "/scan", self._on_scan, SENSOR_QOS)
        self.create_subscription(TFMessage, "/tf", self._on_tf)
        self.create_subscription(String, "/vlm/objects", self.perception.on_objects)
        self.create_subscription(String, "/vlm/detections", self._on_detections)
        self.create_subscription(String, "/vlm/request_scan", self._on_request_scan)
        self.create_subscription(String, "/map/rooms", self.perception.on_rooms, LATCHED_QOS)
        self.create_subscription(CameraInfo, "/camera/color/camera_info", self.perception.on_camera_info, SENSOR_QOS)
        self.action = self.create_action_server("navigate_to_pose", self.goals.on_action_goal,
                                                self.executor.cancel_action)
        self.create_timer(1.0 / self.cfg.control_rate, self._on_control)
        self.create_timer(self.cfg.map_publish_period, self._publish_map)
        self.create_timer(self.cfg.status_heartbeat_period, self.status.heartbeat)
        self.status.publish("idle", None, "ready")

    # ================================================================ read-only views for tools and tests
    @property
    def pose(self) -> Pose2 | None:
        """Robot pose in the map frame."""
        return self.robot.pose

    @property
    def map(self) -> OccupancyMap | None:
        """The occupancy map (None before the first scan)."""
        return self.maps.map

    @property
    def costmap(self) -> Costmap | None:
        return self.maps.costmap

    @property
    def objects(self) -> dict[str, dict]:
        """The /vlm/objects entries by id."""
        return self.perception.objects

    @property
    def rooms(self) -> list:
        """The floor plan's rooms (ten.rooms.RoomArea)."""
        return self.perception.rooms

    @property
    def task(self) -> Task | None:
        """The task being carried out."""
        return self.executor.task

    # ================================================================ sensor callbacks
    def _on_odom(self, msg: Odometry) -> None:
        if not self.robot.on_odom(msg, self.now()):
            self.log.warning("ignoring non-finite odometry")
            return
        self.safety.on_odom(self.now())

    def _on_tf(self, msg: TFMessage) -> None:
        self.robot.on_tf(msg, self.now())

    def _on_scan(self, msg: LaserScan) -> None:
        ranges = np.asarray(msg.ranges, np.float32)
        if ranges.size == 0 or not math.isfinite(msg.angle_increment):
            self.log.warning("ignoring empty or malformed scan")
            return
        off = self.robot.mount(msg.header.frame_id.lstrip("/"))
        angles = msg.angle_min + msg.angle_increment * np.arange(ranges.size)
        self.safety.on_scan(self.now(), angles, ranges, off)
        pose = self.robot.pose
        if pose is None:
            return
        self.maps.integrate_scan(pose, compose(pose, off), msg.angle_min, msg.angle_increment, ranges,
                                 msg.range_min, msg.range_max)

    def _on_estop(self, msg: Bool) -> None:
        self.executor.estop(bool(msg.data))

    def _on_request_scan(self, msg: String) -> None:
        oid = self.perception.scan_request(msg)
        if oid is not None:
            self.executor.request_scan(oid)

    def _on_detections(self, msg: String) -> None:
        """Detections feed only a running search with interest guidance (decoded only then)."""
        search = self.executor.searching()
        if search is not None and self.cfg.search_guidance == "interest":
            self.perception.feed_detections(msg, search, self.now())

    # ================================================================ timers and map files
    def _on_control(self) -> None:
        self.executor.control(self.now())

    def _publish_map(self) -> None:
        msg = self.maps.message(self.now())
        if msg is not None:
            self.pub_map.publish(msg)

    def map_message(self) -> OccupancyGrid | None:
        """The current map as a nav_msgs/OccupancyGrid (None before the first scan)."""
        return self.maps.message(self.now())

    def save_map(self, path_yaml: str) -> tuple[str, str]:
        """Write the map as Nav2 map_server PGM + YAML."""
        return self.maps.save(path_yaml, self.now())

    def load_map(self, path_yaml: str) -> None:
        """Start from a saved map (replaces the current grid)."""
        self.maps.load(path_yaml, self.now())
