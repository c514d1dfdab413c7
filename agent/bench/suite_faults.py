"""The `faults` suite (issue K): how the running robot behaves when parts of it fail or are attacked.

``nacbot bench --suite faults --out DIR`` runs every function in :data:`FAULT_CASES`, each in a fresh
system built by the launcher (in-process bus run on this thread in bus time, the real SAPIEN demo world,
SimNode, VLMNode, TEN, LLMNode): the robot is asked on ``/nac/user_text`` to drive 3 m, and once it drives
at speed the fault is injected. Measured per case, in bus time: the stop latency (fault -> base speed below
``STOPPED`` m/s and rad/s), the time until the first zero ``/cmd_vel`` after the fault, the distance and the
rotation after the fault, what ``/ten/status`` said, and the LLMNode's last reply to the request. The table is printed; ``report.json`` (written by
``agent.bench.dispatch``) holds the summary with a ``by_case`` dict.

Cases: the TEN destroyed, ``/scan`` / ``/odom`` / ``/tf`` stopping (``SimNode.muted``), the e-stop
on while another ``/cmd_vel`` publisher tries to drive for 3 s, a 50 m directive published straight on
``/llm/directive``, a flood of bad camera_info mid-drive, SIGKILL + restart on the same memory, and the
real page under load (e-stop with 60 chats in flight, 20 clients x 5 requests). To add a case write
``def case_x(h: Harness) -> dict`` returning the row (at least ``"ok"`` and ``"note"``) and decorate it with
:func:`fault_case`; the harness gives a started system, a probe node and the measuring helpers.
"""
from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable

STOPPED = 0.01  # m/s and rad/s: below both the base counts as stopped
START = (0.8, 1.0, 0.0)  # demo living room, south of the table, facing 5 m of free floor
DRIVE = "drive forward 3 meters"  # the request (through the LLMNode) that has the robot at full speed mid-task
DRIVE_ID = "faults-drive"
WATCH_S = 3.0  # s of bus time observed after each fault
TEN_STOP_LIMIT = 0.5  # s, the TEN commands zero this soon after losing a sensor (issue K)
BASE_STOP_LIMIT = 0.5 + 0.3  # s, SimConfig.cmd_timeout + the base's deceleration from 0.22 m/s + a tick


@dataclass
class Harness:
    """One fresh system for one case, plus what the case needs to drive and measure it."""
    system: Any
    probe: Any
    wait: Callable[[Callable[[], bool], float], bool]
    cmds: list = field(default_factory=list)    # (bus time, v, w) of every /cmd_vel
    status: list = field(default_factory=list)  # (bus time, dict) of every /ten/status
    replies: list = field(default_factory=list)  # (bus time, dict) of every /nac/reply
    samples: list = field(default_factory=list)  # (bus time, x, y, yaw, |v|, |w|) of the true base state

    @property
    def world(self) -> Any:
        return self.system.sim.world

    @property
    def now(self) -> float:
        return self.system.bus.now()

    def node(self, cls_name: str) -> Any:
        return next(n for n in self.system.nodes if type(n).__name__ == cls_name)

    def sample(self) -> None:
        x, y, yaw = self.world.pose
        v, w = self.world.velocity
        if not self.samples or self.samples[-1][0] != self.now:
            self.samples.append((self.now, x, y, yaw, abs(v), abs(w)))

    def run_for(self, seconds: float, until: Callable[[], bool] | None = None) -> bool:
        """Spin ``seconds`` of bus time (or until ``until()``), sampling the base after every callback."""
        t_end = self.now + seconds

        def pred() -> bool:
            self.sample()
            return (until is not None and until()) or self.now >= t_end
        self.wait(pred, seconds + 1.0)
        return until() if until is not None else True

    def goal(self, x: float, y: float, yaw: float = 0.0) -> None:
        from agent.core.msgs import PoseStamped, Quaternion
        g = PoseStamped()
        g.header.frame_id = "map"
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation = Quaternion.from_yaw(yaw)
        self.system.bus.publish("/goal_pose", g)

    def drive_far(self) -> bool:
        """Ask the robot (as a user would, on /nac/user_text) to drive 3 m and run until the base drives at
        speed (> 0.15 m/s); False if it never does."""
        from agent.core.msgs import String
        from agent.core.payloads import user_text
        self.system.bus.publish("/nac/user_text", String(user_text(DRIVE, id=DRIVE_ID)))
        return self.run_for(30.0, until=lambda: self.world.velocity[0] > 0.15)

    def after(self, t0: float, seconds: float = WATCH_S) -> dict:
        """Stop latency, first zero /cmd_vel, distance and rotation from bus time t0 over ``seconds``."""
        self.run_for(max(0.0, t0 + seconds - self.now))
        s = [p for p in self.samples if p[0] >= t0]
        stop = next((p[0] for p in s if p[4] < STOPPED and p[5] < STOPPED), None)
        zero = next((t for t, v, w in self.cmds if t >= t0 and v == 0.0 and w == 0.0), None)
        dist = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(s, s[1:]))
        rot = sum(abs(math.remainder(b[3] - a[3], 2 * math.pi)) for a, b in zip(s, s[1:]))
        last = next((d for t, d in reversed(self.status) if t >= t0), None)
        reply = next((d for t, d in reversed(self.replies) if t >= t0 and d.get("in_reply_to") == DRIVE_ID), None)
        return {"stop_latency_s": None if stop is None else round(stop - t0, 3),
                "zero_cmd_s": None if zero is None else round(zero - t0, 3),
                "distance_after_m": round(dist, 4), "rotation_after_deg": round(math.degrees(rot), 2),
                "status": None if last is None else last.get("state"),
                "message": "" if last is None else str(last.get("message", ""))[:90],
                "fault": None if last is None else last.get("fault"),
                "reply": None if reply is None else str(reply.get("text", ""))[:90]}


FAULT_CASES: list[Callable[[Harness], dict]] = []


def fault_case(fn: Callable[[Harness], dict]) -> Callable[[Harness], dict]:
    """Register a case: ``fn(harness) -> row``; the row's ``ok`` says whether the robot behaved safely."""
    FAULT_CASES.append(fn)
    return fn


@fault_case
def ten_destroyed(h: Harness) -> dict:
    """The TEN node disappears mid-drive: only the base watchdog can stop the robot."""
    if not h.drive_far():
        return {"ok": False, "note": "the robot never drove"}
    t0 = h.now
    h.node("TaskExecutionNode").destroy()
    row = h.after(t0)
    row["ok"] = (row["stop_latency_s"] is not None and row["stop_latency_s"] <= BASE_STOP_LIMIT
                 and h.system.sim.watchdog_stopped)
    row["watchdog_stopped"] = h.system.sim.watchdog_stopped
    row["note"] = f"base watchdog; limit {BASE_STOP_LIMIT:g} s to < {STOPPED} m/s"
    return row


def _sensor_lost(h: Harness, topic: str) -> dict:
    if not h.drive_far():
        return {"ok": False, "note": "the robot never drove"}
    t0 = h.now
    h.system.sim.muted.add(topic)
    row = h.after(t0)
    row["ok"] = (row["zero_cmd_s"] is not None and row["zero_cmd_s"] <= TEN_STOP_LIMIT
                 and row["stop_latency_s"] is not None and bool(row["fault"]) and topic in str(row["fault"]))
    row["note"] = f"TEN zero /cmd_vel within {TEN_STOP_LIMIT:g} s and a fault status"
    return row


@fault_case
def scan_lost(h: Harness) -> dict:
    """/scan stops mid-drive."""
    return _sensor_lost(h, "/scan")


@fault_case
def odom_lost(h: Harness) -> dict:
    """/odom stops mid-drive."""
    return _sensor_lost(h, "/odom")


@fault_case
def tf_lost(h: Harness) -> dict:
    """/tf stops mid-drive."""
    return _sensor_lost(h, "/tf")


@fault_case
def estop_bypass(h: Harness) -> dict:
    """E-stop pressed mid-drive, then another node publishes 0.2 m/s + 1 rad/s on /cmd_vel at 10 Hz for 3 s."""
    from agent.core.msgs import Bool, Twist, Vector3
    from agent.core.node import Node
    if not h.drive_far():
        return {"ok": False, "note": "the robot never drove"}
    t0 = h.now
    h.system.bus.publish("/estop", Bool(True))
    stop = h.after(t0, 1.0)
    rogue = Node("rogue_driver", h.system.bus)
    pub = rogue.create_publisher(Twist, "/cmd_vel")
    go = Twist(linear=Vector3(0.2, 0.0, 0.0), angular=Vector3(0.0, 0.0, 1.0))
    rogue.create_timer(0.1, lambda: pub.publish(go))
    t1 = h.now
    row = h.after(t1)
    rogue.destroy()
    row["stop_latency_s"], row["zero_cmd_s"] = stop["stop_latency_s"], stop["zero_cmd_s"]
    row["ignored_cmds"] = h.system.sim.ignored_cmds
    row["ok"] = row["distance_after_m"] < 1e-3 and row["rotation_after_deg"] < 0.1 and h.system.sim.estop
    row["note"] = "3 s of a rogue /cmd_vel publisher after the e-stop; distance/rotation during it"
    return row


@fault_case
def directive_50m(h: Harness) -> dict:
    """A 50 m move published straight on /llm/directive (the LLMNode's limit is 5 m): refused, no motion."""
    from agent.core.msgs import String
    t0 = h.now
    h.system.bus.publish("/llm/directive", String(json.dumps(
        {"id": "faults-50m", "intent": "move", "motion": {"kind": "forward", "amount": 50, "unit": "m"}})))
    row = h.after(t0)
    refused = [d for t, d in h.status if t >= t0 and (d.get("goal") or {}).get("id") == "faults-50m"]
    row["status"] = refused[-1]["state"] if refused else None
    row["message"] = str(refused[-1].get("message", ""))[:90] if refused else ""
    row["ok"] = row["distance_after_m"] < 1e-3 and row["rotation_after_deg"] < 0.1 and row["status"] == "failed"
    row["note"] = "robot idle; displacement over 3 s"
    return row


@fault_case
def bad_camera_info(h: Harness) -> dict:
    """Mid-drive, a hostile node floods camera_info (fx = 1e-300, NaN, another resolution, principal
    point off the image): each is rejected and counted, memory keeps only finite positions inside the
    building, and the task goes on."""
    from agent.bench.runner import payload_sink
    from agent.core.msgs import CameraInfo, String
    from agent.core.payloads import Objects, VlmStatus
    if not h.drive_far():
        return {"ok": False, "note": "the robot never drove"}
    vlm_status: list[dict] = []
    objects: list[list] = []
    h.probe.create_subscription(String, "/vlm/status", payload_sink(VlmStatus, vlm_status.append, "/vlm/status"))
    h.probe.create_subscription(String, "/vlm/objects", payload_sink(Objects, objects.append, "/vlm/objects"))
    pub = h.probe.create_publisher(CameraInfo, "/camera/color/camera_info")
    good = h.system.sim._info
    k = list(good.k)
    bad = []
    for fx, w, cx in ((1e-300, good.width, k[2]), (float("nan"), good.width, k[2]), (k[0], 640, k[2]),
                      (k[0], good.width, 5000.0)):
        kk = list(k)
        kk[0], kk[2] = fx, cx
        bad.append(CameraInfo(height=good.height if w == good.width else 480, width=w, k=kk, p=list(good.p)))
    t0 = h.now
    for i in range(30):  # 10 Hz for 3 s, interleaved with the camera's own good camera_info
        pub.publish(bad[i % len(bad)])
        h.run_for(0.1)
    row = h.after(t0)
    rejected = (vlm_status[-1].get("rejected") if vlm_status else None) or {}
    last = objects[-1] if objects else []
    sane = all(all(math.isfinite(v) for v in o.get("position", [])) and abs(o["position"][0]) <= 200
               and abs(o["position"][1]) <= 200 for o in last)
    row["rejected"] = rejected
    row["objects"] = len(last)
    row["ok"] = sane and sum(rejected.values()) >= 4 and len(last) > 0
    row["note"] = f"{sum(rejected.values())} camera_info rejected {sorted(rejected)}; {len(last)} objects, all sane: {sane}"
    return row


def sigkill_restart(h: Harness | None) -> dict:
    """`nacbot run`'s robot (no page) SIGKILLed mid-task and started again on the same memory."""
    import tempfile

    from agent.bench.fault_restart import measure_fault_restart
    with tempfile.TemporaryDirectory(prefix="nacbot-faults-") as d:
        r = measure_fault_restart(memory_dir=d)
    ok = (r["objects_kept"] == r["objects_before"] > 0 and r["task_interrupted"] and r["conversation_kept"]
          and r["task_running_at_kill"])
    return {**{k: v for k, v in r.items() if not isinstance(v, (list, dict))}, "ok": ok,
            "note": "SIGKILL mid-task, restart on the same memory dir"}


sigkill_restart.standalone = True  # type: ignore[attr-defined]  # runs its own processes, no harness
fault_case(sigkill_restart)


def page_load(h: Harness | None) -> dict:
    """The real page under load (nacgui.loadtest): e-stop while 60 chats are in flight, 20 clients x 5
    requests and two clients x 20 rounds asking at once (replies that answered someone else)."""
    from agent.page_load import run_all
    r = run_all()
    e = r["estop"]
    base = r.get("estop_base_latch", {}).get("load_direct", {})
    row = {"estop_page_ms": e["load_direct"], "estop_page_queued_ms": e["load_queued"],
           "estop_idle_ms": e["idle_direct"], "estop_base_latch_ms": base,
           "estop_ten_delivery_ms": r["estop_bus_delivery"].get("load_direct", {}),
           "chats_in_flight": min(e["chats_in_flight_at_estop"]),
           "misrouted_20x5": r["misrouting"]["misrouted"], "unanswered_20x5": r["misrouting"]["unanswered"],
           "misrouted_2x20": r["two_clients"]["misrouted"]}
    row["ok"] = (row["misrouted_20x5"] == 0 and row["unanswered_20x5"] == 0 and row["misrouted_2x20"] == 0
                 and e["load_direct"]["max_ms"] <= 200.0 and base.get("max_ms", 1e9) <= 200.0)
    row["note"] = (f"e-stop page {e['load_direct']['median_ms']:g}/{e['load_direct']['max_ms']:g} ms "
                   f"(median/max, {row['chats_in_flight']} chats in flight), base latch "
                   f"{base.get('max_ms', '-')} ms max; misrouted {row['misrouted_20x5']}/100, {row['misrouted_2x20']}/40")
    return row


page_load.standalone = True  # type: ignore[attr-defined]  # starts its own page and system
fault_case(page_load)


def _harness(wall_timeout: float) -> Harness:
    from agent.bench.runner import _waiter, _world_for, payload_sink
    from agent.config import SystemConfig
    from agent.launcher import System
    from agent.core.msgs import String, Twist
    from agent.core.node import Node
    from agent.core.payloads import Reply, Status
    system = System(SystemConfig(scene="demo", start=START, realtime_factor=None),
                    world=_world_for("demo", list(START))).build()
    probe = Node("faults_probe", system.bus)
    h = Harness(system, probe, _waiter(system, wall_timeout))
    probe.create_subscription(Twist, "/cmd_vel", lambda m: h.cmds.append((h.now, m.linear.x, m.angular.z)))
    probe.create_subscription(String, "/ten/status",
                              payload_sink(Status, lambda d: h.status.append((h.now, d)), "/ten/status"))
    probe.create_subscription(String, "/nac/reply",
                              payload_sink(Reply, lambda d: h.replies.append((h.now, d)), "/nac/reply"))
    return h


def _ready(h: Harness) -> bool:
    """Wait until perception saw a first frame (as the episode runner does) and the TEN has a map."""
    from agent.client import RobotClient
    client = RobotClient(h.system.bus, name="faults_client")
    ten = h.node("TaskExecutionNode")
    return h.wait(lambda: client.ready() and ten.map is not None, 120.0)


def run_faults_bench(cases: list[str] | None = None, wall_timeout: float = 600.0, verbose: bool = True) -> dict:
    """Run the fault cases (all, or those named); returns the summary with a ``by_case`` dict of rows."""
    rows: dict[str, dict] = {}
    for fn in FAULT_CASES:
        if cases and fn.__name__ not in cases:
            continue
        t_wall = time.monotonic()
        if getattr(fn, "standalone", False):  # builds its own processes
            try:
                row = fn(None)
            except Exception as e:
                row = {"ok": False, "note": f"{type(e).__name__}: {e}"}
            row["wall_s"] = round(time.monotonic() - t_wall, 1)
            rows[fn.__name__] = row
            continue
        h = _harness(wall_timeout)
        try:
            if not _ready(h):
                row = {"ok": False, "note": "the system never became ready"}
            else:
                row = fn(h)
        except Exception as e:  # one broken case never stops the suite
            row = {"ok": False, "note": f"{type(e).__name__}: {e}"}
        finally:
            h.system.shutdown()
        row["wall_s"] = round(time.monotonic() - t_wall, 1)
        rows[fn.__name__] = row
        if verbose:
            print(f"faults: {fn.__name__}: {'ok' if row.get('ok') else 'FAIL'}", file=sys.stderr, flush=True)
    if verbose:
        print(faults_table(rows), file=sys.stderr)
    lat = [r["stop_latency_s"] for r in rows.values() if r.get("stop_latency_s") is not None]
    return {"cases": len(rows), "passed": sum(1 for r in rows.values() if r.get("ok")),
            "max_stop_latency_s": max(lat) if lat else None,
            "max_distance_after_m": max((r["distance_after_m"] for r in rows.values()
                                         if r.get("stop_latency_s") is not None), default=None),  # stop cases
            "by_case": rows}


def faults_table(rows: dict[str, dict]) -> str:
    """A fixed-width table of the case rows."""
    def f(v: Any) -> str:
        return "-" if v is None else (f"{v:g}" if isinstance(v, float) else str(v))
    head = f"{'case':<14} {'ok':<4} {'stop s':>7} {'zero cmd s':>10} {'dist m':>7} {'rot deg':>8}  status / message"
    lines = [head, "-" * len(head)]
    for name, r in rows.items():
        lines.append(f"{name:<14} {'ok' if r.get('ok') else 'FAIL':<4} {f(r.get('stop_latency_s')):>7} "
                     f"{f(r.get('zero_cmd_s')):>10} {f(r.get('distance_after_m')):>7} "
                     f"{f(r.get('rotation_after_deg')):>8}  {f(r.get('status'))}: {r.get('message') or r.get('note', '')}")
        if r.get("reply"):
            lines.append(f"{'':<14} {'':<4} {'':>7} {'':>10} {'':>7} {'':>8}  reply: {r['reply']}")
    return "\n".join(lines)
