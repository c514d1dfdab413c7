"""Abstract bus interface shared by the in-process and ROS 2 backends."""
from __future__ import annotations

from abc import ABC, abstractmethod
from concurrent.futures import Future
from dataclasses import dataclass
from typing import Any, Callable


@dataclass(frozen=True)
class QoS:
    """Quality of service, the subset of ROS 2 QoS that nacbot uses."""
    depth: int = 10
    reliable: bool = True
    transient_local: bool = False  # latched: late subscribers get the last message


DEFAULT_QOS = QoS()
SENSOR_QOS = QoS(depth=5, reliable=False)
LATCHED_QOS = QoS(depth=1, reliable=True, transient_local=True)


class Subscription:
    """Handle returned by :meth:`Bus.subscribe`; ``close()`` unsubscribes."""

    def __init__(self, topic: str, callback: Callable[[Any], None], closer: Callable[["Subscription"], None]):
        self.topic = topic
        self.callback = callback
        self._closer = closer
        self.closed = False
        self.concurrent = False  # delivered on the publisher's thread (see Bus.subscribe)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self._closer(self)


class Timer:
    """A periodic callback on the bus clock; ``cancel()`` stops it."""

    def __init__(self, period: float, callback: Callable[[], None]):
        self.period = period
        self.callback = callback
        self.cancelled = False

    def cancel(self) -> None:
        self.cancelled = True


def serve(fut: Future, handler: Callable[[Any], Any], request: Any) -> None:
    """Run a service handler into ``fut``: its result, or its exception for the caller."""
    try:
        fut.set_result(handler(request))
    except BaseException as e:  # handler errors go to the caller
        fut.set_exception(e)


class Bus(ABC):
    """Topics (pub/sub), services (request/reply) and a clock.

    Actions are built on top of topics and services in :mod:`agent.core.bus.actions`.
    """

    @abstractmethod
    def now(self) -> float:
        """Current bus time in seconds (simulation time when a simulator drives it)."""

    @abstractmethod
    def publish(self, topic: str, msg: Any, qos: QoS = DEFAULT_QOS) -> None: ...

    @abstractmethod
    def subscribe(self, topic: str, msg_type: type, callback: Callable[[Any], None],
                  qos: QoS = DEFAULT_QOS, concurrent: bool = False) -> Subscription:
        """``concurrent``: the callback may run at once on the publisher's thread, beside the executor
        (ROS 2's separate callback group); only for tiny thread-safe handlers such as the base's e-stop."""

    @abstractmethod
    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer: ...

    @abstractmethod
    def create_service(self, name: str, handler: Callable[[Any], Any]) -> None: ...

    @abstractmethod
    def call_async(self, name: str, request: Any) -> Future: ...

    def call(self, name: str, request: Any, timeout: float = 10.0) -> Any:
        """Blocking service call; do not use from inside a bus callback."""
        return self.call_async(name, request).result(timeout=timeout)

    @abstractmethod
    def call_soon(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` on the bus thread as soon as possible (thread-safe)."""

    @abstractmethod
    def spin(self) -> None:
        """Run callbacks until :meth:`shutdown` (blocks the calling thread)."""

    @abstractmethod
    def start(self) -> None:
        """Spin in a background thread."""

    @abstractmethod
    def shutdown(self) -> None: ...

    def declare_type(self, topic: str, msg_type: type, qos: QoS = DEFAULT_QOS) -> None:
        """Tell the backend a topic's type before publishing (ROS needs it)."""

    def has_subscribers(self, topic: str) -> bool:
        """Does anyone listen to ``topic``? (Lets a node skip costly outputs nobody reads; True when unknown.)"""
        return True
