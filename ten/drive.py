"""TEN driving: costmap upkeep, global (re)planning to the task's goal, recovery, and the goto control step."""
from __future__ import annotations

import math

import numpy as np

from ten.behaviour import View
from ten.costmap import Costmap
from ten.frontiers import reachable
from ten.goals import GoalPose, object_goal_candidates, surface_distance
from ten.planning import astar_result
from agent.core.geometry import wrap
from ten.primitives import approach
from ten.smoothing import path_length, smooth_path
from ten.status import remaining_length
from ten.tasks import Task

TRIED_RADIUS = 0.5  # m, after a blocked try the next viewing pose is sought at least this far from it
GOAL_KEEP = 0.10  # m, a fresh candidate this near the current goal pose keeps the current one...
KEEP_SURFACE = 0.15  # m ...unless the best candidate is this much nearer the object's surface
KEEP_DETOUR = 0.5  # m ...or this much nearer the robot
SETTLE_DIST = 0.10  # m, this near the goal pose a move the safety stop forbids ends in turning to the goal heading


class Driving:
    """Mixin of the TaskExecutionNode: plan to ``task.goal`` (or an object's viewing poses) and follow the path."""

    def _ensure_costmap(self, force: bool = False) -> Costmap | None:
        m = self.map
        if m is None:
            return None
        now = self.now()
        if self.costmap is not None and (id(m), m.version) == self._cm_version:
            return self.costmap  # nothing new since the last build
        if force or self.costmap is None or now - self._cm_t >= self.cfg.costmap_period:
            self.costmap = self._cm_builder.build(m.occupied(), m.resolution, m.origin, m.unknown())
            self._cm_version, self._cm_t = (id(m), m.version), now
        return self.costmap

    def _reachable(self, cm: Costmap, pose) -> np.ndarray | None:
        """Cells the robot can drive to from its pose on the current costmap (None off the map)."""
        start = cm.world_to_cell(pose[0], pose[1])
        if not cm.inside(*start):
            return None
        passable = np.isfinite(cm.weights)
        r0, c0 = start
        k = int(math.ceil((self.cfg.robot_radius + 0.1) / cm.resolution))  # as _plan: escape the inflation
        sl = (slice(max(r0 - k, 0), r0 + k + 1), slice(max(c0 - k, 0), c0 + k + 1))
        passable[sl] |= cm.dist[sl] > 0
        return reachable(passable, start)

    @staticmethod
    def _about_as_good(prev: GoalPose, best: GoalPose, obj: dict, pose) -> bool:
        """True when ``prev`` is within KEEP_SURFACE of ``best``'s nearness to the object and KEEP_DETOUR of its
        distance from the robot: not worth switching for."""
        def far(g: GoalPose) -> float:
            return math.hypot(g.x - pose[0], g.y - pose[1])

        return (surface_distance(obj, prev.x, prev.y) <= surface_distance(obj, best.x, best.y) + KEEP_SURFACE
                and far(prev) <= far(best) + KEEP_DETOUR)

    def _choose_goals(self, t: Task, cands: list[GoalPose], obj: dict, pose) -> list[GoalPose]:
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
            if same and self._about_as_good(prev, fresh[0], obj, pose):
                fresh = [prev] + [g for g in fresh if g not in same]
        return fresh[:5]

    def _goal_desc(self, t: Task) -> str:
        if t.target_id:
            o = self.objects.get(t.target_id, {})
            return f"the {o.get('label') or o.get('category') or t.target_id}"
        return "the goal pose"

    def _plan(self) -> None:
        """(Re)plan the global path for the current goto task; may fail the task."""
        t = self.task
        pose = self.pose
        cm = self._ensure_costmap(force=True)
        self._last_plan_t = self.now()
        if t is None or pose is None or cm is None:
            return  # wait for odometry and the first scan
        if t.target_id and t.behaviour is None:
            obj = self.objects.get(t.target_id)
            if obj is None:
                self._finish("failed", f"object {t.target_id!r} is no longer known")
                return
            try:
                others = [o for oid, o in self.objects.items() if oid != t.target_id]
                cands = object_goal_candidates(obj, cm, pose, self.cfg, limit=40,
                                               reachable=self._reachable(cm, pose), others=others)
                t.candidates = self._choose_goals(t, cands, obj, pose)
            except ValueError as e:
                self._finish("failed", str(e))
                return
            if not t.candidates:
                self._finish("failed", f"there is no free spot from which I can see {self._goal_desc(t)}")
                return
        elif t.goal is None:
            return  # a behaviour task between sub-goals
        else:
            t.candidates = [t.goal]
        start = cm.world_to_cell(pose[0], pose[1])
        if not cm.inside(*start):
            self._finish("failed", "I am outside my map")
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
        for g in t.candidates:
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
                    self.monitor.reset(self.now())  # the first path: progress is measured from here
                t.goal = g
                t.path = smooth_path(cm, res.path, use_shortcut=self.cfg.shortcut)
                t.path[-1] = (g.x, g.y)
                if t.initial_len <= 0:
                    t.initial_len = max(path_length(t.path), 1e-3)
                self._publish_plan(t.path, g)
                if t.state in ("planning", "recovering"):
                    self._set_state(t.behaviour.state_name if t.behaviour else "navigating", "following the path")
                return
            reasons.append(res.reason)
        t.path = None
        if t.behaviour is not None:
            self._sub_failed(t, reasons[0] if reasons else "no goal")
            return
        self._start_recovery(f"no path ({reasons[0] if reasons else 'no goal'})")

    def _start_recovery(self, cause: str) -> None:
        t = self.task
        if t is None:
            return
        back_ok = self.safety.obstacle_ahead(-0.1) is None
        # each behaviour names its own budget (exploration sub-goals are cheap to drop, route ones less so)
        tries = getattr(self.cfg, getattr(t.behaviour, "recovery_tries_field", "subgoal_recovery_tries"))
        stuck_at = t.sub_failed_at
        if stuck_at is not None and self.pose is not None and math.dist(self.pose[:2], stuck_at) < 0.3:
            tries = max(tries, 1)  # the last sub-goal failed right here too: the robot itself is stuck, recover
        if t.behaviour is None:
            near = self._near_target(t)
            if near is not None:  # blocked on the last stretch, already beside the object: that is arriving
                self._finish("succeeded", f"I'm at {self._goal_desc(t)}, {near:.2f} m from it: as close as I "
                                          f"could get (the last stretch stayed {cause})")
                return
            if t.target_id and t.goal is not None and t.goal.kind in ("standoff", "viewpoint"):
                t.tried_goals.append((t.target_id, t.goal.x, t.goal.y))  # the re-plan after recovery looks elsewhere
        if t.behaviour is not None and self.recovery.tries >= tries:
            # an exploration / route sub-goal is one of many: drop it (the behaviour blacklists it and picks
            # another) rather than spend three recoveries on it
            self._sub_failed(t, cause)
            return
        if not self.recovery.start(cause, back_ok):
            if t.behaviour is not None:
                self._sub_failed(t, cause)
                return
            self._finish("failed", self.recovery.give_up_reason(self._goal_desc(t)) + f" [{cause}]")
            return
        self.controller.reset()
        self._set_state("recovering", f"recovery {self.recovery.tries}/{self.cfg.recovery_tries}: {cause}")


    def _near_target(self, t: Task) -> float | None:
        """Gap (m) between the robot and its target object's footprint when within ``close_enough``, else None."""
        obj = self.objects.get(t.target_id) if t.target_id else None
        if obj is None or self.pose is None:
            return None
        try:
            gap = surface_distance(obj, self.pose[0], self.pose[1]) - self.cfg.robot_radius
        except ValueError:
            return None
        return gap if gap <= self.cfg.close_enough else None

    def _view(self, t: Task) -> View | None:
        cm = self._ensure_costmap()
        if cm is None or self.pose is None:
            return None
        return View(self.now(), self.pose, self.map, cm, self.objects, t.sub, self.rooms)

    def _sub_failed(self, t: Task, why: str) -> None:
        """A behaviour's goto sub-goal cannot be reached: tell the behaviour instead of failing the task."""
        t.sub, t.path, t.goal = None, None, None
        self.recovery.reset()
        if self.pose is not None:
            t.sub_failed_at = (self.pose[0], self.pose[1])
        if t.state == "recovering":
            t.state = t.behaviour.state_name
        v = self._view(t)
        if v is not None:
            t.behaviour.on_sub_done(v, "goto", False, why)

    def _step_goto(self, t: Task, now: float) -> tuple[float, float]:
        """One control cycle towards ``t.goal`` along ``t.path`` (re-planning, TEB, final approach)."""
        if t.path is None or t.goal is None:
            if now - self._last_plan_t > 0.5:
                self._plan()
            return 0.0, 0.0
        near_goal = t.goal is not None and math.hypot(t.goal.x - self.pose[0], t.goal.y - self.pose[1]) < self.cfg.approach_dist
        if now - self._last_plan_t >= self.cfg.replan_period and not near_goal:
            self._plan()
            if self.task is not t or t.path is None or t.state not in ("navigating", "searching"):
                return 0.0, 0.0
        pose = self.pose
        g = t.goal
        dist = math.hypot(g.x - pose[0], g.y - pose[1])
        remaining = remaining_length(t, pose)
        if t.behaviour is not None and dist < self.cfg.subgoal_tolerance:
            t.sub, t.path = None, None
            t.behaviour.on_sub_done(self._view(t), "goto", True)
            return 0.0, 0.0
        if dist < self.cfg.approach_dist:
            v, w, done = approach(pose, (g.x, g.y, g.yaw), self.cfg)
            if not done and dist < SETTLE_DIST and v != 0.0 and self.safety.obstacle_ahead(v) is not None:
                # the last centimetres run into the safety margin: settle the heading where the robot is
                v, w, done = approach(pose, (pose[0], pose[1], g.yaw), self.cfg)
            if done:
                if g.kind == "approach":
                    self._finish("succeeded", f"I'm as close to {self._goal_desc(t)} as I could get: I found no "
                                              f"spot with a clear view of it")
                else:
                    self._finish("succeeded", "arrived")
                return 0.0, 0.0
        else:
            cm = self._ensure_costmap()
            ahead = t.path[min(np.argmin(np.linalg.norm(t.path - pose[:2], axis=1)) + 6, len(t.path) - 1)]
            err = wrap(math.atan2(ahead[1] - pose[1], ahead[0] - pose[0]) - pose[2])
            if abs(err) > 1.0:  # face the path first (rotation shim)
                v, w = 0.0, max(-1.5, min(1.5, 2.0 * err))
            else:
                res = self.controller.plan(pose, self.odom_vel, t.path, cm, goal_yaw=g.yaw)
                v, w = res.v, res.w
                if not res.feasible:
                    v = 0.0
                    self._plan()
        problem = self.monitor.update(now, remaining, w, pose[:2])  # covering ground counts as progress too
        if problem:
            self._start_recovery(problem)
            return 0.0, 0.0
        return v, w
