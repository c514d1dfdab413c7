"""Message dataclasses mirroring the ROS 2 standard types of DESIGN §2.

Field names follow the ROS definitions exactly so that the ROS 2 backend can
convert by name; every class carries its ROS type name in ``ros_type``.
Array-valued fields (image data, scan ranges, occupancy data) hold numpy arrays
in-process to avoid copies.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np


@dataclass
class Time:
    sec: int = 0
    nanosec: int = 0
    ros_type: ClassVar[str] = "builtin_interfaces/msg/Time"

    @staticmethod
    def from_sec(t: float) -> "Time":
        s = math.floor(t)
        ns = int(round((t - s) * 1e9))
        if ns >= 1_000_000_000:  # t just below a whole second rounds up to it, not to s + 0 ns
            s, ns = s + 1, ns - 1_000_000_000
        return Time(int(s), ns)

    def to_sec(self) -> float:
        return self.sec + self.nanosec * 1e-9


@dataclass
class Header:
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""
    ros_type: ClassVar[str] = "std_msgs/msg/Header"


@dataclass
class String:
    data: str = ""
    ros_type: ClassVar[str] = "std_msgs/msg/String"


@dataclass
class Bool:
    data: bool = False
    ros_type: ClassVar[str] = "std_msgs/msg/Bool"


@dataclass
class Vector3:
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    ros_type: ClassVar[str] = "geometry_msgs/msg/Vector3"


@dataclass
class Point:
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    ros_type: ClassVar[str] = "geometry_msgs/msg/Point"


@dataclass
class Quaternion:
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    w: float = 1.0
    ros_type: ClassVar[str] = "geometry_msgs/msg/Quaternion"

    @staticmethod
    def from_yaw(yaw: float) -> "Quaternion":
        return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))

    def yaw(self) -> float:
        return math.atan2(2.0 * (self.w * self.z + self.x * self.y),
                          1.0 - 2.0 * (self.y * self.y + self.z * self.z))


@dataclass
class Pose:
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)
    ros_type: ClassVar[str] = "geometry_msgs/msg/Pose"


@dataclass
class PoseStamped:
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)
    ros_type: ClassVar[str] = "geometry_msgs/msg/PoseStamped"


@dataclass
class Twist:
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)
    ros_type: ClassVar[str] = "geometry_msgs/msg/Twist"


@dataclass
class PoseWithCovariance:
    pose: Pose = field(default_factory=Pose)
    covariance: list[float] = field(default_factory=lambda: [0.0] * 36)
    ros_type: ClassVar[str] = "geometry_msgs/msg/PoseWithCovariance"


@dataclass
class TwistWithCovariance:
    twist: Twist = field(default_factory=Twist)
    covariance: list[float] = field(default_factory=lambda: [0.0] * 36)
    ros_type: ClassVar[str] = "geometry_msgs/msg/TwistWithCovariance"


@dataclass
class Odometry:
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)
    ros_type: ClassVar[str] = "nav_msgs/msg/Odometry"


@dataclass
class LaserScan:
    header: Header = field(default_factory=Header)
    angle_min: float = 0.0  # rad
    angle_max: float = 0.0  # rad
    angle_increment: float = 0.0  # rad
    time_increment: float = 0.0  # s
    scan_time: float = 0.0  # s
    range_min: float = 0.0  # m
    range_max: float = 0.0  # m
    ranges: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))
    intensities: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))
    ros_type: ClassVar[str] = "sensor_msgs/msg/LaserScan"


@dataclass
class Image:
    header: Header = field(default_factory=Header)
    height: int = 0
    width: int = 0
    encoding: str = ""  # rgb8, 32FC1, 32SC1
    is_bigendian: int = 0
    step: int = 0
    data: np.ndarray = field(default_factory=lambda: np.zeros(0, np.uint8))  # flat uint8
    ros_type: ClassVar[str] = "sensor_msgs/msg/Image"


@dataclass
class RegionOfInterest:
    x_offset: int = 0
    y_offset: int = 0
    height: int = 0
    width: int = 0
    do_rectify: bool = False
    ros_type: ClassVar[str] = "sensor_msgs/msg/RegionOfInterest"


@dataclass
class CameraInfo:
    header: Header = field(default_factory=Header)
    height: int = 0
    width: int = 0
    distortion_model: str = "plumb_bob"
    d: list[float] = field(default_factory=lambda: [0.0] * 5)
    k: list[float] = field(default_factory=lambda: [0.0] * 9)
    r: list[float] = field(default_factory=lambda: [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0])
    p: list[float] = field(default_factory=lambda: [0.0] * 12)
    binning_x: int = 0
    binning_y: int = 0
    roi: RegionOfInterest = field(default_factory=RegionOfInterest)
    ros_type: ClassVar[str] = "sensor_msgs/msg/CameraInfo"


@dataclass
class Transform:
    translation: Vector3 = field(default_factory=Vector3)
    rotation: Quaternion = field(default_factory=Quaternion)
    ros_type: ClassVar[str] = "geometry_msgs/msg/Transform"


@dataclass
class TransformStamped:
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    transform: Transform = field(default_factory=Transform)
    ros_type: ClassVar[str] = "geometry_msgs/msg/TransformStamped"


@dataclass
class TFMessage:
    transforms: list[TransformStamped] = field(default_factory=list)
    ros_type: ClassVar[str] = "tf2_msgs/msg/TFMessage"


@dataclass
class MapMetaData:
    map_load_time: Time = field(default_factory=Time)
    resolution: float = 0.05  # m/cell
    width: int = 0
    height: int = 0
    origin: Pose = field(default_factory=Pose)
    ros_type: ClassVar[str] = "nav_msgs/msg/MapMetaData"


@dataclass
class OccupancyGrid:
    header: Header = field(default_factory=Header)
    info: MapMetaData = field(default_factory=MapMetaData)
    data: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int8))  # row-major, -1 unknown, 0..100
    ros_type: ClassVar[str] = "nav_msgs/msg/OccupancyGrid"


@dataclass
class Path:
    header: Header = field(default_factory=Header)
    poses: list[PoseStamped] = field(default_factory=list)
    ros_type: ClassVar[str] = "nav_msgs/msg/Path"


# ---------------------------------------------------------------- helpers

def image_from_array(arr: np.ndarray, encoding: str, header: Header | None = None) -> Image:
    """Wrap an (H, W[, C]) array as an Image without copying when contiguous."""
    arr = np.ascontiguousarray(arr)
    h, w = arr.shape[:2]
    return Image(header=header or Header(), height=h, width=w, encoding=encoding,
                 step=int(arr.strides[0]), data=arr.reshape(-1).view(np.uint8))


_ENC = {"rgb8": (np.uint8, 3), "bgr8": (np.uint8, 3), "mono8": (np.uint8, 1),
        "32FC1": (np.float32, 1), "32SC1": (np.int32, 1), "16UC1": (np.uint16, 1)}


def image_to_array(img: Image) -> np.ndarray:
    """View an Image's data as an (H, W[, C]) array of the encoding's dtype."""
    if img.encoding not in _ENC:
        raise ValueError(f"unsupported image encoding {img.encoding!r}; known: {sorted(_ENC)}")
    dtype, ch = _ENC[img.encoding]
    buf = np.asarray(img.data, dtype=np.uint8).reshape(-1)
    arr = buf.view(dtype)
    expected = img.height * img.width * ch
    if arr.size != expected:
        raise ValueError(f"image data has {arr.size} elements, expected {expected}")
    return arr.reshape((img.height, img.width, ch) if ch > 1 else (img.height, img.width))


def json_msg(obj: Any) -> String:
    """A std_msgs/String holding compact JSON."""
    return String(data=json.dumps(obj, separators=(",", ":"), allow_nan=False))


def stamp(t: float, frame_id: str = "") -> Header:
    return Header(stamp=Time.from_sec(t), frame_id=frame_id)
