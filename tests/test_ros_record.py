"""MCAP recording with ROS 2 cdr encoding, read back by independent readers (mcap + mcap_ros2, rosbags)."""
from __future__ import annotations

import time

import numpy as np
import pytest

from tests.ros_clients import rosenv

try:
    import mcap  # noqa: F401
    import rosbags  # noqa: F401
    REASON = None
except ImportError as e:
    REASON = f"optional ros extra not installed ({e}); pip install 'nacbot[ros]'"
pytestmark = pytest.mark.skipif(REASON is not None, reason=REASON or "")


def _publish_sample(node, bus, n: int = 3) -> None:
    from agent.core.bus.base import DEFAULT_QOS, LATCHED_QOS, SENSOR_QOS
    from agent.core.msgs import (Image, LaserScan, OccupancyGrid, Odometry, Path, PoseStamped, String, TFMessage,
                            TransformStamped, Twist, image_from_array, stamp)
    pubs = {t: node.create_publisher(c, t, q) for t, c, q in [
        ("/nac/user_text", String, DEFAULT_QOS), ("/odom", Odometry, DEFAULT_QOS), ("/tf", TFMessage, DEFAULT_QOS),
        ("/scan", LaserScan, SENSOR_QOS), ("/camera/color/image_raw", Image, SENSOR_QOS),
        ("/map", OccupancyGrid, LATCHED_QOS), ("/plan", Path, DEFAULT_QOS), ("/cmd_vel", Twist, DEFAULT_QOS)]}
    rgb = np.full((4, 6, 3), 200, np.uint8)
    for i in range(n):
        h = stamp(bus.now(), "odom")
        o = Odometry(header=h, child_frame_id="base_link")
        o.pose.pose.position.x = float(i)
        pubs["/odom"].publish(o)
        pubs["/nac/user_text"].publish(String(f"hello {i}"))
        pubs["/tf"].publish(TFMessage([TransformStamped(header=stamp(bus.now(), "odom"), child_frame_id="base_link")]))
        pubs["/scan"].publish(LaserScan(header=stamp(bus.now(), "laser_link"), range_max=3.5,
                                        ranges=np.array([1.0, np.inf, 2.5], np.float32)))
        pubs["/camera/color/image_raw"].publish(image_from_array(rgb, "rgb8", stamp(bus.now(), "camera_link")))
        pubs["/plan"].publish(Path(header=stamp(bus.now(), "map"), poses=[PoseStamped(), PoseStamped()]))
        pubs["/cmd_vel"].publish(Twist())
    g = OccupancyGrid(header=stamp(bus.now(), "map"), data=np.array([-1, 0, 100, 0], np.int8))
    g.info.width = g.info.height = 2
    pubs["/map"].publish(g)


def _check_file(path: str, n: int) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        chans = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        counts = {summary.channels[k].topic: v for k, v in summary.statistics.channel_message_counts.items()}
        decoded = {}
        for schema, channel, message, ros_msg in reader.iter_decoded_messages():
            assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
            decoded.setdefault(channel.topic, []).append(ros_msg)
    assert chans["/odom"] == "nav_msgs/msg/Odometry" and chans["/tf"] == "tf2_msgs/msg/TFMessage"
    assert chans["/camera/color/image_raw"] == "sensor_msgs/msg/Image" and chans["/map"] == "nav_msgs/msg/OccupancyGrid"
    for topic in ["/odom", "/nac/user_text", "/tf", "/scan", "/camera/color/image_raw", "/plan", "/cmd_vel"]:
        assert counts[topic] == n, (topic, counts)
    assert counts["/map"] == 1
    assert [m.pose.pose.position.x for m in decoded["/odom"]] == [float(i) for i in range(n)]
    assert decoded["/nac/user_text"][0].data == "hello 0"
    img = decoded["/camera/color/image_raw"][0]
    assert (img.height, img.width, img.encoding, len(img.data)) == (4, 6, "rgb8", 72)
    assert decoded["/scan"][0].ranges[1] == float("inf")
    assert list(decoded["/map"][0].data) == [-1, 0, 100, 0]
    # a second, independent reader: rosbags' CDR deserialiser with its own Jazzy definitions
    from mcap.reader import make_reader as mk
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    with open(path, "rb") as f:
        for schema, channel, message in mk(f).iter_messages(topics=["/tf"]):
            tf = ts.deserialize_cdr(message.data, schema.name)
            assert tf.transforms[0].child_frame_id == "base_link"


def test_record_inproc_bus_to_mcap(tmp_path):
    from agent.core.bus import make_bus
    from agent.core.node import Node
    from agent.record import McapRecorder, RecordConfig
    bus = make_bus("inproc", realtime_factor=None)
    path = str(tmp_path / "inproc.mcap")
    rec = McapRecorder(bus, RecordConfig(path=path))
    _publish_sample(Node("sample", bus), bus)
    bus.spin_until(lambda: rec.counts.get("/map", 0) >= 1 and rec.counts.get("/cmd_vel", 0) >= 3, wall_timeout=10)
    counts = rec.close()
    assert counts["/odom"] == 3
    _check_file(path, 3)


@pytest.mark.skipif(rosenv.have_ros() is not None, reason=rosenv.have_ros() or "")
def test_record_ros2_bus_to_mcap(tmp_path):
    rosenv.apply()
    from agent.core.bus import make_bus
    from agent.core.node import Node
    from agent.record import McapRecorder, RecordConfig
    a, b = make_bus("ros2"), make_bus("ros2")
    try:
        path = str(tmp_path / "ros2.mcap")
        rec = McapRecorder(b, RecordConfig(path=path))
        a.start(), b.start()
        time.sleep(1.5)  # discovery
        _publish_sample(Node("sample", a), a)
        end = time.monotonic() + 10
        while time.monotonic() < end and (rec.counts.get("/cmd_vel", 0) < 3 or "/map" not in rec.counts):
            time.sleep(0.1)
        time.sleep(0.3)
        rec.close()
    finally:
        a.shutdown(), b.shutdown()
    _check_file(path, 3)


def test_unknown_compression_is_a_clear_error(tmp_path):
    from agent.core.bus import make_bus
    from agent.record import McapRecorder, RecordConfig
    with pytest.raises(ValueError, match="known: \\['lz4', 'none', 'zstd'\\]"):
        McapRecorder(make_bus("inproc"), RecordConfig(path=str(tmp_path / "x.mcap"), compression="gzip"))
