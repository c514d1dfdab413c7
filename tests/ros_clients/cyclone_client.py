"""Independent DDS client (cyclonedds only, no rclpy, no nacbot code): ROS naming and layouts by hand.

Publishes std_msgs/String on /nac/user_text (DDS topic rt/nac/user_text) and reads nav_msgs/Odometry
from /odom. Prints one JSON line: {"odom_count", "child_frame_id", "frame_id", "x", "y", "published"}.
"""
import argparse
import json
import time
from dataclasses import dataclass

import cyclonedds.idl.types as types
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic


@dataclass
class String_(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    data: str


@dataclass
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: types.int32
    nanosec: types.uint32


@dataclass
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_
    frame_id: str


@dataclass
class Point_(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Quaternion_(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: types.float64
    y: types.float64
    z: types.float64
    w: types.float64


@dataclass
class Vector3_(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Pose_(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point_
    orientation: Quaternion_


@dataclass
class PoseWithCovariance_(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose_
    covariance: types.array[types.float64, 36]


@dataclass
class Twist_(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3_
    angular: Vector3_


@dataclass
class TwistWithCovariance_(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist_
    covariance: types.array[types.float64, 36]


@dataclass
class Odometry_(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header_
    child_frame_id: str
    pose: PoseWithCovariance_
    twist: TwistWithCovariance_


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--ns", default="")
    p.add_argument("--text", default="go to the red box")
    p.add_argument("--timeout", type=float, default=60.0)
    p.add_argument("--count", type=int, default=5, help="odometry messages to read")
    a = p.parse_args()
    pre = f"/{a.ns}" if a.ns else ""
    dp = DomainParticipant(a.domain)
    xcdr1 = Policy.DataRepresentation(use_cdrv0_representation=True)
    writer = DataWriter(dp, Topic(dp, f"rt{pre}/nac/user_text", String_),
                        qos=Qos(Policy.Reliability.Reliable(max_blocking_time=100_000_000), Policy.History.KeepLast(10), xcdr1))
    reader = DataReader(dp, Topic(dp, f"rt{pre}/odom", Odometry_), qos=Qos(Policy.Reliability.BestEffort, xcdr1))
    out = {"odom_count": 0, "published": False}
    end = time.monotonic() + a.timeout
    while time.monotonic() < end and not (out["published"] and out["odom_count"] >= a.count):
        for s in reader.take(20):
            if isinstance(s, Odometry_):
                out.update(odom_count=out["odom_count"] + 1, child_frame_id=s.child_frame_id,
                           frame_id=s.header.frame_id, x=s.pose.pose.position.x, y=s.pose.pose.position.y)
        if not out["published"] and out["odom_count"] > 0:
            time.sleep(0.5)  # readers of the graph discovered us by now
            writer.write(String_(data=a.text))
            out["published"] = True
        time.sleep(0.02)
    print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
