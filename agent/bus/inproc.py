"""Moved to :mod:`agent.core.bus.inproc` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import inproc as _m

sys.modules[__name__] = _m
