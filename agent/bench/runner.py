"""Run one episode through the real system (`nacbot chat` semantics) and score it.

Ground truth (the world's true pose, collisions, the scene's geometry) is read
only here, for scoring; the robot's nodes never see it.
"""
from __future__ import annotations

import logging
import math
import re
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from agent.bench.episodes import Episode
from agent.bench.metrics import NavScorer, angle_diff
from agent.core.msgs import String
from agent.core.node import Node
from agent.core.payloads import Collision, PayloadError, SimPose, Status, decode_dict


@dataclass
class RunOptions:
    controller: str | None = None      # TEN local planner override
    wall_timeout: float = 900.0        # s wall per episode, a safety net
    perception: str = "oracle"
    llm: str = "learned"
    reuse_world: bool = True           # one SAPIEN world per scene per process, teleported per episode
    ten_overrides: dict = field(default_factory=dict)
    vlm_overrides: dict = field(default_factory=dict)
    llm_overrides: dict = field(default_factory=dict)


class Tracker(Node):
    """Collects the ground-truth trajectory, collisions and TEN outcomes of an episode."""

    def __init__(self, bus: Any):
        super().__init__("bench_tracker", bus)
        self.traj: list[tuple[float, float, float, float]] = []
        self.collisions: list[dict] = []
        self.stops: list[tuple[float, float, float, float]] = []
        self.goal_poses: list[list[float]] = []
        self.states: list[str] = []
        self._last_state: dict[str, str] = {}
        self.create_subscription(String, "/sim/pose", self._on_pose)
        self.create_subscription(String, "/sim/collisions", self._on_collision)
        self.create_subscription(String, "/ten/status", self._on_status)

    def _on_pose(self, msg: String) -> None:
        try:
            d = decode_dict(SimPose, msg.data)
        except PayloadError as e:  # a scoring probe: a bad message is skipped, the episode goes on
            self.log.warning("bench: ignoring bad /sim/pose: %s", e)
            return
        x, y, yaw = d["pose"]
        if not self.traj or abs(self.traj[-1][1] - x) + abs(self.traj[-1][2] - y) + abs(self.traj[-1][3] - yaw) > 1e-4:
            self.traj.append((float(d.get("t", self.bus.now())), float(x), float(y), float(yaw)))

    def _on_collision(self, msg: String) -> None:
        try:
            self.collisions.append(decode_dict(Collision, msg.data))
        except PayloadError as e:
            self.log.warning("bench: ignoring bad /sim/collisions: %s", e)

    def _on_status(self, msg: String) -> None:
        try:
            d = decode_dict(Status, msg.data)
        except PayloadError as e:
            self.log.warning("bench: ignoring bad /ten/status: %s", e)
            return
        gid = str((d.get("goal") or {}).get("id"))
        state = d.get("state")
        if self._last_state.get(gid) == state:
            return
        self._last_state[gid] = state
        self.states.append(state)
        if state == "succeeded" and self.traj:
            self.stops.append(self.traj[-1])
            pose = (d.get("goal") or {}).get("pose")
            self.goal_poses.append(pose if pose else None)


_log = logging.getLogger("nacbot.bench")


def payload_sink(model: type, sink: Callable[[Any], None], topic: str) -> Callable[[String], None]:
    """A probe's subscription callback: each message checked against ``model`` (agent.core.payloads) and
    handed to ``sink`` as its own dict; a bad one is logged and skipped, so a run never stops on it."""
    def on_msg(msg: String) -> None:
        try:
            d = decode_dict(model, msg.data)
        except PayloadError as e:
            _log.warning("bench: ignoring bad %s: %s", topic, e)
            return
        sink(d)
    return on_msg


def _words(text: str) -> set[str]:
    return set(re.findall(r"[a-z]+", text.lower()))


_WORLDS: dict[str, Any] = {}  # scene name -> World, reused across episodes in this process


def _world_for(scene_name: str, start: list[float] | None) -> Any:
    """A cached SAPIEN world for the scene, teleported to the start pose (or the scene's)."""
    from sim.world import World
    from sim.scene import load_scene
    w = _WORLDS.get(scene_name)
    if w is None:
        w = _WORLDS[scene_name] = World(load_scene(scene_name))
    w.set_pose(*(start if start else w.scene.start))
    return w


def _waiter(system: Any, wall_timeout: float):
    """wait(predicate, timeout s of bus time) for an episode: with the in-process bus, the clock runs on this
    thread, so every callback and every turn lands at the same bus time on every run (a benchmark is
    reproducible, and a change that only makes the code faster gives the same episodes); any other bus runs
    on its own thread and is polled. `wall_timeout` s per wait is a safety net either way."""
    from agent.core.bus.inproc import InProcBus
    bus = system.bus
    if isinstance(bus, InProcBus):
        return lambda pred, timeout: bus.spin_until(pred, timeout=timeout, wall_timeout=wall_timeout)
    system.start()
    return lambda pred, timeout: system.bus_wait(pred, timeout=timeout, wall_timeout=wall_timeout)


def run_episode(ep: Episode, opts: RunOptions | None = None) -> dict:
    """Run ``ep`` in a fresh system; returns the per-episode metrics dict."""
    from agent.client import RobotClient
    from agent.config import SystemConfig
    from agent.launcher import System
    opts = opts or RunOptions()
    t_wall, t_cpu = time.monotonic(), time.process_time()
    system = System(SystemConfig(scene=ep.scene, start=tuple(ep.start) if ep.start else None,
                                 realtime_factor=None, controller=opts.controller,
                                 perception=opts.perception, llm=opts.llm,
                                 ten_overrides=dict(opts.ten_overrides),
                                 vlm_overrides=dict(opts.vlm_overrides),
                                 llm_overrides=dict(opts.llm_overrides)),
                    world=_world_for(ep.scene, ep.start) if opts.reuse_world else None).build()
    client = RobotClient(system.bus, name="bench_client")
    tracker = Tracker(system.bus)
    wait = _waiter(system, opts.wall_timeout)
    out: dict = {"id": ep.id, "level": ep.level, "scene": ep.scene}
    turns, timed_out = [], False
    try:
        wait(client.ready, 120.0)  # perception has processed a first frame: the robot can see
        out["setup_wall_s"] = round(time.monotonic() - t_wall, 2)
        t_end = system.bus.now() + ep.time_limit
        for u in ep.turns:
            client.send(u)
            wait(lambda: client._final, max(0.0, t_end - system.bus.now()))
            r = client.wait(timeout=0.01)
            turns.append(r)
            if system.bus.now() >= t_end:
                timed_out = True
                client.estop(True)
                break
        world = system.sim.world
        out.update(_score(ep, system, world, tracker, turns, timed_out))
    except Exception as e:  # one broken episode never stops the suite
        out.update({"success": False, "error": f"{type(e).__name__}: {e}"})
    finally:
        out["sim_time"] = round(system.bus.now(), 2)
        out["wall_time"] = round(time.monotonic() - t_wall, 2)
        out["cpu_s"] = round(time.process_time() - t_cpu, 2)  # this process's CPU (all its threads) for the episode
        if getattr(system.bus, "profile", None):
            out["bus_profile"] = system.bus.profile_table()
        system.shutdown()
    out["turns"] = [t.to_json() for t in turns]
    lat = [t.latency_ms for t in turns]
    out["latency_ms"] = {k: next((x[k] for x in lat if x.get(k) is not None), None)
                         for k in ("directive", "first_motion", "reply")}
    out["trajectory"] = [[round(v, 3) for v in s] for s in tracker.traj[:: max(1, len(tracker.traj) // 400)]]
    return out


def _score(ep: Episode, system: Any, world: Any, tracker: Tracker, turns: list, timed_out: bool) -> dict:
    g = ep.goal
    last = turns[-1] if turns else None
    res: dict = {"status": last.status if last else "failed", "reply": last.reply if last else ""}
    if "object_ids" in g or "point" in g:
        from agent.bench.geodesic import GeodesicMap
        from sim.groundtruth import occupancy_grid, wall_grid
        scene = world.scene
        grid, origin = occupancy_grid(scene, res=0.05)
        gmap = GeodesicMap(grid, origin, 0.05)  # DESIGN sec. 6 as written: g nearest to the footprint in a line
        if "object_ids" in g:
            by_id = {o.id: o for o in scene.objects}
            missing = [i for i in g["object_ids"] if i not in by_id]
            if missing:
                return {"success": False, "error": f"unknown object ids {missing} in scene {ep.scene}"}
            objs = [{"position": list(by_id[i].position), "size": list(by_id[i].size),
                     "yaw": float(getattr(by_id[i], "yaw", 0.0))} for i in g["object_ids"]]
        else:
            r = float(g.get("radius", 1.0))
            objs = [{"position": [g["point"][0], g["point"][1], 0.0], "size": [0.0, 0.0, 0.0], "yaw": 0.0}]
        traj = tracker.traj or [(0.0, *world.pose)]
        stopped = bool(last and last.status == "succeeded")
        m = NavScorer(gmap).score(list(traj), list(tracker.stops), objs, stopped,
                                  len(tracker.collisions), timed_out)
        if "point" in g and "ne" in m:
            m["success"] = bool(stopped and m["ne"] <= r and not tracker.collisions and not timed_out)
        elif "ne" in m:  # a diagnostic beside the contract's figure, never instead of it: g nearest around walls
            # (a box on a cabinet against a thin wall is not "nearest" from the room behind the wall)
            mw = NavScorer(GeodesicMap(grid, origin, 0.05, walls=wall_grid(scene, 0.05))).score(
                list(traj), list(tracker.stops), objs, stopped, len(tracker.collisions), timed_out)
            if "ne" in mw:
                m["ne_around_walls"], m["success_around_walls"] = mw["ne"], mw["success"]
        res.update(m)
        if tracker.stops and tracker.goal_poses and tracker.goal_poses[-1]:
            gp, fp = tracker.goal_poses[-1], tracker.stops[-1]
            res["goal_pose_error_cm"] = round(100 * math.hypot(fp[1] - gp[0], fp[2] - gp[1]), 2)
            res["goal_pose_error_deg"] = round(math.degrees(angle_diff(fp[3], gp[2])), 2)
        dur = (traj[-1][0] - traj[0][0]) if len(traj) > 1 else 0.0
        res["avg_velocity"] = round(res.get("tl", 0.0) / dur, 4) if dur > 0 else None
        res["target_ids"] = [t.target_id for t in turns]
        if not res.get("success"):
            res.setdefault("reason", _failure_reason(res, last, timed_out, tracker))
    elif "answer_contains" in g:
        text = (last.reply if last else "").lower()
        keys = [k.lower() for k in g["answer_contains"]]
        res["answer_ok"] = all(k in text for k in keys)
        res["success"] = bool(res["answer_ok"] and not tracker.collisions)
        if ep.level == "describe":
            res.update(_chair(world, text))
        if not res["success"]:
            res["reason"] = f"answer lacks {[k for k in keys if k not in text]}"
    if "clarify" in g:  # dialogue: was a question asked exactly when needed
        asked = any(t.status == "clarify" for t in turns)
        res["clarify_expected"] = bool(g["clarify"])
        res["clarify_asked"] = asked
    res["collisions"] = len(tracker.collisions)
    return res


def _failure_reason(m: dict, last: Any, timed_out: bool, tracker: Tracker) -> str:
    if m.get("error"):
        return m["error"]
    if timed_out:
        return "time limit"
    if tracker.collisions:
        return f"collision with {tracker.collisions[0].get('with')}"
    if last is None or last.status != "succeeded":
        return f"robot did not stop on its own at the goal (status {last.status if last else 'none'}: {last.reply if last else ''})"
    return f"stopped {m.get('ne')} m from the goal (NE > 1 m)"


def _chair(world: Any, text: str) -> dict:
    """CHAIR-i and recall of a describe answer against the current ground-truth view."""
    import numpy as np
    from sim.groundtruth import seg_to_object
    _, _, seg = world.render()
    scene = world.scene
    seg_map = seg_to_object(scene)
    by_id = {o.id: o for o in scene.objects}
    visible = set()
    ids, counts = np.unique(seg[seg > 0], return_counts=True)
    for i, c in zip(ids, counts):
        oid = seg_map.get(int(i))
        if oid in by_id and c >= 0.002 * seg.size:
            visible.add(by_id[oid].category)
    words = _words(text)
    cats = {o.category for o in scene.objects}
    named = {c for c in cats if c in words or c + "s" in words or c + "es" in words}
    hallucinated = named - visible - {c for c in cats if c in {"wall", "floor"}}
    return {"chair_i": round(len(hallucinated) / len(named), 4) if named else 0.0,
            "recall": round(len(named & visible) / len(visible), 4) if visible else 1.0}
