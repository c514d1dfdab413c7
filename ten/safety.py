"""Safety stage: the last filter before ``/cmd_vel``, independent of planning and control.

Rules, in order: e-stop -> zero; stale command / odometry / scan -> zero;
NaN or inf -> zero (rejected); velocity limits; scan-based stop when an obstacle
lies within the stopping distance in the direction of motion; acceleration limits
(only when speeding up or changing direction: stopping is never delayed).
Every output carries the rule that shaped it so tests and logs can see why.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from agent.core.msgs import Twist
from ten.config import TenConfig


@dataclass
class SafetyOutput:
    """Filtered command and the reason it differs from the request ('' = passed)."""
    v: float
    w: float
    reason: str = ""


class SafetyFilter:
    """Stateful filter; feed it inputs' timestamps and the latest scan, call :meth:`filter`."""

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.estop = False
        self.last_cmd_t: float | None = None
        self.last_odom_t: float | None = None
        self.last_scan_t: float | None = None
        self.scan_xy: np.ndarray = np.zeros((0, 2))  # obstacle points in base_link (m)
        self.prev = (0.0, 0.0)
        self.prev_t: float | None = None
        self.rejected = 0

    # ---------------------------------------------------------------- inputs
    def on_command(self, t: float) -> None:
        self.last_cmd_t = t

    def on_odom(self, t: float) -> None:
        self.last_odom_t = t

    def on_scan(self, t: float, angles: np.ndarray, ranges: np.ndarray, offset=(0.0, 0.0, 0.0)) -> None:
        """Store the scan as points in base_link; ``offset`` is the laser pose (x, y, yaw) in base_link."""
        r = np.asarray(ranges, np.float64)
        a = np.asarray(angles, np.float64) + offset[2]
        ok = np.isfinite(r) & (r > 0.0)
        self.scan_xy = np.stack([offset[0] + r[ok] * np.cos(a[ok]), offset[1] + r[ok] * np.sin(a[ok])], axis=1)
        self.last_scan_t = t

    # ---------------------------------------------------------------- rules
    def stale(self, t: float) -> str:
        """Name of the stale input, or '' when all are fresh."""
        lim = self.cfg.stale_timeout
        for name, ts in (("command", self.last_cmd_t), ("odometry", self.last_odom_t), ("scan", self.last_scan_t)):
            if ts is None or t - ts > lim:
                return name
        return ""

    def stopping_distance(self, v: float) -> float:
        """Distance (m, from the robot centre) an obstacle must keep in the direction of motion."""
        return self.cfg.robot_radius + self.cfg.stop_margin + v * v / (2.0 * self.cfg.max_acc) + abs(v) * 0.1

    def obstacle_ahead(self, v: float) -> float | None:
        """Distance to the nearest scan point in the swept corridor when moving at v, else None."""
        if v == 0.0 or len(self.scan_xy) == 0:
            return None
        p = self.scan_xy
        fwd = p[:, 0] if v > 0 else -p[:, 0]
        half = self.cfg.robot_radius + self.cfg.stop_corridor
        d_stop = self.stopping_distance(v)
        hit = (fwd > 0.0) & (np.abs(p[:, 1]) < half) & (fwd < d_stop)
        near = np.hypot(p[:, 0], p[:, 1]) < self.cfg.robot_radius + self.cfg.stop_margin * 0.5
        hit |= near & (fwd > 0.0)
        return float(fwd[hit].min()) if hit.any() else None

    def filter(self, v: float, w: float, t: float) -> SafetyOutput:
        """Apply every rule to the requested (v, w) at bus time t."""
        out = self._filter(v, w, t)
        self.prev, self.prev_t = (out.v, out.w), t
        return out

    def _filter(self, v: float, w: float, t: float) -> SafetyOutput:
        cfg = self.cfg
        if self.estop:
            return SafetyOutput(0.0, 0.0, "estop")
        try:
            v, w = float(v), float(w)
        except (TypeError, ValueError):
            self.rejected += 1
            return SafetyOutput(0.0, 0.0, "rejected non-numeric command")
        if not (math.isfinite(v) and math.isfinite(w)):
            self.rejected += 1
            return SafetyOutput(0.0, 0.0, "rejected NaN/inf command")
        s = self.stale(t)
        if s:
            return SafetyOutput(0.0, 0.0, f"stale {s}")
        reason = ""
        if abs(v) > cfg.max_vel or abs(w) > cfg.max_ang:
            v = max(-cfg.max_vel, min(cfg.max_vel, v))
            w = max(-cfg.max_ang, min(cfg.max_ang, w))
            reason = "velocity limit"
        d = self.obstacle_ahead(v)
        if d is not None:
            return SafetyOutput(0.0, w, f"obstacle stop ({d:.2f} m)")
        dt = (t - self.prev_t) if self.prev_t is not None else 0.0
        dt = min(max(dt, 0.0), 0.5) if dt > 0 else 1.0 / cfg.control_rate
        pv, pw = self.prev
        if abs(v) > abs(pv) or v * pv < 0:  # speeding up or reversing: limit acceleration
            dv = max(-cfg.max_acc * dt, min(cfg.max_acc * dt, v - pv))
            if abs(pv + dv - v) > 1e-9:
                v = pv + dv
                reason = reason or "acceleration limit"
        if abs(w) > abs(pw) or w * pw < 0:
            dw = max(-cfg.max_ang_acc * dt, min(cfg.max_ang_acc * dt, w - pw))
            if abs(pw + dw - w) > 1e-9:
                w = pw + dw
                reason = reason or "acceleration limit"
        return SafetyOutput(v, w, reason)


class CommandOutput:
    """/cmd_vel: every command passes the safety filter at bus time; ``last_safety`` says what it changed."""

    def __init__(self, publisher, safety: SafetyFilter, clock: Callable[[], float]):
        self._pub = publisher
        self._safety = safety
        self._clock = clock
        self.last_safety = ""  # the filter's reason for the last command ("" = sent as asked)

    def send(self, v: float, w: float) -> None:
        out = self._safety.filter(v, w, self._clock())
        self.last_safety = out.reason
        msg = Twist()
        msg.linear.x, msg.angular.z = float(out.v), float(out.w)
        self._pub.publish(msg)
