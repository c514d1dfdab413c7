"""The robot's physical limits: one source for the simulated base (SimConfig) and the planner (TenConfig).

The base is the robot (a TurtleBot3 Burger: 0.22 m/s, 2.84 rad/s, its e-manual's figures); its
acceleration limits are what the simulated base enforces on every /cmd_vel. The TEN plans within
them: its linear limits equal the base's, and its angular acceleration (3.2 rad/s², the Nav2
TurtleBot3 velocity smoother's) is a planning margin below the base's 6.0, so the band's commands
are never clipped by the base. NacbotConfig.validate() refuses a TEN limit above the base's.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RobotLimits:
    """What the base can do (physical)."""
    radius: float = 0.105        # m, footprint radius
    max_lin: float = 0.22        # m/s
    max_ang: float = 2.84        # rad/s
    max_lin_acc: float = 1.0     # m/s^2
    max_ang_acc: float = 6.0     # rad/s^2


TURTLEBOT3_BURGER = RobotLimits()
PLANNER_ANG_ACC = 3.2  # rad/s^2, the TEN's own angular acceleration limit (<= max_ang_acc, see above)
