"""Every topic the recorder records: the rows of the one topic table (:mod:`agent.core.topics`)."""
from __future__ import annotations

from agent.core import msgs
from agent.core.bus.base import QoS
from agent.core.topics import TOPICS

KNOWN_TOPICS: dict[str, tuple[type, QoS]] = {t.name: (t.msg, t.qos) for t in TOPICS.values()}


def message_class(ros_type: str) -> type:
    """Our dataclass for a ROS type name; unknown names list the known ones."""
    by_type = {c.ros_type: c for c in vars(msgs).values() if isinstance(c, type) and hasattr(c, "ros_type")}
    if ros_type not in by_type:
        raise ValueError(f"no nacbot message class for {ros_type!r}; known: {sorted(by_type)}")
    return by_type[ros_type]
