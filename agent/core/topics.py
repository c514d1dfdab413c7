"""The one topic table: name, message type, QoS and JSON payload type of every topic.

DESIGN §2 topics are marked ``contract``; the internal ones are docs/ARCHITECTURE.md's. The ROS 2
backend takes its sensor (best-effort) and latched sets from here, the recorder records these,
and nodes may create their publishers and subscriptions from a row (``TOPICS[name].qos``).
"""
from __future__ import annotations

from dataclasses import dataclass

from agent.core import msgs, payloads
from agent.core.bus.base import DEFAULT_QOS, LATCHED_QOS, SENSOR_QOS, QoS


@dataclass(frozen=True)
class Topic:
    """One row: the topic's name, message class, QoS and (for std_msgs/String JSON) payload model."""
    name: str
    msg: type
    qos: QoS = DEFAULT_QOS
    payload: type | None = None   # model in agent.core.payloads for the String's JSON; None = not JSON
    contract: bool = False        # listed in DESIGN §2
    plain_text: bool = False      # the String may also be plain text (/nac/user_text)


_ROWS = [
    Topic("/nac/user_text", msgs.String, DEFAULT_QOS, payloads.UserText, contract=True, plain_text=True),
    Topic("/nac/reply", msgs.String, DEFAULT_QOS, payloads.Reply, contract=True),
    Topic("/llm/directive", msgs.String, DEFAULT_QOS, payloads.Directive, contract=True),
    Topic("/vlm/objects", msgs.String, LATCHED_QOS, payloads.Objects, contract=True),
    Topic("/ten/status", msgs.String, DEFAULT_QOS, payloads.Status, contract=True),
    Topic("/cmd_vel", msgs.Twist, DEFAULT_QOS, contract=True),
    Topic("/goal_pose", msgs.PoseStamped, DEFAULT_QOS, contract=True),
    Topic("/odom", msgs.Odometry, DEFAULT_QOS, contract=True),
    Topic("/scan", msgs.LaserScan, SENSOR_QOS, contract=True),
    Topic("/camera/color/image_raw", msgs.Image, SENSOR_QOS, contract=True),
    Topic("/camera/depth/image_raw", msgs.Image, SENSOR_QOS, contract=True),
    Topic("/camera/color/camera_info", msgs.CameraInfo, SENSOR_QOS, contract=True),
    Topic("/tf", msgs.TFMessage, DEFAULT_QOS, contract=True),
    Topic("/map", msgs.OccupancyGrid, LATCHED_QOS, contract=True),
    Topic("/plan", msgs.Path, DEFAULT_QOS, contract=True),
    Topic("/estop", msgs.Bool, DEFAULT_QOS, contract=True),
    Topic("/camera/segmentation/image_raw", msgs.Image, SENSOR_QOS, contract=True),
    Topic("/sim/objects", msgs.String, LATCHED_QOS, payloads.SimObjects, contract=True),
    Topic("/map/rooms", msgs.String, LATCHED_QOS, payloads.Rooms, contract=True),
    # internal (docs/ARCHITECTURE.md)
    Topic("/vlm/detections", msgs.String, DEFAULT_QOS, payloads.Detections),
    Topic("/vlm/request_scan", msgs.String, DEFAULT_QOS, payloads.ScanRequest),
    Topic("/vlm/annotated", msgs.Image, SENSOR_QOS),
    Topic("/vlm/status", msgs.String, LATCHED_QOS, payloads.VlmStatus),
    Topic("/sim/collisions", msgs.String, DEFAULT_QOS, payloads.Collision),
    Topic("/sim/pose", msgs.String, DEFAULT_QOS, payloads.SimPose),
    Topic("/sim/base_status", msgs.String, LATCHED_QOS, payloads.JsonAny),
]

TOPICS: dict[str, Topic] = {t.name: t for t in _ROWS}

SENSOR_TOPICS = frozenset(t.name for t in _ROWS if not t.qos.reliable)   # best effort
LATCHED_TOPICS = frozenset(t.name for t in _ROWS if t.qos.transient_local)


def topic(name: str) -> Topic:
    """The row of ``name``; an unknown name lists the known ones."""
    if name not in TOPICS:
        raise KeyError(f"unknown topic {name!r}; known: {', '.join(sorted(TOPICS))}")
    return TOPICS[name]


def decode(name: str, data: str) -> object:
    """The payload model of a message on topic ``name`` (raises PayloadError; KeyError for no model)."""
    row = topic(name)
    if row.payload is None:
        raise KeyError(f"{name} carries {row.msg.ros_type}, not JSON")
    return row.payload.decode(data)
