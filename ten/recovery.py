"""Recovery: detect blocked or oscillating progress and plan the behaviours that clear it.

Each try backs up ``backup_dist`` (0.15 m), spins in place (rotational clearing,
refreshing the map from the lidar) and re-plans on the updated costmap; after
``recovery_tries`` the goal fails with a reason the LLMNode can say.
"""
from __future__ import annotations

import math
from collections import deque

from ten.config import TenConfig
from ten.primitives import Primitive


MOVED_MIN = 0.5  # m of net displacement over the window: a robot moving this much is not stuck


class ProgressMonitor:
    """Watches distance-to-goal, net displacement and command signs; says when the robot is blocked or
    oscillating. A robot that covers ground is not stuck even when the remaining path does not shrink
    (the map revealed a detour, or the viewing pose moved); one dithering on the spot is."""

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.hist: deque[tuple[float, float, tuple[float, float] | None]] = deque()  # (t, remaining, xy)
        self.w_signs: deque[tuple[float, int]] = deque()
        self.t0: float | None = None

    def reset(self, t: float | None = None) -> None:
        self.hist.clear()
        self.w_signs.clear()
        self.t0 = t

    def update(self, t: float, remaining: float, w_cmd: float, xy: tuple[float, float] | None = None) -> str:
        """Record a sample (``xy``: the robot's position, when known); returns '' or 'blocked' / 'oscillating'."""
        if self.t0 is None:
            self.t0 = t
        self.hist.append((t, remaining, None if xy is None else (float(xy[0]), float(xy[1]))))
        win = self.cfg.progress_window
        while self.hist and t - self.hist[0][0] > win:
            self.hist.popleft()
        if abs(w_cmd) > 0.2:
            s = 1 if w_cmd > 0 else -1
            if not self.w_signs or self.w_signs[-1][1] != s:
                self.w_signs.append((t, s))
        while self.w_signs and t - self.w_signs[0][0] > win:
            self.w_signs.popleft()
        if t - self.t0 < win:
            return ""
        progress = self.hist[0][1] - min(r for _, r, _ in self.hist)
        pts = [p for _, _, p in self.hist if p is not None]
        moved = math.dist(pts[0], pts[-1]) if len(pts) > 1 else 0.0
        if progress < self.cfg.progress_min and moved < MOVED_MIN:
            return "oscillating" if len(self.w_signs) >= 6 else "blocked"
        return ""


class Recovery:
    """Bounded sequence of recovery tries; each try is a list of primitives then a re-plan."""

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.tries = 0
        self.queue: list[Primitive] = []
        self.cause = ""

    def reset(self) -> None:
        self.tries = 0
        self.queue = []
        self.cause = ""

    @property
    def exhausted(self) -> bool:
        return self.tries >= self.cfg.recovery_tries

    def start(self, cause: str, can_back_up: bool = True) -> bool:
        """Queue the next try; False when the tries are used up."""
        if self.exhausted:
            return False
        self.tries += 1
        self.cause = cause
        c = self.cfg
        self.queue = []
        if can_back_up:
            self.queue.append(Primitive("drive", -c.backup_dist, c))
        self.queue.append(Primitive("rotate", math.radians(c.spin_angle_deg), c))
        return True

    def give_up_reason(self, goal_desc: str) -> str:
        return (f"I could not reach {goal_desc}: the way stayed {self.cause or 'blocked'} after "
                f"{self.tries} recovery attempts (backing up, turning in place, re-planning)")
