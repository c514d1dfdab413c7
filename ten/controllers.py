"""Controller registry: local planners chosen by name (``TenConfig.controller``)."""
from __future__ import annotations

from typing import Callable

from ten.config import TenConfig


def _teb(cfg: TenConfig):
    from ten.teb import TebPlanner
    return TebPlanner(cfg)


def _pure_pursuit(cfg: TenConfig):
    from ten.pure_pursuit import PurePursuit
    return PurePursuit(cfg)


CONTROLLERS: dict[str, Callable[[TenConfig], object]] = {"teb": _teb, "pure_pursuit": _pure_pursuit}


def make_controller(name: str, cfg: TenConfig):
    """Build a controller by name; an unknown name lists the known ones."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; known: {', '.join(sorted(CONTROLLERS))}")
    return CONTROLLERS[name](cfg)
