"""Moved to :mod:`agent.core.node` (issue O); this name is an alias of it for old imports."""
import sys

from agent.core import node as _m

sys.modules[__name__] = _m
