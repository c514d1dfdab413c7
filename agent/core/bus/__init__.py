"""The message bus: topics, services and actions, behind one interface.

Backends are chosen by name through :func:`make_bus`; node code is written
against :class:`agent.core.node.Node` only and never sees which backend runs it.
"""
from agent.core.bus.base import Bus, Subscription, QoS, SENSOR_QOS, LATCHED_QOS, DEFAULT_QOS
from agent.core.bus.inproc import InProcBus
from agent.core.bus.actions import GoalStatus, GoalHandle, ClientGoalHandle

_BACKENDS = {"inproc": InProcBus}


def register_backend(name: str, cls: type) -> None:
    _BACKENDS[name] = cls


def make_bus(name: str = "inproc", **kwargs) -> Bus:
    """Build a bus backend by name; an unknown name lists the known ones."""
    if name == "ros2" and name not in _BACKENDS:
        try:
            from agent.core.bus import ros2  # noqa: F401  (registers itself)
        except ImportError as e:  # pragma: no cover - depends on optional extra
            raise RuntimeError(
                f"--bus ros2 needs rclpy ({e}); install it with: pip install 'nacbot[ros]'") from e
    if name not in _BACKENDS:
        raise ValueError(f"unknown bus backend {name!r}; known: {', '.join(sorted(_BACKENDS) + (['ros2'] if 'ros2' not in _BACKENDS else []))}")
    return _BACKENDS[name](**kwargs)


__all__ = ["Bus", "Subscription", "QoS", "SENSOR_QOS", "LATCHED_QOS", "DEFAULT_QOS", "InProcBus",
           "GoalStatus", "GoalHandle", "ClientGoalHandle", "make_bus", "register_backend"]
