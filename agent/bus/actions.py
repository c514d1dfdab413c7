"""Moved to :mod:`agent.core.bus.actions` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core.bus import actions as _m

sys.modules[__name__] = _m
