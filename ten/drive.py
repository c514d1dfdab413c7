"""The TEN's driver: global (re)planning to the task's goal (a pose or an object's viewing poses), recovery,
and the goto control step (rotation shim, local controller, final approach)."""
from __future__ import annotations

import math
from typing import Callable, Protocol

import numpy as np

from agent.core.geometry import wrap
from ten.behaviour import View
from ten.config import TenConfig
from ten.controllers import make_controller
from ten.costmap import Costmap
from ten.frontiers import geodesic, reachable
from ten.goals import GoalPose, elevated, footprint, object_goal_candidates, surface_distance, way_to
from ten.map_state import MapState
from ten.perception_inputs import PerceptionIntake
from ten.planning import astar_result
from ten.primitives import approach
from ten.recovery import ProgressMonitor, Recovery
from ten.robot_state import RobotState
from ten.safety import SafetyFilter
from ten.smoothing import path_length, smooth_path
from ten.status import StatusPublisher, remaining_length
from ten.tasks import Task, TaskState

TRIED_RADIUS = 0.5  # m, after a blocked try the next viewing pose is sought at least this far from it
GOAL_KEEP = 0.10  # m, a fresh candidate this near the current goal pose keeps the current one...
NEARER = 0.05  # m, a goal this much nearer a thing on furniture than the best is kept whatever the drive
KEEP_SURFACE = 0.15  # m ...unless the best candidate is this much nearer the object's surface
KEEP_DETOUR = 0.5  # m ...or this much nearer the robot
WAY_SLACK = 4.0  # m, beyond twice the straight line the way field is not computed (ranked by straight line)
SETTLE_DIST = 0.10  # m, this near the goal pose a move the safety stop forbids ends in turning to the goal heading


class TaskLife(Protocol):
    """What the driver may do to the task it drives (the executor implements it)."""

    @property
    def task(self) -> Task | None: ...

    def finish(self, state: str, message: str) -> None: ...

    def set_state(self, state: str, message: str) -> None: ...


class Driver:
    """Plans to ``task.goal`` (or an object's viewing poses) and follows the path; owns the local controller,
    the progress monitor and the recovery sequence."""

    def __init__(self, cfg: TenConfig, clock: Callable[[], float], life: TaskLife, robot: RobotState,
                 maps: MapState, perception: PerceptionIntake, safety: SafetyFilter, status: StatusPublisher):
        self.cfg = cfg
        self._clock, self._life = clock, life
        self._robot, self._maps, self._perception = robot, maps, perception
        self._safety, self._status = safety, status
        self.controller = make_controller(cfg.controller, cfg)
        self.monitor = ProgressMonitor(cfg)
        self.recovery = Recovery(cfg)
        self.last_plan_t = -1e9  # bus time of the last (re)plan

    # ---------------------------------------------------------------- resets the executor asks for
    def reset(self, now: float) -> None:
        """A new task: fresh controller, progress and recovery."""
        self.controller.reset()
        self.monitor.reset(now)
        self.recovery.reset()

    def new_goal(self, now: float) -> None:
        """A new goal for the running task: progress and recoveries start again."""
        self.monitor.reset(now)
        self.recovery.reset()

    def resume(self, now: float) -> None:
        """Going on after a pause (a sensor fault): the controller and the progress clock restart."""
        self.controller.reset()
        self.monitor.reset(now)

    def halt(self) -> None:
        """The task ended: drop the controller's warm start."""
        self.controller.reset()

    # ---------------------------------------------------------------- what a behaviour sees
    def view(self, t: Task) -> View | None:
        cm = self._maps.ensure_costmap(self._clock())
        pose = self._robot.pose
        if cm is None or pose is None:
            return None
        return View(self._clock(), pose, self._maps.map, cm, self._perception.objects, t.sub, self._perception.rooms,
                    self._perception.camera())

    # ---------------------------------------------------------------- planning
    def _passable(self, cm: Costmap, pose) -> tuple[np.ndarray, tuple[int, int]] | None:
        """(cells the robot may drive through, its start cell) on the current costmap (None off the map)."""
        start = cm.world_to_cell(pose[0], pose[1])
        if not cm.inside(*start):
            return None
        passable = np.isfinite(cm.weights)
        r0, c0 = start
        k = int(math.ceil((self.cfg.robot_radius + 0.1) / cm.resolution))  # as plan(): escape the inflation
        sl = (slice(max(r0 - k, 0), r0 + k + 1), slice(max(c0 - k, 0), c0 + k + 1))
        passable[sl] |= cm.dist[sl] > 0
        return passable, start

    def _reachable(self, cm: Costmap, pose) -> np.ndarray | None:
        """Cells the robot can drive to from its pose on the current costmap (None off the map)."""
        p = self._passable(cm, pose)
        return None if p is None else reachable(*p)

    def _way_field(self, cm: Costmap, pose, obj: dict) -> np.ndarray | None:
        """m of driving from the robot to each cell, out to a bound that covers every detour worth ranking
        the object's standoff poses by (twice the straight line to its far side, plus 4 m)."""
        p = self._passable(cm, pose)
        if p is None:
            return None
        c, half, _ = footprint(obj)
        line = math.hypot(c[0] - pose[0], c[1] - pose[1]) + float(np.linalg.norm(half))
        return geodesic(p[0], p[1], cm.resolution, max_dist=2.0 * line + WAY_SLACK)

    @staticmethod
    def _about_as_good(prev: GoalPose, best: GoalPose, obj: dict, pose, cm: Costmap | None = None,
                       way: np.ndarray | None = None) -> bool:
        """True when ``prev`` is within KEEP_SURFACE of ``best``'s nearness to the object and KEEP_DETOUR of its
        way from the robot (the geodesic ``way`` field on ``cm`` when given): not worth switching for."""
        robot = np.asarray(pose[:2], float)

        def far(g: GoalPose) -> float:
            return way_to(cm, way, robot, g) if cm is not None else math.hypot(g.x - pose[0], g.y - pose[1])

        # (a tighter keep for things on furniture, to walk round to a nearer side, switched lab-medium-03's goal
        # onto a bench top the lidar saw as free under it: the robot stuck at the bench's corner)
        near_prev, near_best = surface_distance(obj, prev.x, prev.y), surface_distance(obj, best.x, best.y)
        if elevated(obj) and near_prev + NEARER <= near_best:
            return True  # a thing on furniture is scored at its support's nearest side: not for a shorter drive
        return near_prev <= near_best + KEEP_SURFACE and far(prev) <= far(best) + KEEP_DETOUR

    def _choose_goals(self, t: Task, cands: list[GoalPose], obj: dict, pose, cm: Costmap | None = None,
                      way: np.ndarray | None = None) -> list[GoalPose]:
        """The candidates in the order to try: spots that stayed blocked last (TRIED_RADIUS), and the pose
        already driven to first while it is about as good as the best (re-ranking from each new robot
        position would make the goal dither between equally good spots)."""
        tried = [(x, y) for tid, x, y in t.tried_goals if tid == t.target_id]
        fresh = [g for g in cands if all(math.hypot(g.x - x, g.y - y) >= TRIED_RADIUS for x, y in tried)]
        if not fresh:
            return cands[:5]  # a blocked spot is tried again only when nothing else is left
        prev = t.goal
        if prev is not None and prev.kind in ("standoff", "viewpoint"):
            same = [g for g in fresh if g.kind == prev.kind and math.hypot(g.x - prev.x, g.y - prev.y) < GOAL_KEEP]
            if same and self._about_as_good(prev, fresh[0], obj, pose, cm, way):
                fresh = [prev] + [g for g in fresh if g not in same]
        return fresh[:5]

    def goal_desc(self, t: Task) -> str:
        """How a status names the goal: "the <label>" of the target object, else "the goal pose"."""
        if t.target_id:
            o = self._perception.objects.get(t.target_id, {})
            return f"the {o.get('label') or o.get('category') or t.target_id}"
        return "the goal pose"

    def plan(self) -> None:
        """(Re)plan the global path for the current task's goal; may fail the task."""
        t = self._life.task
        pose = self._robot.pose
        now = self._clock()
        cm = self._maps.ensure_costmap(now, force=True)
        self.last_plan_t = now
        if t is None or pose is None or cm is None:
            return  # wait for odometry and the first scan
        objects = self._perception.objects
        if t.target_id and t.behaviour is None:
            obj = objects.get(t.target_id)
            if obj is None:
                self._life.finish("failed", f"object {t.target_id!r} is no longer known")
                return
            try:
                others = [o for oid, o in objects.items() if oid != t.target_id]
                way = self._way_field(cm, pose, obj)
                # a thing on furniture: its support's nearest side decides the first goal; a re-plan keeps that
                # goal while it is still on the nearest side (else a shorter drive round to the far side won:
                # unseen-gen101-easy-02), and ranks as any viewpoint once it is not (a tier ranking of every
                # re-plan drove nav-apartment-medium-15 to a nearest side it could not reach, and switched
                # lab-medium-03's goal onto a bench top the lidar saw as free); after a blocked try the seen side
                # may win again
                side = not any(tid == t.target_id for tid, _, _ in t.tried_goals)
                free = self._reachable(cm, pose)

                def ranked(nearest_side: bool) -> list[GoalPose]:
                    return object_goal_candidates(obj, cm, pose, self.cfg, limit=40, reachable=free, others=others,
                                                  path_dist=way, rooms=self._perception.rooms,
                                                  nearest_side=nearest_side)

                cands = ranked(side)
                prev = t.goal
                if side and prev is not None and elevated(obj) and not any(
                        math.hypot(g.x - prev.x, g.y - prev.y) < GOAL_KEEP for g in cands):
                    cands = ranked(False)
                candidates = self._choose_goals(t, cands, obj, pose, cm, way)
            except ValueError as e:
                self._life.finish("failed", str(e))
                return
            if not candidates:
                self._life.finish("failed", f"there is no free spot from which I can see {self.goal_desc(t)}")
                return
        elif t.goal is None:
            return  # a behaviour task between sub-goals
        else:
            candidates = [t.goal]
        start = cm.world_to_cell(pose[0], pose[1])
        if not cm.inside(*start):
            self._life.finish("failed", "I am outside my map")
            return
        w, labels = cm.weights, None
        if not np.isfinite(w[start]):  # starting inside the inflated zone: let it escape
            w = w.copy()
            r0, c0 = start
            k = int(math.ceil((self.cfg.robot_radius + 0.1) / cm.resolution))
            sl = (slice(max(r0 - k, 0), r0 + k + 1), slice(max(c0 - k, 0), c0 + k + 1))
            blk = w[sl]
            blk[~np.isfinite(blk) & (cm.dist[sl] > 0)] = 50.0
        reasons = []
        for g in candidates:
            gc = cm.world_to_cell(g.x, g.y)
            if not cm.inside(*gc):
                reasons.append("the goal is outside my map")
                continue
            if not np.isfinite(w[gc]):
                reasons.append("the goal is inside or too close to an obstacle")
                continue
            cap = self.cfg.max_expansions or w.size
            res = astar_result(w, start, gc, max_expansions=cap, labels=labels)
            if res.status == "unreachable" and res.expanded and labels is None and w is cm.weights:
                labels = cm.labels()  # one search found a closed region: rule out the other candidates in it at once
            if res.path is not None:
                if t.goal is None:
                    self.monitor.reset(self._clock())  # the first path: progress is measured from here
                t.goal = g
                t.path = smooth_path(cm, res.path, use_shortcut=self.cfg.shortcut)
                t.path[-1] = (g.x, g.y)
                if t.initial_len <= 0:
                    t.initial_len = max(path_length(t.path), 1e-3)
                self._status.plan(t.path, g)
                if t.state in (TaskState.PLANNING, TaskState.RECOVERING):
                    self._life.set_state(t.behaviour.state_name if t.behaviour else TaskState.NAVIGATING,
                                         "following the path")
                return
            reasons.append(res.reason)
        t.path = None
        if t.behaviour is not None:
            self.sub_failed(t, reasons[0] if reasons else "no goal")
            return
        self.start_recovery(f"no path ({reasons[0] if reasons else 'no goal'})")

    def replan(self, now: float) -> None:
        """Plan again after the robot moved on its own (a look-around, a recovery): progress counts from now."""
        self.plan()
        self.monitor.reset(now)

    # ---------------------------------------------------------------- recovery
    def start_recovery(self, cause: str) -> None:
        """Begin the next recovery of the running task (or drop a behaviour's sub-goal, or fail)."""
        t = self._life.task
        if t is None:
            return
        pose = self._robot.pose
        back_ok = self._safety.obstacle_ahead(-0.1) is None
        # each behaviour names its own budget (exploration sub-goals are cheap to drop, route ones less so)
        tries = getattr(self.cfg, getattr(t.behaviour, "recovery_tries_field", "subgoal_recovery_tries"))
        stuck_at = t.sub_failed_at
        if stuck_at is not None and pose is not None and math.dist(pose[:2], stuck_at) < 0.3:
            tries = max(tries, 1)  # the last sub-goal failed right here too: the robot itself is stuck, recover
        if t.behaviour is None:
            near = self.near_target(t)
            if near is not None:  # blocked on the last stretch, already beside the object: that is arriving
                self._life.finish("succeeded", f"I'm at {self.goal_desc(t)}, {near:.2f} m from it: as close as I "
                                               f"could get (the last stretch stayed {cause})")
                return
            if t.target_id and t.goal is not None and t.goal.kind in ("standoff", "viewpoint"):
                t.tried_goals.append((t.target_id, t.goal.x, t.goal.y))  # the re-plan after recovery looks elsewhere
        if t.behaviour is not None and self.recovery.tries >= tries:
            # an exploration / route sub-goal is one of many: drop it (the behaviour blacklists it and picks
            # another) rather than spend three recoveries on it
            self.sub_failed(t, cause)
            return
        if not self.recovery.start(cause, back_ok):
            if t.behaviour is not None:
                self.sub_failed(t, cause)
                return
            self._life.finish("failed", self.recovery.give_up_reason(self.goal_desc(t)) + f" [{cause}]")
            return
        self.controller.reset()
        self._life.set_state(TaskState.RECOVERING,
                             f"recovery {self.recovery.tries}/{self.cfg.recovery_tries}: {cause}")

    def step_recovery(self, t: Task, now: float) -> tuple[float, float]:
        """One control cycle of a recovering task: the next recovery primitive, then a re-plan."""
        if t.behaviour is not None and (t.goal is None or t.sub != "goto"):
            t.state = t.behaviour.state_name  # the sub-goal was dropped: back to the behaviour
            self.recovery.reset()
            return 0.0, 0.0
        if not self.recovery.queue:
            self.replan(now)
            return 0.0, 0.0
        prim = self.recovery.queue[0]
        v, w, done = prim.step(self._robot.odom_pose)
        if done or (prim.kind == "drive" and self._safety.obstacle_ahead(v) is not None):
            self.recovery.queue.pop(0)
        return v, w

    def near_target(self, t: Task) -> float | None:
        """Gap (m) between the robot and its target object's footprint when within ``close_enough``, else None."""
        obj = self._perception.objects.get(t.target_id) if t.target_id else None
        pose = self._robot.pose
        if obj is None or pose is None:
            return None
        try:
            gap = surface_distance(obj, pose[0], pose[1]) - self.cfg.robot_radius
        except ValueError:
            return None
        return gap if gap <= self.cfg.close_enough else None

    def sub_failed(self, t: Task, why: str) -> None:
        """A behaviour's goto sub-goal cannot be reached: tell the behaviour instead of failing the task."""
        t.sub, t.path, t.goal = None, None, None
        self.recovery.reset()
        pose = self._robot.pose
        if pose is not None:
            t.sub_failed_at = (pose[0], pose[1])
        if t.state == TaskState.RECOVERING:
            t.state = t.behaviour.state_name
        v = self.view(t)
        if v is not None:
            t.behaviour.on_sub_done(v, "goto", False, why)

    # ---------------------------------------------------------------- the goto step
    def step_goto(self, t: Task, now: float) -> tuple[float, float]:
        """One control cycle towards ``t.goal`` along ``t.path`` (re-planning, TEB, final approach)."""
        if t.path is None or t.goal is None:
            if now - self.last_plan_t > 0.5:
                self.plan()
            return 0.0, 0.0
        pose = self._robot.pose
        near_goal = t.goal is not None and math.hypot(t.goal.x - pose[0], t.goal.y - pose[1]) < self.cfg.approach_dist
        if now - self.last_plan_t >= self.cfg.replan_period and not near_goal:
            self.plan()
            if self._life.task is not t or t.path is None or t.state not in (TaskState.NAVIGATING,
                                                                               TaskState.SEARCHING):
                return 0.0, 0.0
        pose = self._robot.pose
        g = t.goal
        dist = math.hypot(g.x - pose[0], g.y - pose[1])
        remaining = remaining_length(t, pose)
        if t.behaviour is not None and dist < self.cfg.subgoal_tolerance:
            t.sub, t.path = None, None
            t.behaviour.on_sub_done(self.view(t), "goto", True)
            return 0.0, 0.0
        if dist < self.cfg.approach_dist:
            v, w, done = approach(pose, (g.x, g.y, g.yaw), self.cfg)
            if not done and dist < SETTLE_DIST and v != 0.0 and self._safety.obstacle_ahead(v) is not None:
                # the last centimetres run into the safety margin: settle the heading where the robot is
                v, w, done = approach(pose, (pose[0], pose[1], g.yaw), self.cfg)
            if done:
                if g.kind == "approach":
                    self._life.finish("succeeded", f"I'm as close to {self.goal_desc(t)} as I could get: I found "
                                                   f"no spot with a clear view of it")
                else:
                    self._life.finish("succeeded", "arrived")
                return 0.0, 0.0
        else:
            cm = self._maps.ensure_costmap(now)
            ahead = t.path[min(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)) + 6, len(t.path) - 1)]
            err = wrap(math.atan2(ahead[1] - pose[1], ahead[0] - pose[0]) - pose[2])
            if abs(err) > 1.0:  # face the path first (rotation shim)
                v, w = 0.0, max(-1.5, min(1.5, 2.0 * err))
            else:
                res = self.controller.plan(pose, self._robot.odom_vel, t.path, cm, goal_yaw=g.yaw)
                v, w = res.v, res.w
                if not res.feasible:
                    v = 0.0
                    self.plan()
        problem = self.monitor.update(now, remaining, w, pose[:2])  # covering ground counts as progress too
        if problem:
            self.start_recovery(problem)
            return 0.0, 0.0
        return v, w
