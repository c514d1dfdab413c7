"""Moved to :mod:`agent.core.bus.base` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import base as _m

sys.modules[__name__] = _m
