"""ROS 2 bus backend: every nacbot Node becomes an rclpy node on a real DDS graph.

Topics use the standard message types of DESIGN §2 (converted by field name in
:mod:`agent.core.bus.ros_convert`), QoS as ROS drivers set it. One
``SingleThreadedExecutor`` thread runs every callback, one at a time, as on the
in-process bus. Services between nacbot nodes are JSON over two std_msgs/String
topics (``NAME/_request``, ``NAME/_response``) so no custom .srv package is
needed; a call to a service of the same process skips DDS. Timers run on the
ROS clock (wall time: ``nacbot run --bus ros2`` is realtime); ``now()`` is that
clock in seconds. Types whose Python package is missing (tf2_msgs on the PyPI
repackaging) are delivered in-process and bridged to DDS by
:mod:`agent.core.bus.ros_dds` when cyclonedds is there.

Inbound rate limits and error replies for refused messages: :mod:`agent.core.bus.ros_inbound`.
"""
from __future__ import annotations

import logging
import re
import sys
import threading
import time
import uuid
from collections import defaultdict, deque
from concurrent.futures import Future
from typing import Any, Callable

import rclpy  # ImportError here makes make_bus say what to install
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

from agent.core.bus import register_backend
from agent.core.bus.base import DEFAULT_QOS, Bus, QoS, Subscription, Timer
from agent.core.bus.ros2_services import JsonServices, qos_profile
from agent.core.bus.ros_convert import BadMessage, InputLimits, from_ros, has_ros_class, ros_class, to_ros
from agent.core.bus.ros_inbound import InboundGuard, Ros2Config, arrival, message_key
from agent.core.msgs import String

log = logging.getLogger("nacbot.bus.ros2")

# Publishers of these topics are best-effort / latched in nacbot (DESIGN §2); a subscriber
# asking for more would not match them on DDS, so subscriptions are adapted to them.
from agent.core.topics import LATCHED_TOPICS, SENSOR_TOPICS  # noqa: E402  (the one topic table)


def _node_name(name: str) -> str:
    n = re.sub(r"[^A-Za-z0-9_]", "_", name) or "node"
    return n if not n[0].isdigit() else f"n_{n}"


class _TimerHandle(Timer):
    def __init__(self, period: float, callback: Callable[[], None]):
        super().__init__(period, callback)
        self.ros_timer: Any = None

    def cancel(self) -> None:
        super().cancel()
        if self.ros_timer is not None:
            self.ros_timer.cancel()


class Ros2Bus(JsonServices, Bus):
    """The rclpy backend; construct through ``make_bus("ros2", namespace=...)``."""

    def __init__(self, namespace: str = "", config: Ros2Config | None = None, **overrides: Any):
        self.cfg = config or Ros2Config()
        for k, v in overrides.items():
            if not hasattr(self.cfg, k):
                raise TypeError(f"unknown Ros2Bus option {k!r}; known: {sorted(vars(self.cfg))}")
            setattr(self.cfg, k, v)
        if namespace:
            self.cfg.namespace = namespace
        self.namespace = self.cfg.namespace.strip("/")
        self.uid = uuid.uuid4().hex[:12]
        self.context = rclpy.context.Context()
        kw = {"domain_id": self.cfg.domain_id} if self.cfg.domain_id is not None else {}
        rclpy.init(context=self.context, **kw)
        self.executor = SingleThreadedExecutor(context=self.context)
        self._nodes: dict[str, Any] = {}
        self.node = self._ros_node(self.cfg.node_name)
        self._lock = threading.RLock()
        self._soon: deque[Callable[[], None]] = deque()
        self._guard = self.node.create_guard_condition(self._drain_soon)
        self._pubs: dict[str, tuple[Any, type, QoS]] = {}
        self._declared: dict[str, QoS] = {}
        self._local_subs: dict[str, list[Subscription]] = defaultdict(list)  # types without rclpy classes
        self._latched_local: dict[str, Any] = {}
        self._services: dict[str, Callable[[Any], Any]] = {}
        self._pending: dict[str, tuple[Future, str, float, str]] = {}  # id -> (future, name, deadline, payload)
        self._resp_subs: set[str] = set()
        self.inbound = InboundGuard(self.cfg, lambda topic, text: self.publish(topic, String(text)))
        self.rejected = self.inbound.rejected  # topic -> inbound messages dropped (tests, logs)
        self.errors: list[tuple[str, BaseException]] = []
        self._dds = None
        self._thread: threading.Thread | None = None
        self._running = False
        self.node.create_timer(0.05, self._retry_calls)

    # -------------------------------------------------------------- names
    def full_name(self, topic: str) -> str:
        """The DDS-graph name of a nacbot topic: the bus namespace applied once."""
        t = "/" + topic.lstrip("/")
        if self.namespace and not t.startswith(f"/{self.namespace}/"):
            t = f"/{self.namespace}{t}"
        return t

    def _base_name(self, full: str) -> str:
        p = f"/{self.namespace}/" if self.namespace else None
        return "/" + full[len(p):] if p and full.startswith(p) else full

    def _ros_node(self, name: str) -> Any:
        name = _node_name(name)
        if name not in self._nodes:
            ns = f"/{self.namespace}" if self.namespace else ""
            node = rclpy.create_node(name, namespace=ns, context=self.context,
                                     start_parameter_services=False, enable_rosout=False)
            self._nodes[name] = node
            self.executor.add_node(node)
        return self._nodes[name]

    def _owner(self) -> Any:
        """The rclpy node of the nacbot Node that is creating an interface (found on the stack)."""
        f = sys._getframe(2)
        for _ in range(6):
            if f is None:
                break
            me = f.f_locals.get("self")
            if me is not None and getattr(me, "bus", None) is self and isinstance(getattr(me, "name", None), str) \
                    and hasattr(me, "create_subscription"):
                return self._ros_node(me.name)
            f = f.f_back
        return self.node

    # -------------------------------------------------------------- clock
    def now(self) -> float:
        return self.node.get_clock().now().nanoseconds * 1e-9

    # -------------------------------------------------------------- topics
    def declare_type(self, topic: str, msg_type: type, qos: QoS = DEFAULT_QOS) -> None:
        full = self.full_name(topic)
        with self._lock:
            self._declared[full] = qos
            if full not in self._pubs:
                self._make_pub(full, msg_type, qos, self._owner())

    def _make_pub(self, full: str, msg_type: type, qos: QoS, owner: Any) -> None:
        if self._base_name(full) in self.cfg.reply_topics.values():
            # every reply of a burst (answers and refusals) must reach a reader that is behind
            qos = QoS(depth=max(qos.depth, self.cfg.limited_depth), reliable=qos.reliable,
                      transient_local=qos.transient_local)
        if has_ros_class(msg_type.ros_type):
            pub = owner.create_publisher(ros_class(msg_type.ros_type), full, qos_profile(qos))
        else:
            pub = None
            self._bridge().add_writer(full, msg_type, qos)
        self._pubs[full] = (pub, msg_type, qos)

    def publish(self, topic: str, msg: Any, qos: QoS = DEFAULT_QOS) -> None:
        full = self.full_name(topic)
        with self._lock:
            self.inbound.note_own(full, msg)  # ours: exempt from the limit when it comes back
            if full not in self._pubs:
                self._make_pub(full, type(msg), qos, self.node)
            pub, _, pqos = self._pubs[full]
            if pub is None:  # no rclpy class: deliver here, bridge to DDS
                if pqos.transient_local:
                    self._latched_local[full] = msg
                for s in list(self._local_subs.get(full, ())):
                    self.call_soon(lambda s=s: (not s.closed) and s.callback(msg))
                self._bridge().write(full, msg)
                return
        pub.publish(to_ros(msg))

    def _sub_qos(self, full: str, qos: QoS) -> QoS:
        base = self._base_name(full)
        decl = self._declared.get(full)
        reliable = qos.reliable and not (base in SENSOR_TOPICS or (decl is not None and not decl.reliable))
        latched = qos.transient_local and (base in LATCHED_TOPICS or (decl is not None and decl.transient_local))
        depth = max(qos.depth, self.cfg.limited_depth) if base in self.cfg.max_inbound_hz else qos.depth
        return QoS(depth=depth, reliable=reliable, transient_local=latched)

    def subscribe(self, topic: str, msg_type: type, callback: Callable[[Any], None],
                  qos: QoS = DEFAULT_QOS, concurrent: bool = False) -> Subscription:
        # concurrent: DDS delivers /estop to its own reader; the executor runs it in turn (issue K note)
        full = self.full_name(topic)
        base = self._base_name(full)
        limits = self.cfg.limits
        if base in self.cfg.max_string_len:
            limits = InputLimits(max_string_len=self.cfg.max_string_len[base], finite_scalars=limits.finite_scalars)
        if not has_ros_class(msg_type.ros_type):
            return self._subscribe_local(full, msg_type, callback)

        def admit(ros_msg: Any, info: Any) -> Any:
            """The message for node code, or None when it was dropped (and answered)."""
            key = message_key(ros_msg, info)
            if not self.inbound.verdict(full, base, ros_msg, key, arrival(info)):
                return None
            try:
                return from_ros(ros_msg, msg_type, limits)
            except BadMessage as e:
                if self.inbound.first_refusal(key):  # every subscription of the process sees it: count, reply once
                    self.inbound.reject(base, str(e))
                    self.inbound.refused(base, ros_msg, f"Sorry, I can't use that: {e}.")
                return None

        def on_msg(ros_msg: Any, info: Any) -> None:  # two parameters: rclpy passes the MessageInfo
            box: list[Any] = []
            self._run(lambda: box.append(admit(ros_msg, info)), f"{full} inbound checks")  # never kills the executor
            if box and box[0] is not None:
                self._run(lambda: callback(box[0]), f"{full} callback")

        owner = self._owner()
        if base in self.cfg.max_inbound_hz and self.cfg.exempt_own:
            self.inbound.watch_own(full)
        with self._lock:
            rsub = owner.create_subscription(ros_class(msg_type.ros_type), full, on_msg,
                                             qos_profile(self._sub_qos(full, qos)))

        def close(_: Subscription) -> None:
            try:
                owner.destroy_subscription(rsub)
            except Exception:  # already gone at shutdown
                pass
        return Subscription(full, callback, close)

    def _subscribe_local(self, full: str, msg_type: type, callback: Callable[[Any], None]) -> Subscription:
        sub = Subscription(full, callback, lambda s: self._local_subs[full].remove(s)
                           if s in self._local_subs[full] else None)
        with self._lock:
            self._local_subs[full].append(sub)
            if full in self._latched_local:
                m = self._latched_local[full]
                self.call_soon(lambda: (not sub.closed) and sub.callback(m))
        self._bridge().add_reader(full, msg_type, lambda m: [self.call_soon(lambda s=s: (not s.closed) and s.callback(m))
                                                              for s in list(self._local_subs[full])])
        return sub

    def _bridge(self) -> Any:
        if self._dds is None:
            from agent.core.bus.ros_dds import DdsBridge
            self._dds = DdsBridge(self.cfg.domain_id)
        return self._dds

    def _reject(self, base: str, reason: str) -> None:
        """Count and log a dropped inbound message (the services' malformed envelopes too)."""
        self.inbound.reject(base, reason)

    def _run(self, fn: Callable[[], None], what: str) -> None:
        try:
            fn()
        except Exception as e:  # a failing callback never stops the bus
            log.exception("callback failed in %s", what)
            self.errors.append((what, e))

    # -------------------------------------------------------------- timers, call_soon
    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        if not period > 0:
            raise ValueError(f"timer period must be > 0 s, got {period}")
        t = _TimerHandle(period, callback)
        owner = self._owner()

        def fire() -> None:
            if not t.cancelled:
                self._run(callback, getattr(callback, "__qualname__", "timer"))
        with self._lock:
            t.ros_timer = owner.create_timer(period, fire)
        return t

    def call_soon(self, fn: Callable[[], None]) -> None:
        self._soon.append(fn)
        self._guard.trigger()

    def _drain_soon(self) -> None:
        while self._soon:
            fn = self._soon.popleft()
            self._run(fn, getattr(fn, "__qualname__", "call_soon"))

    # -------------------------------------------------------------- executor
    def spin(self) -> None:
        self._running = True
        try:
            while self._running and self.context.ok():
                self.executor.spin_once(timeout_sec=0.1)
        except (ExternalShutdownException, KeyboardInterrupt):
            pass

    def spin_until(self, predicate: Callable[[], bool], timeout: float = 60.0) -> bool:
        """Spin on the calling thread until ``predicate()`` or ``timeout`` wall seconds (tests)."""
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end or not self.context.ok():
                return bool(predicate())
            self.executor.spin_once(timeout_sec=0.02)
        return True

    def start(self) -> None:
        if self._thread is None:
            self._thread = threading.Thread(target=self.spin, name="nacbot-ros2", daemon=True)
            self._thread.start()

    def shutdown(self) -> None:
        self._running = False
        if self._thread is not None and threading.get_ident() != self._thread.ident:
            self._thread.join(timeout=5.0)
        self._thread = None
        if self._dds is not None:
            self._dds.close()
            self._dds = None
        for node in list(self._nodes.values()):
            try:
                self.executor.remove_node(node)
                node.destroy_node()
            except Exception:
                pass
        self._nodes.clear()
        try:
            self.executor.shutdown(timeout_sec=1.0)
        except Exception:
            pass
        if self.context.ok():
            rclpy.shutdown(context=self.context)


register_backend("ros2", Ros2Bus)
