"""Services on the ROS 2 backend: JSON request/response over two std_msgs/String topics.

``NAME/_request`` carries ``{"id", "request"}`` and ``NAME/_response`` (transient-local, so
no reply is lost during discovery) carries ``{"id", "response"|"error"}``; no custom .srv
packages are needed. A call to a service in the same process skips DDS. Mixed into Ros2Bus.
"""
from __future__ import annotations

import json
import time
import uuid
from concurrent.futures import Future
from typing import Any, Callable

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from agent.core.bus.base import DEFAULT_QOS, QoS, serve
from agent.core.bus.ros_convert import ros_class
from agent.core.msgs import String
from agent.core.payloads import PayloadError, ServiceRequest, ServiceResponse


def qos_profile(qos: QoS) -> QoSProfile:
    """The rclpy QoS profile for our QoS (depth, reliability, durability)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(1, qos.depth),
                      reliability=ReliabilityPolicy.RELIABLE if qos.reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if qos.transient_local else DurabilityPolicy.VOLATILE)


class JsonServices:
    """create_service / call_async for Ros2Bus (uses its publish/subscribe helpers)."""

    # -------------------------------------------------------------- services (JSON over String topics)
    def create_service(self, name: str, handler: Callable[[Any], Any]) -> None:
        full = self.full_name(name)
        with self._lock:
            if full in self._services:
                raise ValueError(f"service {name!r} already exists")
            self._services[full] = handler
            owner = self._owner()
            resp_pub = owner.create_publisher(ros_class(String.ros_type), f"{full}/_response",
                                              qos_profile(QoS(depth=50, reliable=True, transient_local=True)))
        std_string = ros_class(String.ros_type)

        def on_request(ros_msg: Any) -> None:
            try:
                req = ServiceRequest.decode(ros_msg.data)
            except PayloadError as e:
                self._reject(f"{full}/_request", f"malformed request ({e})")
                return
            rid, caller, payload = str(req.id), req.bus, req.request
            if caller == self.uid:
                return  # our own call, answered without DDS
            try:
                out = {"id": rid, "ok": True, "response": handler(payload)}
            except Exception as e:
                out = {"id": rid, "ok": False, "error": f"{type(e).__name__}: {e}"}
            resp_pub.publish(std_string(data=json.dumps(out, default=_json_default)))

        owner.create_subscription(std_string, f"{full}/_request", on_request,
                                  qos_profile(QoS(depth=100, reliable=True)))

    def call_async(self, name: str, request: Any) -> Future:
        full = self.full_name(name)
        fut: Future = Future()
        handler = self._services.get(full)
        if handler is not None:
            self.call_soon(lambda: serve(fut, handler, request))
            return fut
        rid = f"{self.uid}-{uuid.uuid4().hex[:8]}"
        payload = json.dumps({"id": rid, "bus": self.uid, "request": request}, default=_json_default)
        with self._lock:
            self._ensure_client(full)
            self._pending[rid] = (fut, full, time.monotonic() + self.cfg.service_timeout, payload)
        self.call_soon(self._retry_calls)
        return fut

    def _ensure_client(self, full: str) -> None:
        if full in self._resp_subs:
            return
        self._resp_subs.add(full)
        std_string = ros_class(String.ros_type)
        self._pubs[f"{full}/_request"] = (self.node.create_publisher(
            std_string, f"{full}/_request", qos_profile(QoS(depth=100, reliable=True))), String, DEFAULT_QOS)
        self.node.create_subscription(std_string, f"{full}/_response", lambda m: self._on_response(m, full),
                                      qos_profile(QoS(depth=50, reliable=True, transient_local=True)))

    def _on_response(self, ros_msg: Any, full: str) -> None:
        try:
            d = ServiceResponse.decode(ros_msg.data)
        except PayloadError as e:  # not ours to answer: the call's deadline still ends it
            self._reject(f"{full}/_response", f"malformed response ({e})")
            return
        entry = self._pending.pop(str(d.id), None)
        if entry is None or entry[0].done():
            return
        if d.ok:
            entry[0].set_result(d.response)
        else:
            entry[0].set_exception(RuntimeError(f"service {entry[1]} failed: {d.error}"))

    def _retry_calls(self) -> None:
        """Send calls whose service has appeared; fail those past their deadline."""
        now = time.monotonic()
        for rid, (fut, full, deadline, payload) in list(self._pending.items()):
            pub = self._pubs[f"{full}/_request"][0]
            if payload and pub.get_subscription_count() > 0:
                pub.publish(ros_class(String.ros_type)(data=payload))
                self._pending[rid] = (fut, full, deadline, "")
            elif now > deadline:
                self._pending.pop(rid, None)
                if not fut.done():
                    what = "no service named" if payload else "no answer from service"
                    fut.set_exception(LookupError(f"{what} {full!r} within {self.cfg.service_timeout:g} s"))



def _json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):
        return o.tolist()
    if isinstance(o, (set, tuple)):
        return list(o)
    raise TypeError(f"{type(o).__name__} is not JSON serialisable (service payloads must be plain data)")
