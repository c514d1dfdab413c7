"""Base safety under faults (issue K) through the real bus, the real SAPIEN world, the SimNode and the TEN:
the base watchdog, the base's e-stop latch, the TEN stopping on a lost sensor, the /ten/status heartbeat and
the TEN's own bounds on directives published straight on /llm/directive."""
from __future__ import annotations

import dataclasses
import json
import math

import pytest

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.core.msgs import Bool, PoseStamped, Quaternion, String, Twist, Vector3
from agent.core.node import Node

pytest.importorskip("sapien")
from sim.config import SimConfig  # noqa: E402
from sim.node import SimNode  # noqa: E402
from sim.testing import shared_world  # noqa: E402
from ten.config import TenConfig  # noqa: E402
from ten.node import TaskExecutionNode  # noqa: E402

START = (0.8, 2.5, 0.0)


class Rig:
    """SimNode on the shared demo world (+ a TEN when asked) and a probe that records status, /cmd_vel and
    the base status, and can publish anything."""

    def __init__(self, ten: bool, start=START):
        world = shared_world("demo")
        world.set_pose(*start)
        world.set_cmd_vel(0.0, 0.0)
        world.collisions.clear()
        self.bus = InProcBus(realtime_factor=None)
        self.sim = SimNode(self.bus, world.scene, dataclasses.replace(world.cfg, camera_hz=0.01), world=world)
        self.ten = TaskExecutionNode(self.bus, TenConfig()) if ten else None
        self.probe = Node("probe", self.bus)
        self.status: list[dict] = []
        self.cmds: list[tuple[float, float, float]] = []  # (bus time, v, w) of every /cmd_vel
        self.base: list[dict] = []
        self.probe.create_subscription(String, "/ten/status", lambda m: self.status.append(json.loads(m.data)))
        self.probe.create_subscription(Twist, "/cmd_vel",
                                       lambda m: self.cmds.append((self.bus.now(), m.linear.x, m.angular.z)))
        self.probe.create_subscription(String, "/sim/base_status", lambda m: self.base.append(json.loads(m.data)),
                                       LATCHED_QOS)
        self.pub_cmd = self.probe.create_publisher(Twist, "/cmd_vel")
        self.pub_estop = self.probe.create_publisher(Bool, "/estop")
        self.pub_dir = self.probe.create_publisher(String, "/llm/directive")
        self.pub_goal = self.probe.create_publisher(PoseStamped, "/goal_pose")
        if ten:
            assert self.spin(lambda: self.ten.map is not None, 2.0)

    @property
    def world(self):
        return self.sim.world

    def spin(self, pred, timeout: float) -> bool:
        return self.bus.spin_until(pred, timeout=timeout)

    def wait(self, seconds: float) -> None:
        t_end = self.bus.now() + seconds
        self.spin(lambda: self.bus.now() >= t_end, seconds + 1.0)

    def goal(self, x: float, y: float, yaw: float = 0.0) -> None:
        g = PoseStamped()
        g.header.frame_id = "map"
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation = Quaternion.from_yaw(yaw)
        self.pub_goal.publish(g)

    def directive(self, d: dict | str) -> None:
        self.pub_dir.publish(String(d if isinstance(d, str) else json.dumps(d)))

    def terminal(self, task_id: str | None = None) -> dict | None:
        for s in reversed(self.status):
            if s["state"] in ("succeeded", "failed", "canceled") and (
                    task_id is None or (s.get("goal") or {}).get("id") == task_id):
                return s
        return None

    def close(self) -> None:
        self.probe.destroy()
        if self.ten is not None:
            self.ten.destroy()
        self.sim.destroy()
        self.world.set_cmd_vel(0.0, 0.0)


@pytest.fixture
def base():
    r = Rig(ten=False)
    yield r
    r.close()


@pytest.fixture
def rig():
    r = Rig(ten=True)
    yield r
    r.close()


def _speed(world) -> float:
    v, w = world.velocity
    return abs(v) + abs(w)


# ---------------------------------------------------------------------------------------------------- base
def test_watchdog_config_is_on_by_default_and_never_zero():
    assert SimConfig().cmd_timeout == 0.5
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="cmd_timeout"):
            SimConfig(cmd_timeout=bad).validate()


def test_watchdog_stops_the_base_when_cmd_vel_goes_silent(base):
    """A stream of /cmd_vel keeps the base driving; one command and silence stops it after cmd_timeout."""
    fwd = Twist(linear=Vector3(0.2, 0.0, 0.0))
    t_end = base.bus.now() + 1.5
    streamer = base.probe.create_timer(0.1, lambda: base.bus.now() < t_end and base.pub_cmd.publish(fwd))
    base.wait(1.5)
    assert base.world.velocity[0] == pytest.approx(0.2)  # 1.5 s of commands at 10 Hz: never stopped
    assert not base.sim.watchdog_stopped
    streamer.cancel()
    last_cmd = max(t for t, v, _ in base.cmds if v > 0)
    assert base.spin(lambda: _speed(base.world) == 0.0, 2.0)
    stopped_at = base.bus.now()
    # zeroed after cmd_timeout, then the base's own deceleration (0.2 m/s at 1 m/s^2) and a physics tick
    assert last_cmd + 0.5 < stopped_at <= last_cmd + 0.5 + 0.2 + 0.06
    assert base.sim.watchdog_stopped and base.base[-1]["watchdog_stopped"] is True
    base.pub_cmd.publish(fwd)  # the next command drives again
    assert base.spin(lambda: base.world.velocity[0] > 0.1, 1.0)
    assert base.base[-1]["watchdog_stopped"] is False


def test_estop_latch_ignores_every_publisher_and_releases_only_on_false(base):
    """While /estop true is latched, another node commanding 0.2 m/s and 1 rad/s for 3 s moves nothing;
    a malformed /estop keeps it latched; /estop false releases it."""
    rogue = Node("rogue", base.bus)
    pub = rogue.create_publisher(Twist, "/cmd_vel")
    go = Twist(linear=Vector3(0.2, 0.0, 0.0), angular=Vector3(0.0, 0.0, 1.0))
    rogue.create_timer(0.1, lambda: pub.publish(go))
    assert base.spin(lambda: base.world.velocity[0] > 0.15, 2.0)
    base.pub_estop.publish(Bool(True))
    assert base.spin(lambda: _speed(base.world) == 0.0, 1.0)
    assert base.base[-1]["estop"] is True
    x0, y0, yaw0 = base.world.pose
    base.wait(3.0)
    assert base.world.pose == (x0, y0, yaw0) and base.world.cmd == (0.0, 0.0)
    assert base.sim.ignored_cmds >= 29 and base.base[-1]["ignored_cmds"] == base.sim.ignored_cmds
    base.pub_estop.publish(Bool(True))  # pressing again, or garbage on /estop: still latched
    base.bus.publish("/estop", String("release please"))
    base.wait(1.0)
    assert base.world.pose == (x0, y0, yaw0) and base.sim.estop
    base.pub_estop.publish(Bool(False))
    assert base.spin(lambda: base.world.velocity[0] > 0.15, 2.0)
    assert base.base[-1]["estop"] is False and not base.bus.errors
    rogue.destroy()


def test_estop_latches_while_the_executor_is_busy(base):
    """The latch does not queue behind a running callback: a callback that blocks the bus thread until the
    base reports the e-stop would find it still unlatched if /estop waited for the executor."""
    import threading
    seen = threading.Event()
    blocker = Node("blocker", base.bus)
    blocker.create_subscription(String, "/busy", lambda m: seen.wait(10.0))
    t = threading.Thread(target=lambda: base.spin(lambda: seen.is_set(), 5.0))
    base.bus.publish("/busy", String("x"))
    t.start()  # the bus thread is now inside the blocking callback
    base.pub_estop.publish(Bool(True))  # from this thread, while the executor is busy
    latched = base.sim.estop and base.world.cmd == (0.0, 0.0)
    seen.set()
    t.join(10.0)
    assert latched and not t.is_alive()
    blocker.destroy()


# ---------------------------------------------------------------------------------------------------- TEN
@pytest.mark.parametrize("topic", ["/scan", "/odom", "/tf"])
def test_ten_stops_on_a_lost_sensor_reports_it_and_recovers(rig, topic):
    """A sensor stopping mid-drive: zero /cmd_vel within 0.5 s (bus time) and a status with the fault; goals
    refused meanwhile; the task fails after fault_fail_after; goals are accepted again once it is back."""
    rig.goal(5.0, 1.0, 0.0)
    assert rig.spin(lambda: rig.world.velocity[0] > 0.15, 20.0)
    task_id = rig.status[-1]["goal"]["id"]
    rig.sim.muted.add(topic)
    t_fault = rig.bus.now()
    assert rig.spin(lambda: rig.status[-1].get("fault") is not None, 1.0)
    s = rig.status[-1]
    assert s["goal"]["id"] == task_id and f"lost {topic}" in s["message"] and "stopped" in s["message"]
    assert s["fault"].startswith(f"lost {topic}")
    zero_at = next(t for t, v, w in rig.cmds if t > t_fault and v == 0.0 and w == 0.0)
    assert zero_at <= t_fault + 0.5  # bus time: the TEN commands zero within 0.5 s of the loss
    assert rig.spin(lambda: _speed(rig.world) == 0.0, 1.0)
    rig.goal(1.5, 2.5, 0.0)  # refused while the sensor is missing
    assert rig.spin(lambda: rig.terminal() is not None and rig.terminal()["goal"]["id"] != task_id, 1.0)
    assert "cannot drive" in rig.terminal()["message"] and rig.terminal()["fault"]
    assert rig.spin(lambda: rig.terminal(task_id) is not None, 3.0)  # lost for fault_fail_after: failed
    end = rig.terminal(task_id)
    assert end["state"] == "failed" and f"lost {topic}" in end["message"] and end["fault"]
    assert all(v == 0.0 and w == 0.0 for t, v, w in rig.cmds if t > zero_at)
    rig.sim.muted.discard(topic)
    assert rig.spin(lambda: rig.status[-1].get("fault") is None, 1.0)
    assert f"{topic} is back" in rig.status[-1]["message"]
    rig.goal(1.5, 2.5, 0.0)
    assert rig.spin(lambda: rig.world.velocity[0] > 0.05, 10.0)  # goals accepted again


def test_a_brief_sensor_gap_pauses_the_task_and_it_goes_on(rig):
    """/scan missing for 1 s (< fault_fail_after): the robot stops, then the same task drives on."""
    rig.goal(5.0, 1.0, 0.0)
    assert rig.spin(lambda: rig.world.velocity[0] > 0.15, 20.0)
    task_id = rig.status[-1]["goal"]["id"]
    rig.sim.muted.add("/scan")
    assert rig.spin(lambda: rig.status[-1].get("fault") is not None, 1.0)
    assert rig.spin(lambda: _speed(rig.world) == 0.0, 1.0)
    rig.wait(0.4)
    rig.sim.muted.discard("/scan")
    assert rig.spin(lambda: rig.status[-1].get("fault") is None, 1.0)
    assert rig.status[-1]["goal"]["id"] == task_id and "/scan is back" in rig.status[-1]["message"]
    assert rig.spin(lambda: rig.world.velocity[0] > 0.1, 5.0)
    assert rig.terminal(task_id) is None


def test_status_heartbeat_while_idle():
    """An idle TEN (no sensors at all) republishes its status every heartbeat period, stamped in bus time."""
    bus = InProcBus(realtime_factor=None)
    probe = Node("probe", bus)
    got: list[dict] = []
    probe.create_subscription(String, "/ten/status", lambda m: got.append(json.loads(m.data)))
    ten = TaskExecutionNode(bus, TenConfig(status_heartbeat_period=1.0))
    bus.spin_until(lambda: False, timeout=3.55)
    assert len(got) >= 4  # "ready" at 0 s, then at 1, 2, 3 s
    assert all({"state", "goal", "progress", "message", "stamp"} <= set(s) for s in got)
    stamps = [s["stamp"] for s in got]
    assert stamps == sorted(stamps) and stamps[-1] >= 3.0 and all(b - a <= 1.0 + 1e-6 for a, b in zip(stamps, stamps[1:]))
    assert all(s["heartbeat"] for s in got[1:]) and got[-1]["state"] == "idle" and got[-1]["fault"] is None
    ten.destroy()
    probe.destroy()


def test_ten_config_validation():
    for field in ("scan_loss_timeout", "status_heartbeat_period", "max_move_m"):
        with pytest.raises(ValueError, match=field):
            TenConfig(**{field: 0.0}).validate()


BAD_DIRECTIVES = [
    ({"intent": "move", "motion": {"kind": "forward", "amount": 50, "unit": "m"}}, "limit of 5 m"),
    ({"intent": "move", "motion": {"kind": "backward", "amount": 5000, "unit": "cm"}}, "limit of 5 m"),
    ({"intent": "move", "motion": {"kind": "rotate", "direction": "left", "amount": 1e20, "unit": "deg"}},
     "limit of 720 degrees"),
    ({"intent": "move", "motion": {"kind": "rotate", "amount": 100, "unit": "rad"}}, "limit of 720 degrees"),
    ('{"intent": "move", "motion": {"kind": "forward", "amount": NaN, "unit": "m"}}', "not a finite number"),
    ('{"intent": "move", "motion": {"kind": "forward", "amount": Infinity}}', "not a finite number"),
    ('{"intent": "move", "motion": {"kind": "forward", "amount": 1' + "0" * 400 + '}}', "limit of 5 m"),
    ({"intent": "move", "motion": {"kind": "forward", "amount": 2, "unit": "km"}}, "unknown distance unit"),
    ({"intent": "move", "motion": {"kind": "forward", "amount": True}}, "must be a number"),
    ({"intent": "move", "motion": {"kind": "forward", "amount": 1, "duration": -3}}, "'duration'"),
    ({"intent": "navigate", "target_id": "table_1", "target_point": [500.0, 2.0]}, "outside my map"),
    ({"intent": "navigate", "target_id": "table_1", "target_point": ["a", 2.0]}, "must be [x, y]"),
    ({"intent": "sequence", "steps": [{"intent": "move", "motion": {"kind": "forward", "amount": 0.5}}] * 50},
     "50 steps"),
    ({"intent": "sequence", "steps": [{"intent": "move", "motion": {"kind": "forward", "amount": 0.2}},
                                      {"intent": "move", "motion": {"kind": "forward", "amount": 40}}]},
     "limit of 5 m"),
]


def test_directive_bounds_refused_with_a_reason_and_no_motion(rig):
    """Directives published straight on /llm/directive (bypassing the LLMNode) beyond the TEN's bounds are
    refused with {"state": "failed", "message": reason} and never move the robot; a sane one still runs."""
    pose0 = rig.world.pose
    for i, (d, why) in enumerate(BAD_DIRECTIVES):
        tid = f"bad-{i}"
        if isinstance(d, str):
            d = d.replace('{"intent"', f'{{"id": "{tid}", "intent"', 1)
        else:
            d = dict(d, id=tid)
        rig.directive(d)
        assert rig.spin(lambda: rig.terminal(tid) is not None, 1.0), d
        s = rig.terminal(tid)
        assert s["state"] == "failed" and why in s["message"] and why in s["reason"], (d, s)
    rig.wait(2.0)
    assert math.dist(rig.world.pose[:2], pose0[:2]) < 1e-6 and abs(rig.world.pose[2] - pose0[2]) < 1e-6
    assert not any(abs(v) > 1e-9 or abs(w) > 1e-9 for _, v, w in rig.cmds)
    rig.directive({"id": "ok", "intent": "move", "motion": {"kind": "forward", "amount": 0.3, "unit": "m"}})
    assert rig.spin(lambda: rig.terminal("ok") is not None, 15.0)
    assert rig.terminal("ok")["state"] == "succeeded"
    assert math.dist(rig.world.pose[:2], pose0[:2]) == pytest.approx(0.3, abs=0.03)


def test_fuzzed_directives_never_raise_and_each_gets_a_status():
    """400 random directives (wrong types, NaN, huge ints, nested junk) straight on /llm/directive: no callback
    raises, and each one the TEN owns is answered on /ten/status under its id (refused, or started within
    bounds)."""
    import random
    rnd = random.Random(7)
    vals = [None, True, 0, -1, 2.5, 1e308, -1e308, 10 ** 400, "x", "", [], [1], [1, 2], ["a"], {}, {"a": 1},
            [float("nan"), 0.0], "NaN", 5.0, 720, 721, 4.99]

    def value(depth: int = 0):
        r = rnd.random()
        if depth < 3 and r < 0.15:
            return {k: value(depth + 1) for k in rnd.sample(["kind", "amount", "unit", "steps", "intent"], 2)}
        if depth < 3 and r < 0.25:
            return [value(depth + 1) for _ in range(rnd.randint(0, 3))]
        return rnd.choice(vals)

    bus = InProcBus(realtime_factor=None)
    ten = TaskExecutionNode(bus, TenConfig())
    probe = Node("probe", bus)
    answered: set[str] = set()
    probe.create_subscription(String, "/ten/status",
                              lambda m: answered.add(str((json.loads(m.data).get("goal") or {}).get("id"))))
    pub = probe.create_publisher(String, "/llm/directive")
    owned = []
    for i in range(400):
        d = {"id": f"f{i}", "intent": rnd.choice(["move", "navigate", "find", "route", "sequence", "chat", None])}
        for k in rnd.sample(["motion", "target", "target_id", "target_point", "plan", "steps", "duration"], 3):
            d[k] = value()
        if d["intent"] == "move" and rnd.random() < 0.6:
            d["motion"] = {"kind": rnd.choice(["forward", "rotate", "x"]), "amount": rnd.choice(vals),
                           "unit": rnd.choice(["m", "cm", "deg", "rad", None, "km"])}
        if d["intent"] in ("move", "navigate", "find", "route", "sequence"):
            owned.append(d["id"])
        pub.publish(String(json.dumps(d)))
        bus.spin_until(lambda: False, timeout=0.05)
    assert not bus.errors, bus.errors[:3]
    assert set(owned) <= answered
    ten.destroy()
    probe.destroy()
