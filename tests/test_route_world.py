"""Route directions in the real office world: SimNode + TEN on one bus, and the whole system from words."""
from __future__ import annotations

import json
import math

import pytest

from agent.core.bus import InProcBus
from agent.core.msgs import String
from agent.core.node import Node

sim_node = pytest.importorskip("sim.node")
from sim.config import SimConfig  # noqa: E402
from ten.config import TenConfig  # noqa: E402
from ten.node import TaskExecutionNode  # noqa: E402


class RouteWorld:
    """Office SimNode (camera off: routes use the lidar map only) + TEN + a status probe."""

    def __init__(self, start=(1.0, 5.0, 0.0)):
        self.bus = InProcBus(realtime_factor=None)
        self.sim = sim_node.SimNode(self.bus, "office", SimConfig(camera_hz=0.01), start=start)
        self.ten = TaskExecutionNode(self.bus, TenConfig())
        self.probe = Node("probe", self.bus)
        self.status: list[dict] = []
        self.probe.create_subscription(String, "/ten/status", lambda m: self.status.append(json.loads(m.data)))
        self.pub = self.probe.create_publisher(String, "/llm/directive")
        self.bus.spin_until(lambda: self.ten.map is not None, timeout=2.0)

    def run(self, plan: list[str], tid: str, timeout: float = 200.0) -> dict:
        self.pub.publish(String(json.dumps({"intent": "route", "id": tid, "plan": plan})))
        done = lambda: next((s for s in reversed(self.status) if s["state"] in ("succeeded", "failed", "canceled")
                             and (s.get("goal") or {}).get("id") == tid), None)  # noqa: E731
        assert self.bus.spin_until(lambda: done() is not None, timeout=timeout), self.status[-1]
        return done()

    def close(self):
        self.ten.destroy()
        self.sim.destroy()
        self.sim.world.close()


@pytest.fixture
def office():
    w = RouteWorld()
    yield w
    w.close()


def test_turn_right_at_the_first_corner_then_goal_on_the_left(office):
    s = office.run(["int-R", "right", "goal-L"], "r1")
    assert s["state"] == "succeeded", s
    x, y, yaw = office.sim.world.pose
    # the south branch (x 14..16) and the door on its left (east) at y = 1.5
    assert 14.3 < x < 15.7 and 0.7 < y < 2.3, (x, y)
    assert abs(math.remainder(yaw - 0.0, 2 * math.pi)) < math.radians(25)  # facing the door (east)
    assert office.sim.world.collisions == []
    states = {st["state"] for st in office.status if (st.get("goal") or {}).get("id") == "r1"}
    assert "navigating" in states and any((st.get("route") or {}).get("place") for st in office.status)


def test_no_second_left_before_the_hallway_ends_stops_and_asks(office):
    s = office.run(["int-L", "forward", "int-L", "left", "goal-F"], "r2")
    assert s["state"] == "failed"
    assert s["reason"] == "There was no second left turn before the hallway ended; where should I go now?"
    x, y, _ = office.sim.world.pose
    assert x > 18.5 and 4.0 < y < 6.0  # drove to the end of the hallway, then stopped
    assert office.sim.world.collisions == []


def test_route_from_words_with_the_whole_system(make_system):
    system, client, rec = make_system("office", start=(1.0, 5.0, 0.0))
    r = client.ask("turn left at the first corner, turn right at the elbow, it is straight ahead", timeout=300)
    assert r.directive and r.directive["intent"] == "route", r.to_json()
    assert r.status == "succeeded", r.to_json()
    x, y, _ = system.sim.world.pose
    assert 12.5 < x < 16.0 and 10.0 < y < 12.0, (x, y)  # the dead end of the elbow corridor
    assert system.sim.world.collisions == []
