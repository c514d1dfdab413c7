"""Motion primitives closed-loop on odometry (rotate N deg, drive N m) and the precise goal approach.

Defaults when a ``move`` directive gives no amount: rotate 90 deg, drive 0.5 m
(``TenConfig.default_rotate_deg`` / ``default_drive_m``); a rotation with no
direction turns left (counter-clockwise).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from agent.core.geometry import wrap
from ten.config import TenConfig


@dataclass
class Primitive:
    """Rotate by ``amount`` rad (signed, + = left) or drive ``amount`` m (signed, + = forward)."""
    kind: str          # rotate | drive
    amount: float
    cfg: TenConfig
    start: tuple[float, float, float] | None = None
    turned: float = 0.0
    last_yaw: float | None = None

    @property
    def state_name(self) -> str:
        return "rotating" if self.kind == "rotate" else "moving"

    def remaining(self, pose) -> float:
        if self.kind == "rotate":
            return self.amount - self.turned
        x0, y0, t0 = self.start
        done = (pose[0] - x0) * math.cos(t0) + (pose[1] - y0) * math.sin(t0)
        return self.amount - done

    def step(self, pose) -> tuple[float, float, bool]:
        """(v, w, done) for the current odometry pose (x, y, yaw)."""
        c = self.cfg
        if self.start is None:
            self.start = tuple(pose)
            self.last_yaw = pose[2]
        self.turned += wrap(pose[2] - self.last_yaw)
        self.last_yaw = pose[2]
        rem = self.remaining(pose)
        if self.kind == "rotate":
            if abs(rem) < math.radians(c.primitive_ang_tol_deg):
                return 0.0, 0.0, True
            w = min(c.max_ang * 0.7, math.sqrt(2 * c.max_ang_acc * 0.5 * abs(rem)), max(0.25, 2.0 * abs(rem)))
            return 0.0, math.copysign(w, rem), False
        if abs(rem) < c.primitive_lin_tol:
            return 0.0, 0.0, True
        v = min(c.max_vel, math.sqrt(2 * c.max_acc * 0.5 * abs(rem)), max(0.03, 1.5 * abs(rem)))
        w = 2.0 * wrap(self.start[2] - pose[2])  # hold the heading
        return math.copysign(v, rem), w, False


def from_motion(motion: dict, cfg: TenConfig) -> Primitive:
    """Primitive for a directive's ``motion`` dict; raises ValueError with a readable reason."""
    if not isinstance(motion, dict):
        raise ValueError("move directive has no 'motion' object")
    kind = motion.get("kind")
    amount = motion.get("amount")
    if amount is not None:
        try:
            amount = float(amount)
        except (TypeError, ValueError):
            raise ValueError(f"motion amount must be a number, got {amount!r}") from None
        if not math.isfinite(amount) or amount < 0:
            raise ValueError(f"motion amount must be a finite positive number, got {amount}")
    unit = motion.get("unit")
    if kind == "rotate":
        deg = cfg.default_rotate_deg if amount is None else amount
        if unit == "rad":
            deg = math.degrees(deg)
        sign = -1.0 if motion.get("direction") == "right" else 1.0
        return Primitive("rotate", sign * math.radians(deg), cfg)
    if kind in ("forward", "backward"):
        m = cfg.default_drive_m if amount is None else amount
        if unit == "cm":
            m /= 100.0
        return Primitive("drive", m if kind == "forward" else -m, cfg)
    raise ValueError(f"unknown motion kind {kind!r}; known: rotate, forward, backward")


def approach(pose, goal, cfg: TenConfig) -> tuple[float, float, bool]:
    """Precise point-and-heading stabilisation for the last few decimetres: (v, w, done)."""
    x, y, th = pose
    gx, gy, gth = goal
    dx, dy = gx - x, gy - y
    dist = math.hypot(dx, dy)
    xy_tol = cfg.xy_tolerance * 0.5
    bearing = wrap(math.atan2(dy, dx) - th)
    backwards = abs(bearing) > math.pi / 2 and dist < 0.10
    if backwards:
        bearing = wrap(bearing + math.pi)
    # inside the tolerance a point off to the side is not worth turning for (its bearing swings wildly
    # this close): only creep when it lies ahead, else settle the heading
    if dist > xy_tol and not (dist <= cfg.xy_tolerance and abs(bearing) > 0.35):
        if abs(bearing) > 0.35:
            return 0.0, max(-1.2, min(1.2, 2.5 * bearing)), False
        v = min(cfg.max_vel, max(0.02, 0.8 * dist)) * math.cos(bearing)
        w = max(-1.5, min(1.5, 2.5 * bearing))
        return (-v if backwards else v), w, False
    err = wrap(gth - th)
    if abs(err) < math.radians(cfg.yaw_tolerance_deg) * 0.5:
        return 0.0, 0.0, True
    w = max(-1.2, min(1.2, 2.5 * err))
    w = math.copysign(max(abs(w), 0.12), err)
    return 0.0, w, False
