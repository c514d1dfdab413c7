"""Typed configuration of the simulated world: robot limits, sensor rates and mounts."""
from __future__ import annotations

from dataclasses import dataclass

from agent.core.robot import TURTLEBOT3_BURGER as ROBOT

SHADERS = ("lean", "minimal", "default")  # camera shader packs: lean = minimal without its zero IBL terms (sim/shader_pack.py)


@dataclass
class SimConfig:
    """Everything the SimNode and World need; defaults model a TurtleBot3 Burger."""

    # physics / clock
    physics_dt: float = 0.02  # s, one World.step per physics tick
    seed: int = 0  # seeds odometry noise (and anything else random in the world)

    # sensor rates
    camera_hz: float = 3.0  # Hz, RGB-D + segmentation + camera_info (the perception rate; 5 Hz costs 1.6x the CPU)
    # camera rate adapted to motion (issue N: seeing is most of the compute): a camera tick is a frame only
    # when the view changed enough since the last frame (travel / camera_move_m + turn / camera_turn_deg
    # >= 1), when the robot stands still (the cached, identical picture: free), or after 1 / camera_min_hz
    camera_adaptive: bool = True  # False = a frame on every tick (camera_hz)
    camera_min_hz: float = 1.0  # Hz, the slowest frame rate while the camera moves only a little (> 0)
    camera_move_m: float = 0.10  # m of camera travel worth a new frame (0.22 m/s full speed: every 2nd tick, 1.5 Hz)
    camera_turn_deg: float = 10.0  # deg of camera turn worth a new frame (10 of the 65 deg view; >= 30 deg/s: every tick)
    lidar_hz: float = 5.0  # Hz, LDS-01 spins at 5 Hz; the speed bench uses 10 Hz
    odom_hz: float = 20.0  # Hz, /odom, /tf and /sim/pose

    # camera (RGB-D)
    width: int = 320  # px
    height: int = 240  # px
    hfov_deg: float = 65.0  # deg, horizontal field of view
    near: float = 0.05  # m, near clip plane
    far: float = 20.0  # m, far clip plane (depth 0 where nothing is hit)
    cam_x: float = 0.03  # m, camera forward of base_link
    cam_y: float = 0.0  # m, camera left of base_link
    # camera on a 1.0 m mast, pitched 15 deg down (issue N): at 0.40 m the top of a 0.75-0.9 m table is above the
    # lens, so a laptop or book on it is never in view (0 px from 128 poses); service robots carry the camera about
    # this high (HSR 1.0 m, Fetch 1.1 m; Habitat ObjectNav 0.88 m). Vertical fov 51 deg: floor in view from 1.2 m,
    # 1.5 m of height in view 3 m away
    cam_z: float = 1.00  # m, camera height above the floor
    cam_pitch_deg: float = 15.0  # deg, positive = pitched down
    shader: str = "lean"  # camera shader pack: lean (minimal without its IBL lookups, same pictures, 0.56x the time) | minimal (one lit forward pass; half the lavapipe time of default) | default
    cull_range: float = 12.0  # m, objects farther than this (or outside the view wedge) are not drawn; 0 = off

    # lidar (LDS-01 like), cast against the 2-D ground-truth geometry
    lidar_rays: int = 360  # rays per revolution, ray 0 points along +x of base_link
    lidar_range_min: float = 0.12  # m
    lidar_range_max: float = 3.5  # m, inf beyond
    lidar_z: float = 0.17  # m, lidar height above the floor (laser_link)
    lidar_noise: float = 0.0  # m, std of gaussian range noise (0 = exact)

    # robot: the physical limits (agent.core.robot, one source; the TEN plans within them)
    radius: float = ROBOT.radius  # m, footprint radius (TurtleBot3 Burger)
    robot_height: float = 0.192  # m, visual body height
    max_lin: float = ROBOT.max_lin  # m/s
    max_ang: float = ROBOT.max_ang  # rad/s
    max_lin_acc: float = ROBOT.max_lin_acc  # m/s^2
    max_ang_acc: float = ROBOT.max_ang_acc  # rad/s^2
    cmd_timeout: float = 0.5  # s, base watchdog: zero velocity when no /cmd_vel for this long (> 0; Nav2's diff_drive: 0.5)

    # odometry noise: relative std of each step's travelled distance and turned angle
    odom_noise: float = 0.0  # fraction (0 = perfect odometry, 0.02 = 2 %)
    odom_drift: float = 0.0  # rad/m, std of extra heading error per metre driven

    # collisions
    contact_margin: float = 0.002  # m, distance at which the base is "touching"

    def validate(self) -> "SimConfig":
        """Raise ValueError naming the first bad field; returns self for chaining."""
        positive = ["physics_dt", "camera_hz", "camera_min_hz", "camera_move_m", "camera_turn_deg", "lidar_hz",
                    "odom_hz", "hfov_deg", "near", "far", "lidar_range_max", "radius", "max_lin", "max_ang", "max_lin_acc", "max_ang_acc", "cmd_timeout"]
        for name in positive:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0 and v == v and v != float("inf")):
                raise ValueError(f"SimConfig.{name} must be a finite number > 0, got {v!r}")
        for name in ("width", "height", "lidar_rays"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v > 0):
                raise ValueError(f"SimConfig.{name} must be a positive int, got {v!r}")
        if not 0 < self.hfov_deg < 170:
            raise ValueError(f"SimConfig.hfov_deg must be in (0, 170), got {self.hfov_deg}")
        if self.far <= self.near:
            raise ValueError(f"SimConfig.far ({self.far}) must exceed near ({self.near})")
        if not isinstance(self.camera_adaptive, bool):
            raise ValueError(f"SimConfig.camera_adaptive must be a bool, got {self.camera_adaptive!r}")
        for name in ("odom_noise", "odom_drift", "lidar_noise"):
            if getattr(self, name) < 0:
                raise ValueError(f"SimConfig.{name} must be >= 0, got {getattr(self, name)}")
        return self
