"""Record nacbot topics to MCAP with ROS 2 encoding (cdr + ros2msg schemas), on any bus backend.

The recorder is an ordinary Node: it subscribes to every known topic, serialises
each message to CDR (:mod:`agent.record.cdr`) and writes it with the ROS 2
definition embedded as the channel schema, so Foxglove, ``mcap`` and
``rosbags`` open the file with no ROS install. Log time is wall-clock ns.
"""
from __future__ import annotations

import logging
import threading
import time
from typing import Any

from mcap.writer import CompressionType, Writer

from agent.core.bus.base import DEFAULT_QOS
from agent.core.node import Node
from agent.core.payloads import PayloadError
from agent.core.topics import TOPICS
from agent.record.cdr import msgdef, serialize
from agent.record.config import RecordConfig
from agent.record.topics import KNOWN_TOPICS, message_class

log = logging.getLogger("nacbot.record")
_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}


class McapRecorder(Node):
    """Subscribes to all known topics and writes them to ``cfg.path`` until ``close()``."""

    def __init__(self, bus: Any, cfg: RecordConfig | None = None, namespace: str = ""):
        super().__init__("recorder", bus, namespace)
        self.cfg = cfg or RecordConfig()
        if self.cfg.compression not in _COMPRESSION:
            raise ValueError(f"unknown compression {self.cfg.compression!r}; known: {sorted(_COMPRESSION)}")
        self._lock = threading.Lock()
        self._file = open(self.cfg.path, "wb")
        self._writer = Writer(self._file, chunk_size=self.cfg.chunk_size,
                              compression=_COMPRESSION[self.cfg.compression])
        self._writer.start(profile="ros2", library="nacbot")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self.counts: dict[str, int] = {}
        self.errors: dict[str, int] = {}
        self.payload_errors: dict[str, int] = {}  # topic -> JSON payloads that broke the topic's model
        self._seq = 0
        self._closed = False
        topics = dict(KNOWN_TOPICS)
        for topic, ros_type in self.cfg.extra_topics.items():
            topics[topic] = (message_class(ros_type), DEFAULT_QOS)
        for topic, (cls, qos) in topics.items():
            if topic in self.cfg.exclude:
                continue
            name = self.resolve(topic)
            row = TOPICS.get(topic)
            model = row.payload if row is not None and self.cfg.check_payloads and not row.plain_text else None
            self.create_subscription(cls, topic, lambda m, name=name, model=model: self._write(name, m, model), qos)

    def _channel(self, topic: str, ros_type: str) -> int:
        if topic not in self._channels:
            if ros_type not in self._schemas:
                self._schemas[ros_type] = self._writer.register_schema(
                    name=ros_type, encoding="ros2msg", data=msgdef(ros_type).encode())
            self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding="cdr", schema_id=self._schemas[ros_type])
        return self._channels[topic]

    def _write(self, topic: str, msg: Any, model: Any = None) -> None:
        if model is not None:
            try:
                model.decode(msg.data)
            except PayloadError as e:  # recorded all the same: the file shows what was on the wire
                if topic not in self.payload_errors:
                    log.warning("%s: %s", topic, e)
                self.payload_errors[topic] = self.payload_errors.get(topic, 0) + 1
        try:
            data = serialize(msg)
        except Exception as e:  # one bad message must not stop the recording
            self.errors[topic] = self.errors.get(topic, 0) + 1
            log.warning("cannot serialise %s on %s: %s", type(msg).__name__, topic, e)
            return
        now = time.time_ns()
        with self._lock:
            if self._closed:
                return
            ch = self._channel(topic, msg.ros_type)
            header = getattr(msg, "header", None)
            pub_t = header.stamp.sec * 1_000_000_000 + header.stamp.nanosec if header is not None else now
            self._writer.add_message(channel_id=ch, log_time=now, publish_time=pub_t or now,
                                     data=data, sequence=self._seq)
            self._seq += 1
            self.counts[topic] = self.counts.get(topic, 0) + 1

    def close(self) -> dict[str, int]:
        """Stop recording and finish the file; returns messages written per topic."""
        self.destroy()
        with self._lock:
            if not self._closed:
                self._closed = True
                self._writer.finish()
                self._file.close()
        log.info("recorded %d messages on %d topics to %s", sum(self.counts.values()), len(self.counts), self.cfg.path)
        return dict(self.counts)
