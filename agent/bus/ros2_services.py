"""Moved to :mod:`agent.core.bus.ros2_services` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import ros2_services as _m

sys.modules[__name__] = _m
