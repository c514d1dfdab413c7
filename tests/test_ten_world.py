"""TEN driving the robot in the real SAPIEN world (SimNode) on one in-process bus."""
from __future__ import annotations

import json
import math

import pytest

from agent.core.bus import InProcBus
from agent.core.msgs import Bool, PoseStamped, Quaternion, String, Twist
from agent.core.node import Node

sim_node = pytest.importorskip("sim.node")
from sim.config import SimConfig  # noqa: E402
from ten.config import TenConfig  # noqa: E402
from ten.node import TaskExecutionNode  # noqa: E402


class World:
    """SimNode + TEN + a probe node that records /ten/status and /cmd_vel."""

    def __init__(self, start=(0.8, 2.5, 0.0), cfg: TenConfig | None = None):
        self.bus = InProcBus(realtime_factor=None)
        self.sim = sim_node.SimNode(self.bus, "demo", SimConfig(camera_hz=0.01), start=start)
        self.ten = TaskExecutionNode(self.bus, cfg)
        self.probe = Node("probe", self.bus)
        self.status: list[dict] = []
        self.cmds: list[tuple[float, float, float]] = []
        self.probe.create_subscription(String, "/ten/status", lambda m: self.status.append(json.loads(m.data)))
        self.probe.create_subscription(Twist, "/cmd_vel", lambda m: self.cmds.append((self.bus.now(), m.linear.x, m.angular.z)))
        self.pub_goal = self.probe.create_publisher(PoseStamped, "/goal_pose")
        self.pub_dir = self.probe.create_publisher(String, "/llm/directive")
        self.pub_estop = self.probe.create_publisher(Bool, "/estop")
        self.bus.spin_until(lambda: self.ten.map is not None, timeout=2.0)

    def goal(self, x, y, yaw):
        g = PoseStamped()
        g.header.frame_id = "map"
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation = Quaternion.from_yaw(yaw)
        self.pub_goal.publish(g)

    def directive(self, d: dict):
        self.pub_dir.publish(String(json.dumps(d)))

    def terminal(self, task_id: str | None = None) -> dict | None:
        for s in reversed(self.status):
            if s["state"] in ("succeeded", "failed", "canceled") and (
                    task_id is None or (s.get("goal") or {}).get("id") == task_id):
                return s
        return None

    def ground_truth_objects(self) -> dict:
        """Play a perfect VLMNode: the scene's objects as /vlm/objects; returns the /sim/objects message."""
        sim_objs: dict = {}
        self.probe.create_subscription(String, "/sim/objects", lambda m: sim_objs.update(json.loads(m.data)))
        self.spin(lambda: bool(sim_objs), 1.0)
        objs = [{"id": o["id"], "label": o["category"], "confidence": 1.0, "position": o["position"],
                 "bbox": [0, 0, 1, 1], "last_seen": 0.0, "size": o["size"], "yaw": o.get("yaw", 0.0)}
                for o in sim_objs["objects"]]
        self.probe.create_publisher(String, "/vlm/objects").publish(String(json.dumps(objs)))
        self.spin(lambda: "box_2" in self.ten.objects, 1.0)
        return sim_objs

    def spin(self, pred, timeout):
        return self.bus.spin_until(pred, timeout=timeout)

    def close(self):
        self.ten.destroy()
        self.sim.destroy()
        self.sim.world.close()


@pytest.fixture
def world():
    w = World()
    yield w
    w.close()


def _yaw_err(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def test_reaches_goal_pose_within_tolerance(world):
    gx, gy, gyaw = 4.8, 1.0, math.pi / 2
    world.goal(gx, gy, gyaw)
    assert world.spin(lambda: world.terminal() is not None, 90.0)
    s = world.terminal()
    assert s["state"] == "succeeded", s
    x, y, yaw = world.sim.world.pose
    assert math.hypot(x - gx, y - gy) <= 0.03
    assert math.degrees(_yaw_err(yaw, gyaw)) <= 2.0
    assert not world.sim.world.collisions
    assert world.cmds[-1][1:] == (0.0, 0.0)  # stopped with zero cmd_vel
    states = [st["state"] for st in world.status]
    assert "planning" in states and "navigating" in states
    nav = [st for st in world.status if st["state"] == "navigating" and "distance_remaining" in st]
    assert nav and all(st["eta"] >= 0 for st in nav)


def test_object_goal_from_vlm_objects(world):
    sim_objs = world.ground_truth_objects()
    world.directive({"intent": "navigate", "id": "t1", "target_id": "box_2", "target": {"category": "box"}})
    assert world.spin(lambda: world.terminal("t1") is not None, 90.0)
    s = world.terminal("t1")
    assert s["state"] == "succeeded", s
    box = next(o for o in sim_objs["objects"] if o["id"] == "box_2")
    x, y, yaw = world.sim.world.pose
    dx = max(abs(x - box["position"][0]) - box["size"][0] / 2, 0)
    dy = max(abs(y - box["position"][1]) - box["size"][1] / 2, 0)
    gap = math.hypot(dx, dy) - TenConfig().robot_radius
    assert 0.05 < gap < 0.25  # standing off the surface by about the margin
    bearing = math.atan2(box["position"][1] - y, box["position"][0] - x)
    assert _yaw_err(yaw, bearing) < math.radians(50)  # facing it
    world.directive({"intent": "navigate", "id": "t2", "target_id": "no_such_thing"})
    assert world.spin(lambda: world.terminal("t2") is not None, 2.0)
    assert world.terminal("t2")["state"] == "failed" and "no_such_thing" in world.terminal("t2")["reason"]


def test_unstable_goal_object_gets_one_look_around_then_the_goal(world):
    """/vlm/request_scan for the object being driven to (thesis §3.8.2): rotate in place once, re-plan, arrive;
    a request about another object, or a second one, changes nothing."""
    sim_objs = world.ground_truth_objects()
    scan = world.probe.create_publisher(String, "/vlm/request_scan")
    world.directive({"intent": "navigate", "id": "s1", "target_id": "box_2", "target": {"category": "box"}})
    assert world.spin(lambda: any(s["state"] == "navigating" for s in world.status), 10.0)
    scan.publish(String(json.dumps({"object_id": "table_1", "reason": "jump"})))   # not the goal: ignored
    scan.publish(String("not json"))                                               # malformed: ignored
    world.spin(lambda: False, 0.5)
    assert not any(s["state"] == "rotating" for s in world.status)
    t0 = world.bus.now()
    scan.publish(String(json.dumps({"object_id": "box_2", "reason": "jump 0.4 m"})))
    assert world.spin(lambda: any(s["state"] == "rotating" for s in world.status), 2.0)
    scan.publish(String(json.dumps({"object_id": "box_2", "reason": "again"})))     # once per task
    assert world.spin(lambda: world.terminal("s1") is not None, 90.0)
    assert world.terminal("s1")["state"] == "succeeded"
    turned = sum(abs(w) * 0.1 for t, v, w in world.cmds if t > t0 and abs(v) < 1e-6)
    assert 2 * math.pi * 0.8 < turned < 2 * math.pi * 2.0   # one full look-around (control at 10 Hz), not two
    assert sum(1 for s in world.status if s["state"] == "rotating" and "unstable" in s.get("message", "")) >= 1


def test_estop_zeroes_and_cancels_until_released(world):
    world.goal(5.0, 1.0, 0.0)
    world.spin(lambda: world.sim.world.cmd[0] > 0.1, 20.0)
    world.pub_estop.publish(Bool(True))
    t0 = world.bus.now()
    world.spin(lambda: world.bus.now() > t0 + 0.3, 1.0)
    assert world.terminal()["state"] == "canceled"
    assert world.sim.world.cmd == (0.0, 0.0)
    world.goal(5.0, 1.0, 0.0)  # a new goal while e-stopped is canceled
    world.spin(lambda: world.bus.now() > t0 + 1.0, 2.0)
    assert world.terminal()["state"] == "canceled" and "emergency" in world.terminal()["message"]
    assert all(c[1] == 0.0 and c[2] == 0.0 for c in world.cmds if c[0] > t0)
    world.pub_estop.publish(Bool(False))
    world.goal(1.5, 2.5, 0.0)
    assert world.spin(lambda: world.terminal() is not None and world.terminal()["state"] == "succeeded", 40.0)


def test_nan_command_rejected_and_stale_odometry_zeroes(world):
    world.directive({"intent": "move", "id": "m1", "motion": {"kind": "forward", "amount": 2.0, "unit": "m"}})
    world.spin(lambda: world.sim.world.cmd[0] > 0.1, 10.0)
    n = len(world.cmds)
    world.ten.cmd.send(float("nan"), 0.0)  # a NaN reaching the safety stage
    assert world.ten.cmd.last_safety.startswith("rejected")
    world.spin(lambda: len(world.cmds) > n, 0.05)
    assert world.cmds[n][1:] == (0.0, 0.0)
    assert all(math.isfinite(c[1]) and math.isfinite(c[2]) for c in world.cmds)
    world.spin(lambda: world.sim.world.cmd[0] > 0.1, 2.0)  # controller resumes with valid commands
    for t in world.sim._timers:  # the simulator stops publishing odometry
        if getattr(t.callback, "__name__", "") == "_on_odom":
            t.cancel()
    t0 = world.bus.now()
    world.spin(lambda: world.bus.now() > t0 + 0.7, 2.0)
    assert world.sim.world.cmd == (0.0, 0.0)
    late = [c for c in world.cmds if c[0] > t0 + 0.5]
    assert late and all(c[1:] == (0.0, 0.0) for c in late)
    assert world.ten.cmd.last_safety == "stale odometry"


def test_obstacle_stop_before_wall(world):
    # facing the west wall 0.8 m away: "forward 3 m" must stop short, never touch it, then fail
    world.sim.world.set_pose(0.8, 2.5, math.pi)
    world.directive({"intent": "move", "id": "m2", "motion": {"kind": "forward", "amount": 3.0, "unit": "m"}})
    assert world.spin(lambda: world.terminal("m2") is not None, 30.0)
    s = world.terminal("m2")
    assert s["state"] == "failed" and "obstacle" in s["reason"]
    x, _, _ = world.sim.world.pose
    assert x > TenConfig().robot_radius + 0.02 and not world.sim.world.collisions


def test_rotate_primitive_closed_loop(world):
    yaw0 = world.sim.world.pose[2]
    world.directive({"intent": "move", "id": "r1", "motion": {"kind": "rotate", "direction": "left", "amount": 90, "unit": "deg"}})
    assert world.spin(lambda: world.terminal("r1") is not None, 20.0)
    assert world.terminal("r1")["state"] == "succeeded"
    assert math.degrees(_yaw_err(world.sim.world.pose[2], yaw0 + math.pi / 2)) < 2.0


def test_recovery_then_failed_with_reason_when_unreachable(world):
    cfg = world.ten.cfg
    world.goal(11.5, 2.5, 0.0)  # outside the building: optimistic at first, then walled off
    assert world.spin(lambda: world.terminal() is not None, 240.0)
    s = world.terminal()
    assert s["state"] == "failed" and "recovery attempts" in s["reason"]
    states = [st["state"] for st in world.status]
    assert states.count("recovering") >= 1
    assert world.ten.executor.driver.recovery.tries == cfg.recovery_tries
    assert not world.sim.world.collisions


def test_goal_pose_outside_the_map_fails_with_reason_and_no_motion():
    """A /goal_pose hundreds of metres away is refused at once, not chased by recovery."""
    import json as _json
    from agent.core.bus import InProcBus
    from agent.core.msgs import PoseStamped, String, Twist
    from agent.core.node import Node
    from sim.node import SimNode
    from ten.node import TaskExecutionNode
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, "demo")
    TaskExecutionNode(bus)
    n = Node("t", bus)
    st, moving = [], []
    n.create_subscription(String, "/ten/status", lambda m: st.append(_json.loads(m.data)))
    n.create_subscription(Twist, "/cmd_vel", lambda m: moving.append(abs(m.linear.x) + abs(m.angular.z) > 1e-6))
    bus.spin_until(lambda: bus.now() > 1.0, timeout=5)
    g = PoseStamped()
    g.header.frame_id = "map"
    g.pose.position.x, g.pose.position.y = 500.0, -500.0
    n.create_publisher(PoseStamped, "/goal_pose").publish(g)
    bus.spin_until(lambda: any(s.get("state") == "failed" for s in st), timeout=5)
    failed = [s for s in st if s.get("state") == "failed"]
    assert failed and "outside my map" in failed[-1]["message"]
    assert not any(moving)
    sim.close()


def test_blocked_beside_the_target_counts_as_arrived_but_not_from_afar(world):
    """The rule behind "as close as I could get": within close_enough of the object's footprint only."""
    from ten.tasks import Task
    world.spin(lambda: world.ten.pose is not None, 2.0)
    x, y, _ = world.ten.pose
    world.ten.perception.objects["near_box"] = {"id": "near_box", "label": "box", "position": [x + 0.5, y, 0.2],
                                     "size": [0.2, 0.2, 0.4]}
    world.ten.perception.objects["far_box"] = {"id": "far_box", "label": "box", "position": [x + 2.0, y, 0.2],
                                    "size": [0.2, 0.2, 0.4]}
    gap = world.ten.executor.driver.near_target(Task("n", "goto", target_id="near_box"))
    assert gap is not None and abs(gap - (0.4 - TenConfig().robot_radius)) < 0.05
    assert world.ten.executor.driver.near_target(Task("f", "goto", target_id="far_box")) is None
    assert world.ten.executor.driver.near_target(Task("p", "goto")) is None             # a pose goal has no object


@pytest.mark.parametrize("state_name, field, recoveries", [("searching", "search_recovery_tries", 0),
                                                            ("navigating", "subgoal_recovery_tries", 1)])
def test_a_blocked_subgoal_is_dropped_after_its_recoveries(world, state_name, field, recoveries):
    """Sub-goals are many: an exploration one is dropped at once (search_recovery_tries), a route one after
    subgoal_recovery_tries; the behaviour is told and the task goes on."""
    from ten.goals import GoalPose
    from ten.tasks import Task

    class Recorder:  # stands in for the search's / route's bookkeeping; only its callback is checked
        message = "working"
        progress = 0.0

        def __init__(self):
            self.done = []

        def status_extra(self):
            return {}

        def on_sub_done(self, view, kind, ok, why=""):
            self.done.append((kind, ok, why))

    world.spin(lambda: world.ten.pose is not None and world.ten.costmap is not None, 2.0)
    beh = Recorder()
    beh.state_name, beh.recovery_tries_field = state_name, field
    t = Task("b1", "search", behaviour=beh, goal=GoalPose(2.0, 2.5, 0.0, kind="pose"), sub="goto",
             state=state_name)
    world.ten.executor.task = t
    for _ in range(recoveries):
        world.ten.executor.driver.start_recovery("blocked")
        assert t.state == "recovering" and not beh.done      # first: its recoveries
    world.ten.executor.driver.start_recovery("blocked")
    assert beh.done == [("goto", False, "blocked")]          # then the sub-goal is dropped
    assert t.state == state_name and t.sub is None and world.ten.task is t   # the task itself goes on
    world.ten.executor.task = None
