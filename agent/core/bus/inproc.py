"""In-process bus: one executor thread, a simulated clock, thread-safe entry points.

All callbacks run on the bus thread, one at a time, so node code needs no locks.
Messages published during a callback are delivered before the clock advances.
``realtime_factor=None`` runs the clock as fast as the callbacks allow (benchmarks,
``nacbot chat``); a number paces simulated time against the wall clock.
"""
from __future__ import annotations

import heapq
import itertools
import logging
import os
import threading
import time
from collections import defaultdict, deque
from concurrent.futures import Future
from typing import Any, Callable

from agent.core.bus.base import DEFAULT_QOS, Bus, QoS, Subscription, Timer, serve

log = logging.getLogger("nacbot.bus")


class _TimerEntry(Timer):
    def __init__(self, period: float, callback: Callable[[], None], first: float):
        super().__init__(period, callback)
        self.next = first


def is_urgent(topic: str) -> bool:
    """/estop (in any namespace) jumps the callback queue: a halt never waits behind queued chat work."""
    return topic == "/estop" or topic.endswith("/estop")


class InProcBus(Bus):
    """The default backend: no dependencies, deterministic ordering."""

    def __init__(self, realtime_factor: float | None = 1.0, start_time: float = 0.0):
        self.realtime_factor = realtime_factor
        self._now = start_time
        self._lock = threading.Condition()
        self._queue: deque[Callable[[], None]] = deque()
        self._urgent: deque[Callable[[], None]] = deque()  # /estop deliveries: run before anything queued
        self._subs: dict[str, list[Subscription]] = defaultdict(list)
        self._latched: dict[str, Any] = {}
        self._timers: list[tuple[float, int, _TimerEntry]] = []
        self._seq = itertools.count()
        self._services: dict[str, Callable[[Any], Any]] = {}
        self._running = False
        self._thread: threading.Thread | None = None
        self._bus_thread_id: int | None = None
        self._wall_anchor = (time.monotonic(), start_time)
        self.errors: list[tuple[str, BaseException]] = []  # callback failures, for tests and logs
        # wall time per callback name, when NACBOT_BUS_PROFILE=1 (bench diagnostics); None = off
        self.profile: dict[str, tuple[int, float]] | None = {} if os.environ.get("NACBOT_BUS_PROFILE") else None

    # -------------------------------------------------------------- clock
    def now(self) -> float:
        return self._now

    # -------------------------------------------------------------- topics
    def publish(self, topic: str, msg: Any, qos: QoS = DEFAULT_QOS) -> None:
        with self._lock:
            if qos.transient_local:
                self._latched[topic] = msg
            subs = list(self._subs.get(topic, ()))
            now = [s for s in subs if s.concurrent]
            for s in subs:
                if s.concurrent:
                    continue
                fn = lambda s=s: (not s.closed) and s.callback(msg)  # noqa: E731
                if self.profile is not None:
                    fn.__qualname__ = f"{topic} -> {getattr(s.callback, '__qualname__', 'callback')}"
                (self._urgent if is_urgent(topic) else self._queue).append(fn)
            self._lock.notify_all()
        for s in now:  # outside the lock, on this thread: never behind a running or queued callback
            if not s.closed:
                self._run(lambda s=s: s.callback(msg), f"{topic} (concurrent)")

    def subscribe(self, topic: str, msg_type: type, callback: Callable[[Any], None],
                  qos: QoS = DEFAULT_QOS, concurrent: bool = False) -> Subscription:
        sub = Subscription(topic, callback, self._unsubscribe)
        sub.concurrent = concurrent
        with self._lock:
            self._subs[topic].append(sub)
            if topic in self._latched:
                msg = self._latched[topic]
                self._queue.append(lambda: (not sub.closed) and sub.callback(msg))
                self._lock.notify_all()
        return sub

    def has_subscribers(self, topic: str) -> bool:
        with self._lock:
            return bool(self._subs.get(topic))

    def _unsubscribe(self, sub: Subscription) -> None:
        with self._lock:
            if sub in self._subs.get(sub.topic, []):
                self._subs[sub.topic].remove(sub)

    # -------------------------------------------------------------- timers
    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        if not period > 0:
            raise ValueError(f"timer period must be > 0 s, got {period}")
        with self._lock:
            t = _TimerEntry(period, callback, self._now + period)
            heapq.heappush(self._timers, (t.next, next(self._seq), t))
            self._lock.notify_all()
        return t

    # -------------------------------------------------------------- services
    def create_service(self, name: str, handler: Callable[[Any], Any]) -> None:
        with self._lock:
            if name in self._services:
                raise ValueError(f"service {name!r} already exists")
            self._services[name] = handler

    def call_async(self, name: str, request: Any) -> Future:
        fut: Future = Future()

        def run() -> None:
            handler = self._services.get(name)
            if handler is None:
                fut.set_exception(LookupError(f"no service named {name!r}"))
                return
            serve(fut, handler, request)

        self.call_soon(run)
        return fut

    def call_soon(self, fn: Callable[[], None]) -> None:
        with self._lock:
            self._queue.append(fn)
            self._lock.notify_all()

    # -------------------------------------------------------------- executor
    def _run(self, fn: Callable[[], None], what: str) -> None:
        t0 = time.perf_counter() if self.profile is not None else 0.0
        try:
            fn()
        except Exception as e:  # a failing callback never stops the robot's bus
            log.exception("callback failed in %s", what)
            self.errors.append((what, e))
        if self.profile is not None:
            n, tot = self.profile.get(what, (0, 0.0))
            self.profile[what] = (n + 1, tot + time.perf_counter() - t0)

    def profile_table(self, top: int = 25) -> str:
        """Wall seconds per callback (only when NACBOT_BUS_PROFILE=1): where a sim second's compute goes."""
        if not self.profile:
            return "(bus profiling off: set NACBOT_BUS_PROFILE=1)"
        rows = sorted(self.profile.items(), key=lambda kv: -kv[1][1])[:top]
        return "\n".join(f"{tot:8.2f} s {n:7d} x {1e3 * tot / max(n, 1):7.2f} ms  {what}" for what, (n, tot) in rows)

    def _drain(self) -> bool:
        ran = False
        while True:
            with self._lock:
                if not self._queue and not self._urgent:
                    return ran
                fn = (self._urgent or self._queue).popleft()
            self._run(fn, getattr(fn, "__qualname__", "message"))
            ran = True

    def spin_once(self, max_wait: float = 0.05) -> bool:
        """Deliver pending work, then fire the next due timer. Returns False when idle."""
        if self._drain():
            return True
        with self._lock:
            while self._timers and self._timers[0][2].cancelled:
                heapq.heappop(self._timers)
            if not self._timers:
                self._lock.wait(max_wait)
                return False
            t_next = self._timers[0][0]
            if self.realtime_factor:
                wall0, sim0 = self._wall_anchor
                target = wall0 + (t_next - sim0) / self.realtime_factor
                delay = target - time.monotonic()
                if delay > 0:
                    self._lock.wait(min(delay, max_wait))
                    if self._queue or self._urgent or time.monotonic() < target:
                        return True
                elif delay < -0.5:  # fell far behind: re-anchor instead of bursting
                    self._wall_anchor = (time.monotonic(), t_next)
            _, _, timer = heapq.heappop(self._timers)
            self._now = max(self._now, t_next)
        if not timer.cancelled:
            self._run(timer.callback, getattr(timer.callback, "__qualname__", "timer"))
            with self._lock:
                if not timer.cancelled:
                    timer.next = t_next + timer.period
                    heapq.heappush(self._timers, (timer.next, next(self._seq), timer))
        return True

    def spin(self) -> None:
        self._running = True
        self._bus_thread_id = threading.get_ident()
        self._wall_anchor = (time.monotonic(), self._now)
        while self._running:
            self.spin_once()

    def spin_until(self, predicate: Callable[[], bool], timeout: float = 60.0,
                   wall_timeout: float = 600.0) -> bool:
        """Spin on the calling thread until ``predicate()`` or ``timeout`` s of bus time.

        Bus time advances only through timers: with no timer running (no SimNode),
        only ``wall_timeout`` ends the wait.
        """
        t_end = self._now + timeout
        w_end = time.monotonic() + wall_timeout
        self._bus_thread_id = threading.get_ident()
        while not predicate():
            if self._now >= t_end or time.monotonic() > w_end:
                return predicate()
            self.spin_once()
        return True

    def start(self) -> None:
        if self._thread is not None:
            return
        self._thread = threading.Thread(target=self.spin, name="nacbot-bus", daemon=True)
        self._thread.start()

    def shutdown(self) -> None:
        self._running = False
        with self._lock:
            self._lock.notify_all()
        if self._thread is not None and threading.get_ident() != self._thread.ident:
            self._thread.join(timeout=5.0)
        self._thread = None

    def on_bus_thread(self) -> bool:
        return threading.get_ident() == self._bus_thread_id
