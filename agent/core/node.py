"""Node base class: the only way nacbot components touch the bus."""
from __future__ import annotations

import logging
from concurrent.futures import Future
from typing import Any, Callable

from agent.core.bus.actions import ActionClient, ActionServer, GoalHandle
from agent.core.bus.base import DEFAULT_QOS, Bus, QoS, Subscription, Timer


class Publisher:
    """Publishes one topic with fixed QoS."""

    def __init__(self, bus: Bus, topic: str, msg_type: type, qos: QoS):
        self.bus, self.topic, self.msg_type, self.qos = bus, topic, msg_type, qos
        bus.declare_type(topic, msg_type, qos)

    def publish(self, msg: Any) -> None:
        self.bus.publish(self.topic, msg, self.qos)

    def has_subscribers(self) -> bool:
        """Someone listens (always True where the bus cannot tell)."""
        return self.bus.has_subscribers(self.topic)


class Node:
    """A named component with publishers, subscriptions, timers, services and actions.

    Subclasses create their interfaces in ``__init__`` and do work in callbacks.
    ``destroy()`` releases everything; the launcher calls it on shutdown.
    """

    def __init__(self, name: str, bus: Bus, namespace: str = ""):
        self.name = name
        self.bus = bus
        self.namespace = namespace.strip("/")
        self.log = logging.getLogger(f"nacbot.{name}")
        self._subs: list[Subscription] = []
        self._timers: list[Timer] = []

    def resolve(self, topic: str) -> str:
        """Apply the node's namespace to a relative or absolute topic name."""
        if not self.namespace or topic.startswith("~"):
            return topic
        return f"/{self.namespace}/{topic.lstrip('/')}"

    def now(self) -> float:
        return self.bus.now()

    def create_publisher(self, msg_type: type, topic: str, qos: QoS = DEFAULT_QOS) -> Publisher:
        return Publisher(self.bus, self.resolve(topic), msg_type, qos)

    def create_subscription(self, msg_type: type, topic: str, callback: Callable[[Any], None],
                            qos: QoS = DEFAULT_QOS, concurrent: bool = False) -> Subscription:
        """``concurrent=True`` only for a tiny thread-safe handler that must never queue (the base e-stop)."""
        if concurrent:
            sub = self.bus.subscribe(self.resolve(topic), msg_type, callback, qos, concurrent=True)
        else:
            sub = self.bus.subscribe(self.resolve(topic), msg_type, callback, qos)
        self._subs.append(sub)
        return sub

    def create_topic_publisher(self, topic: str) -> Publisher:
        """A publisher with the message type and QoS of ``topic``'s row in the topic table."""
        from agent.core.topics import topic as row_of
        row = row_of(topic)
        return self.create_publisher(row.msg, topic, row.qos)

    def create_topic_subscription(self, topic: str, callback: Callable[[Any], None], qos: QoS | None = None,
                                  concurrent: bool = False) -> Subscription:
        """A subscription with ``topic``'s message type from the topic table and its QoS unless ``qos``
        asks for other (e.g. a subscriber that wants no latched message)."""
        from agent.core.topics import topic as row_of
        row = row_of(topic)
        return self.create_subscription(row.msg, topic, callback, row.qos if qos is None else qos, concurrent)

    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        t = self.bus.create_timer(period, callback)
        self._timers.append(t)
        return t

    def create_service(self, name: str, handler: Callable[[Any], Any]) -> None:
        self.bus.create_service(self.resolve(name), handler)

    def call_async(self, name: str, request: Any) -> Future:
        return self.bus.call_async(self.resolve(name), request)

    def create_action_server(self, name: str, on_goal: Callable[[GoalHandle], str | None],
                             on_cancel: Callable[[GoalHandle], None]) -> ActionServer:
        return ActionServer(self, name, on_goal, on_cancel)

    def create_action_client(self, name: str) -> ActionClient:
        return ActionClient(self, name)

    def destroy(self) -> None:
        for s in self._subs:
            s.close()
        for t in self._timers:
            t.cancel()
        self._subs.clear()
        self._timers.clear()
