"""MCAP recording of nacbot topics (ROS 2 cdr encoding), for either bus backend."""
from agent.record.config import RecordConfig
from agent.record.recorder import McapRecorder

__all__ = ["McapRecorder", "RecordConfig"]
