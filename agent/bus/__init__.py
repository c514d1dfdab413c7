"""Moved to :mod:`agent.core.bus` (issue O); kept so old imports work. Import ``agent.core.bus``."""
from agent.core.bus import *  # noqa: F401,F403
from agent.core.bus import __all__, _BACKENDS  # noqa: F401
