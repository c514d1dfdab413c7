"""Moved to :mod:`agent.core.embedder` (issue O: one embedder per process); this name is an alias of it."""
import sys

from agent.core import embedder as _e

sys.modules[__name__] = _e
