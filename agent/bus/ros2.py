"""Moved to :mod:`agent.core.bus.ros2` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import ros2 as _m

sys.modules[__name__] = _m
