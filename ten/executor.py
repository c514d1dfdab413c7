"""The TEN's goal executor: the life of the running task (start, preempt, finish, sequence steps), the
control step that dispatches it (motion primitive, look-around, behaviour, goto) and what stops it
(e-stop, lost sensors).

Search (find / navigate to an unseen object) and route directions run as behaviours (:mod:`ten.search`,
:mod:`ten.route`) that ask for sub-steps: rotate in place, drive a distance, go to a pose, or hand over a
found object.
"""
from __future__ import annotations

import logging
import math
from typing import Callable

from ten.behaviour import Action
from ten.config import TenConfig
from ten.drive import Driver
from ten.health import SensorWatch
from ten.map_state import MapState
from ten.perception_inputs import PerceptionIntake
from ten.primitives import Primitive
from ten.robot_state import RobotState
from ten.room_order import CameraCoverage
from ten.route import PlanError, RouteBehaviour
from ten.safety import CommandOutput, SafetyFilter
from ten.search import SearchBehaviour
from ten.status import StatusPublisher
from ten.tasks import Task, TaskKind, TaskState, task_from_directive


class TaskExecutor:
    """Runs one task at a time; the driver plans and follows its paths."""

    def __init__(self, cfg: TenConfig, clock: Callable[[], float], log: logging.Logger, robot: RobotState,
                 maps: MapState, perception: PerceptionIntake, safety: SafetyFilter, cmd: CommandOutput,
                 status: StatusPublisher, health: SensorWatch):
        self.cfg = cfg
        self._clock, self._log = clock, log
        self._robot, self._perception = robot, perception
        self._safety, self._cmd, self._status, self._health = safety, cmd, status, health
        self.task: Task | None = None  # the task being carried out
        self.driver = Driver(cfg, clock, self, robot, maps, perception, safety, status)
        self.coverage = CameraCoverage()  # floor the camera covered during searches: later errand steps reuse it

    # ================================================================ task life
    def task_from_directive(self, d: dict, tid: str) -> Task:
        return task_from_directive(d, tid, self._perception.objects, self.cfg)

    def start(self, task: Task) -> None:
        """Make ``task`` the running one (preempting any other); refused ones end at once."""
        if self.task is not None:
            self.finish(TaskState.CANCELED, f"preempted by {task.id}")
        if self._safety.estop:
            self.task = task
            self.finish(TaskState.CANCELED, "emergency stop is active")
            return
        if task.kind == TaskKind.INVALID:
            self.task = task
            self.finish(TaskState.FAILED, task.reason or "invalid directive")
            return
        if task.kind in (TaskKind.SEARCH, TaskKind.ROUTE):
            try:
                task.behaviour = (SearchBehaviour(task.target, self.cfg, self._clock(), task.target_id,
                                                  coverage=self.coverage)
                                  if task.kind == TaskKind.SEARCH else RouteBehaviour(task.plan, self.cfg))
            except (PlanError, ValueError) as e:
                self.task = task
                self.finish(TaskState.FAILED, str(e))
                return
        self.task = task
        self.driver.reset(self._clock())
        if task.behaviour is not None:
            task.state = task.behaviour.state_name
            self._status.for_task(task, task.state, task.behaviour.message)
        elif task.kind == TaskKind.MOVE:
            self.set_state(task.primitive.state_name, "started")
        else:
            self.set_state(TaskState.PLANNING, "planning a path")
            self.driver.plan()

    def finish(self, state: str, message: str) -> None:
        """End the running task in ``state`` (a success with sequence steps left starts the next step)."""
        t = self.task
        if t is None:
            return
        if state == TaskState.SUCCEEDED and t.steps:
            nxt = self.task_from_directive(t.steps[0], t.id)
            nxt.steps, nxt.handle = t.steps[1:], t.handle
            self._status.for_task(t, TaskState.NAVIGATING, f"step done: {message}")
            self.task = None
            self.start(nxt)
            return
        self.task = None
        self.driver.halt()
        self._cmd.send(0.0, 0.0)
        self._status.for_task(t, state, message, reason=message if state == TaskState.FAILED else None)
        if t.handle is not None and t.handle.active:
            if state == TaskState.SUCCEEDED:
                t.handle.succeed({"pose": list(self._robot.pose or (0, 0, 0))})
            elif state == TaskState.FAILED:
                t.handle.abort(message)
            else:
                t.handle.canceled({"reason": message})

    def set_state(self, state: str, message: str) -> None:
        """The running task's new state; reported when it changed or there is something to say."""
        t = self.task
        if t is None:
            return
        changed = state != t.state
        t.state = state
        if changed or message:
            self._status.for_task(t, t.state, message)

    def stop(self) -> None:
        """A stop directive: cancel the running task and hold the robot."""
        if self.task is not None:
            self.finish(TaskState.CANCELED, "stopped by request")
        self._cmd.send(0.0, 0.0)

    def estop(self, on: bool) -> None:
        """/estop: pressed cancels the task and holds zero; released says so."""
        if on and not self._safety.estop:
            self._safety.estop = True
            self._cmd.send(0.0, 0.0)
            if self.task is not None:
                self.finish(TaskState.CANCELED, "emergency stop")
            self._status.publish("idle", None, "emergency stop active")
        elif not on and self._safety.estop:
            self._safety.estop = False
            self._status.publish("idle", None, "emergency stop released")

    def cancel_action(self, handle) -> None:
        """An action client cancels its goal."""
        if self.task is not None and self.task.handle is handle:
            self.finish(TaskState.CANCELED, "canceled by the client")
        else:
            handle.canceled()

    def request_scan(self, oid: str) -> None:
        """The VLMNode saw the goal object's position jump (thesis §3.8.2): look around in place once,
        then re-plan to its refreshed estimate, instead of committing to the jumpy one."""
        t = self.task
        if (t is None or t.kind != TaskKind.GOTO or t.behaviour is not None or t.target_id != oid
                or t.state not in (TaskState.PLANNING, TaskState.NAVIGATING) or oid in t.scanned
                or t.scan is not None):
            return
        t.scanned.add(oid)
        t.scan = Primitive("rotate", 2 * math.pi, self.cfg)
        label = self._perception.label(oid)
        self.set_state(TaskState.ROTATING, f"the {label}'s position looked unstable; looking around before going on")

    def searching(self) -> SearchBehaviour | None:
        """The running search, if any (it takes /vlm/detections)."""
        b = self.task.behaviour if self.task is not None else None
        return b if isinstance(b, SearchBehaviour) else None

    # ================================================================ control
    def control(self, now: float) -> None:
        """One control cycle: sensor watch, the task's step, /cmd_vel, the periodic status."""
        self._check_sensors(now)
        t = self.task
        v = w = 0.0
        try:
            if t is not None and t.state.active and self._robot.odom_pose is not None and self._health.fault is None:
                v, w = self._step(t, now)
        except Exception as e:  # never crash the node: stop and fail the task
            self._log.exception("control step failed")
            self.finish(TaskState.FAILED, f"internal error in the controller: {e}")
            v = w = 0.0
        self._safety.on_command(now)
        self._cmd.send(v, w)
        if self.task is not None and now - self._status.last_t >= self.cfg.status_period:
            self._status.for_task(self.task, self.task.state, "")

    def _check_sensors(self, now: float) -> None:
        """A lost sensor holds the robot and pauses the task (``SensorWatch``); the task goes on when every
        sensor is back and fails when the loss lasts ``fault_fail_after``."""
        t = self.task
        ev = self._health.check(now, self._safety.last_scan_t, self._safety.last_odom_t, self._robot.last_tf_t,
                                t is not None)
        if ev is None:
            return
        if ev.kind == "lost":
            self._log.warning("%s: stopping", ev.message)
            if t is not None:
                self._status.for_task(t, t.state, f"{ev.message}: stopped")
            else:
                self._status.publish("idle", None, f"{ev.message}: stopped")
        elif ev.kind == "fail":
            self.finish(TaskState.FAILED, ev.message)
        else:
            self._log.warning("%s is back", ev.message)
            if t is not None:  # the paused task goes on from where it is
                self.driver.resume(now)
                self._status.for_task(t, t.state, f"{ev.message} is back: going on")
            else:
                self._status.publish("idle", None, f"{ev.message} is back: ready")

    def _step(self, t: Task, now: float) -> tuple[float, float]:
        if t.state == TaskState.RECOVERING:
            return self.driver.step_recovery(t, now)
        if t.behaviour is not None:
            return self._step_behaviour(t, now)
        if t.kind == TaskKind.MOVE:
            return self._step_primitive(t, now)
        if t.scan is not None:
            return self._step_lookaround(t, now)
        return self.driver.step_goto(t, now)

    def _step_primitive(self, t: Task, now: float) -> tuple[float, float]:
        v, w, done = t.primitive.step(self._robot.odom_pose)
        if done:
            if t.behaviour is not None:
                t.sub, t.primitive = None, None
                view = self.driver.view(t)
                if view is not None:
                    t.behaviour.on_sub_done(view, "primitive", True)
            else:
                self.finish(TaskState.SUCCEEDED, "motion done")
            return 0.0, 0.0
        if v != 0.0 and self._safety.obstacle_ahead(v) is not None:
            t.blocked_since = t.blocked_since if t.blocked_since is not None else now
            if now - t.blocked_since > 3.0:
                if t.behaviour is not None:
                    t.sub, t.primitive, t.blocked_since = None, None, None
                    t.behaviour.on_sub_done(self.driver.view(t), "primitive", False, "an obstacle blocks the motion")
                    return 0.0, 0.0
                self.finish(TaskState.FAILED, "an obstacle blocks the motion")
                return 0.0, 0.0
        else:
            t.blocked_since = None
        return v, w

    def _step_lookaround(self, t: Task, now: float) -> tuple[float, float]:
        """One control cycle of the look-around asked for by /vlm/request_scan; re-plans when done."""
        v, w, done = t.scan.step(self._robot.odom_pose)
        if done:
            t.scan = None
            self.set_state(TaskState.PLANNING, "looked around; planning to the refreshed position")
            self.driver.replan(now)
            return 0.0, 0.0
        return v, w

    def _step_behaviour(self, t: Task, now: float) -> tuple[float, float]:
        """Ask the behaviour what to do, then run its current sub-step (primitive or goto)."""
        view = self.driver.view(t)
        if view is None:
            return 0.0, 0.0
        act = t.behaviour.tick(view)
        if act is not None and self._apply(t, act, now):
            return 0.0, 0.0
        if self.task is not t:
            return 0.0, 0.0
        if t.sub == "primitive":
            return self._step_primitive(t, now)
        if t.sub == "goto":
            return self.driver.step_goto(t, now)
        return 0.0, 0.0

    def _apply(self, t: Task, act: Action, now: float) -> bool:
        """Carry out a behaviour's request; True when this cycle should command zero velocity."""
        msg = act.message or t.behaviour.message
        if act.kind == "succeed":
            self.finish(TaskState.SUCCEEDED, msg)
            return True
        if act.kind == "fail":
            self.finish(TaskState.FAILED, msg)
            return True
        if act.kind == "found":
            t.kind, t.target_id, t.behaviour, t.sub = TaskKind.GOTO, act.target_id, None, None
            t.goal, t.path, t.primitive, t.initial_len = None, None, None, 0.0
            o = self._perception.objects.get(act.target_id, {})
            self.set_state(TaskState.PLANNING, f"found the {o.get('label') or act.target_id}; going there")
            self.driver.new_goal(now)  # progress toward the object starts now, not with the search
            self.driver.plan()
            return True
        if act.kind == "wait":
            t.sub, t.path, t.primitive = None, None, None
            return True
        if act.kind in ("rotate", "drive"):
            t.primitive = Primitive(act.kind, float(act.amount), self.cfg)
            t.sub, t.path = "primitive", None
        elif act.kind == "goto" and act.goal is not None:
            t.goal, t.sub, t.initial_len = act.goal, "goto", 0.0
            self.driver.new_goal(now)
            self.driver.plan()
        else:
            raise ValueError(f"unknown behaviour action {act.kind!r}")
        if msg and msg != t.last_message:
            t.last_message = msg
            self._status.for_task(t, t.state, msg)
        return False
