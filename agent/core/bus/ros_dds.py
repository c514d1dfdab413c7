"""Bridge to DDS for message types rclpy cannot load here (tf2_msgs on the PyPI repackaging).

The ROS 2 PyPI wheels ship no tf2_msgs, yet ``/tf`` must reach ROS tools. With
``cyclonedds`` installed this module writes and reads such topics as plain DDS
with ROS naming (``rt/<topic>``, ``pkg::msg::dds_::Name_``) and XCDR1, which any
ROS 2 RMW reads like its own. Our own writes are not echoed back (IgnoreLocal).
"""

import logging
import os
from dataclasses import dataclass
from typing import Any, Callable

import cyclonedds.idl.types as t
from cyclonedds.core import Listener, Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from agent.core import msgs
from agent.core.bus.base import QoS

log = logging.getLogger("nacbot.bus.dds")

LOOPBACK_CONFIG = ('<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface address="127.0.0.1"/>'
                   '</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>'
                   '<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>'
                   '<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>')


@dataclass
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_
    frame_id: str


@dataclass
class Vector3_(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Quaternion_(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: t.float64
    y: t.float64
    z: t.float64
    w: t.float64


@dataclass
class Transform_(IdlStruct, typename="geometry_msgs::msg::dds_::Transform_"):
    translation: Vector3_
    rotation: Quaternion_


@dataclass
class TransformStamped_(IdlStruct, typename="geometry_msgs::msg::dds_::TransformStamped_"):
    header: Header_
    child_frame_id: str
    transform: Transform_


@dataclass
class TFMessage_(IdlStruct, typename="tf2_msgs::msg::dds_::TFMessage_"):
    transforms: t.sequence[TransformStamped_]


def _ts_to_idl(ts: msgs.TransformStamped) -> TransformStamped_:
    h, tr, r = ts.header, ts.transform.translation, ts.transform.rotation
    return TransformStamped_(Header_(Time_(int(h.stamp.sec), int(h.stamp.nanosec)), h.frame_id), ts.child_frame_id,
                             Transform_(Vector3_(float(tr.x), float(tr.y), float(tr.z)),
                                        Quaternion_(float(r.x), float(r.y), float(r.z), float(r.w))))


def _ts_from_idl(ts: TransformStamped_) -> msgs.TransformStamped:
    h, tr, r = ts.header, ts.transform.translation, ts.transform.rotation
    return msgs.TransformStamped(msgs.Header(msgs.Time(h.stamp.sec, h.stamp.nanosec), h.frame_id), ts.child_frame_id,
                                 msgs.Transform(msgs.Vector3(tr.x, tr.y, tr.z), msgs.Quaternion(r.x, r.y, r.z, r.w)))


# ros_type -> (IDL class, ours -> IDL, IDL -> ours)
CODECS: dict[str, tuple[type, Callable[[Any], Any], Callable[[Any], Any]]] = {
    "tf2_msgs/msg/TFMessage": (TFMessage_, lambda m: TFMessage_([_ts_to_idl(x) for x in m.transforms]),
                               lambda d: msgs.TFMessage([_ts_from_idl(x) for x in d.transforms])),
}


def dds_topic_name(full: str) -> str:
    """ROS topic /a/b -> DDS topic rt/a/b."""
    return "rt" + full


class DdsBridge:
    """One cyclonedds participant carrying the topics rclpy cannot."""

    def __init__(self, domain_id: int | None = None):
        if "CYCLONEDDS_URI" not in os.environ and (
                os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "").upper() == "LOCALHOST"
                or os.environ.get("ROS_LOCALHOST_ONLY") == "1"):
            os.environ["CYCLONEDDS_URI"] = LOOPBACK_CONFIG
        dom = domain_id if domain_id is not None else int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)
        self.dp = DomainParticipant(dom)
        self._topics: dict[str, Any] = {}
        self._writers: dict[str, Any] = {}
        self._readers: list[Any] = []

    def _codec(self, msg_type: type) -> tuple[type, Callable, Callable]:
        if msg_type.ros_type not in CODECS:
            raise ImportError(f"no rclpy class and no DDS codec for {msg_type.ros_type}; "
                              f"install its ROS package (known DDS codecs: {sorted(CODECS)})")
        return CODECS[msg_type.ros_type]

    def _topic(self, full: str, idl: type) -> Any:
        if full not in self._topics:
            self._topics[full] = Topic(self.dp, dds_topic_name(full), idl)
        return self._topics[full]

    @staticmethod
    def _qos(qos: QoS, reader: bool) -> Qos:
        pol = [Policy.Reliability.Reliable(max_blocking_time=100_000_000) if qos.reliable else Policy.Reliability.BestEffort,
               Policy.Durability.TransientLocal if qos.transient_local else Policy.Durability.Volatile,
               Policy.History.KeepLast(max(1, qos.depth)),
               Policy.DataRepresentation(use_cdrv0_representation=True)]
        if reader:
            pol.append(Policy.IgnoreLocal.Participant)
        return Qos(*pol)

    def add_writer(self, full: str, msg_type: type, qos: QoS) -> None:
        idl, _, _ = self._codec(msg_type)
        if full not in self._writers:
            self._writers[full] = (DataWriter(self.dp, self._topic(full, idl), qos=self._qos(qos, False)), msg_type)

    def write(self, full: str, msg: Any) -> None:
        if full not in self._writers:
            self.add_writer(full, type(msg), QoS())
        w, msg_type = self._writers[full]
        w.write(self._codec(msg_type)[1](msg))

    def add_reader(self, full: str, msg_type: type, deliver: Callable[[Any], None]) -> None:
        idl, _, decode = self._codec(msg_type)

        class _L(Listener):
            def on_data_available(self, reader: DataReader) -> None:
                for s in reader.take(64):
                    if not isinstance(s, idl):
                        continue  # disposal / liveliness notices
                    try:
                        deliver(decode(s))
                    except Exception:
                        log.exception("bad DDS sample on %s", full)

        # a best-effort reader matches reliable and best-effort writers alike
        self._readers.append(DataReader(self.dp, self._topic(full, idl), qos=self._qos(QoS(reliable=False), True),
                                        listener=_L()))

    def close(self) -> None:
        self._readers.clear()
        self._writers.clear()
        self._topics.clear()
        self.dp = None
