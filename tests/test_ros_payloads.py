"""The ROS 2 backend's service envelopes go through agent.core.payloads: a malformed request or response on
the wire is counted and logged as rejected, and the service keeps answering good calls."""
from __future__ import annotations

import time

import pytest

from tests.ros_clients import rosenv

REASON = rosenv.have_ros()
pytestmark = pytest.mark.skipif(REASON is not None, reason=REASON or "")
ENV = rosenv.apply() if REASON is None else {}


def _wait(pred, timeout: float = 10.0, poke=None) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        if poke:
            poke()
        time.sleep(0.05)
    return bool(pred())


def test_malformed_service_envelopes_are_rejected_and_good_calls_still_work(caplog):
    from agent.core.bus import make_bus
    from agent.core.bus.base import LATCHED_QOS
    from agent.core.msgs import String
    from agent.core.node import Node
    a, b = make_bus("ros2"), make_bus("ros2")
    try:
        server, caller = Node("server", a), Node("caller", b)
        server.create_service("/svc/echo", lambda req: {"twice": req["n"] * 2})
        a.start(), b.start()
        assert caller.call_async("/svc/echo", {"n": 1}).result(timeout=15) == {"twice": 2}  # discovered
        req_pub = caller.create_publisher(String, "/svc/echo/_request")
        resp_pub = caller.create_publisher(String, "/svc/echo/_response", LATCHED_QOS)
        bad = ("{not json", '{"request": {"n": 1}}', "[1, 2]")

        def poke() -> None:
            for data in bad:
                req_pub.publish(String(data))
            resp_pub.publish(String('{"ok": true, "response": 5}'))  # no id: nobody's answer
        assert _wait(lambda: a.rejected["/svc/echo/_request"] >= 3 and b.rejected["/svc/echo/_response"] >= 1,
                     15, poke)
        assert caller.call_async("/svc/echo", {"n": 21}).result(timeout=10) == {"twice": 42}
        logged = " ".join(r.getMessage() for r in caplog.records)
        assert "malformed request (ServiceRequest: " in logged and "malformed response (ServiceResponse: id" in logged
    finally:
        a.shutdown(), b.shutdown()
