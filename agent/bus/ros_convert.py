"""Moved to :mod:`agent.core.bus.ros_convert` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import ros_convert as _m

sys.modules[__name__] = _m
