"""One SAPIEN World per process for tests (the first render of a world costs seconds)."""
from __future__ import annotations

from functools import lru_cache

from sim.config import SimConfig
from sim.world import World


@lru_cache(maxsize=2)
def shared_world(scene: str = "demo") -> World:
    """A cached default-config World; callers reset its pose with ``set_pose`` before use."""
    w = World(scene, SimConfig())
    w.render()  # pay the shader compile once
    return w
