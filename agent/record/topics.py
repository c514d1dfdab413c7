"""Every topic nacbot publishes (DESIGN §2 plus internal ones), with its type and QoS."""
from __future__ import annotations

from agent.core.bus.base import DEFAULT_QOS, LATCHED_QOS, SENSOR_QOS, QoS
from agent.core import msgs

KNOWN_TOPICS: dict[str, tuple[type, QoS]] = {
    "/nac/user_text": (msgs.String, DEFAULT_QOS),
    "/nac/reply": (msgs.String, DEFAULT_QOS),
    "/llm/directive": (msgs.String, DEFAULT_QOS),
    "/vlm/objects": (msgs.String, LATCHED_QOS),
    "/vlm/detections": (msgs.String, DEFAULT_QOS),
    "/vlm/request_scan": (msgs.String, DEFAULT_QOS),
    "/vlm/annotated": (msgs.Image, SENSOR_QOS),
    "/ten/status": (msgs.String, DEFAULT_QOS),
    "/cmd_vel": (msgs.Twist, DEFAULT_QOS),
    "/goal_pose": (msgs.PoseStamped, DEFAULT_QOS),
    "/odom": (msgs.Odometry, SENSOR_QOS),
    "/scan": (msgs.LaserScan, SENSOR_QOS),
    "/camera/color/image_raw": (msgs.Image, SENSOR_QOS),
    "/camera/depth/image_raw": (msgs.Image, SENSOR_QOS),
    "/camera/color/camera_info": (msgs.CameraInfo, SENSOR_QOS),
    "/tf": (msgs.TFMessage, DEFAULT_QOS),
    "/map": (msgs.OccupancyGrid, LATCHED_QOS),
    "/map/rooms": (msgs.String, LATCHED_QOS),
    "/plan": (msgs.Path, DEFAULT_QOS),
    "/estop": (msgs.Bool, DEFAULT_QOS),
    "/camera/segmentation/image_raw": (msgs.Image, SENSOR_QOS),
    "/sim/objects": (msgs.String, LATCHED_QOS),
    "/sim/collisions": (msgs.String, DEFAULT_QOS),
    "/sim/pose": (msgs.String, DEFAULT_QOS),
}


def message_class(ros_type: str) -> type:
    """Our dataclass for a ROS type name; unknown names list the known ones."""
    by_type = {c.ros_type: c for c in vars(msgs).values() if isinstance(c, type) and hasattr(c, "ros_type")}
    if ros_type not in by_type:
        raise ValueError(f"no nacbot message class for {ros_type!r}; known: {sorted(by_type)}")
    return by_type[ros_type]
