"""Simulator speed benchmark (``nacbot bench --suite sim``): real-time factor, render/step/scan cost."""
from __future__ import annotations

import json
import math
import time

import numpy as np

from agent.core.bus import InProcBus
from agent.core.bus.base import SENSOR_QOS
from agent.core.msgs import Image, LaserScan, Twist, Vector3
from agent.core.node import Node
from sim.config import SimConfig
from sim.node import SimNode


class _Wander(Node):
    """A reactive driver so the bench measures a moving robot: forward, turn away when blocked ahead."""

    def __init__(self, bus):
        super().__init__("sim_bench_driver", bus)
        self.pub = self.create_publisher(Twist, "/cmd_vel")
        self.create_subscription(LaserScan, "/scan", self._on_scan, SENSOR_QOS)
        self.frames = 0
        self.create_subscription(Image, "/camera/color/image_raw", self._on_image, SENSOR_QOS)
        self.turn = 1.0

    def _on_image(self, msg) -> None:
        self.frames += 1

    def _on_scan(self, msg: LaserScan) -> None:
        r = np.asarray(msg.ranges)
        front = np.concatenate([r[:30], r[-30:]])
        if np.nanmin(front) < 0.5:
            left, right = np.nanmin(r[30:120]), np.nanmin(r[240:330])
            self.turn = 1.0 if left >= right else -1.0
            self.pub.publish(Twist(linear=Vector3(0.0, 0, 0), angular=Vector3(0, 0, 1.5 * self.turn)))
        else:
            self.pub.publish(Twist(linear=Vector3(0.22, 0, 0), angular=Vector3(0, 0, 0.0)))


def run_sim_bench(duration_s: float = 30.0, scene: str = "office", camera_hz: float = 5.0,
                  lidar_hz: float = 10.0, verbose: bool = True) -> dict:
    """Drive the robot for ``duration_s`` simulated seconds as fast as possible; return the timings.

    Keys: real_time_factor (sim s per wall s), render_ms (per frame, render + readback),
    step_ms (per physics step), scan_ms (per scan), first_render_s (shader compile), frames,
    distance_m, collisions, wall_s, sim_s.
    """
    if not duration_s > 0:
        raise ValueError(f"duration_s must be > 0, got {duration_s}")
    cfg = SimConfig(camera_hz=camera_hz, lidar_hz=lidar_hz)
    bus = InProcBus(realtime_factor=None)
    t0 = time.perf_counter()
    sim = SimNode(bus, scene, cfg)
    build_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.world.render()  # compile shaders outside the timed run
    first_render_s = time.perf_counter() - t0
    driver = _Wander(bus)
    x0, y0, _ = sim.world.pose
    path, last = 0.0, (x0, y0)

    def track() -> bool:
        nonlocal path, last
        x, y, _ = sim.world.pose
        path += math.hypot(x - last[0], y - last[1])
        last = (x, y)
        return False

    tick = Node("sim_bench_tracker", bus)
    tick.create_timer(0.1, track)
    for k in sim.timing:
        sim.timing[k] = 0 if isinstance(sim.timing[k], int) else 0.0
    sim_t0 = bus.now()
    w0 = time.perf_counter()
    bus.spin_until(lambda: False, timeout=duration_s, wall_timeout=max(600.0, duration_s * 20))
    wall = time.perf_counter() - w0
    sim_s = bus.now() - sim_t0
    tm = sim.timing
    out = {
        "scene": scene,
        "sim_s": round(sim_s, 3),
        "wall_s": round(wall, 3),
        "real_time_factor": round(sim_s / wall, 3) if wall > 0 else float("inf"),
        "render_ms": round(1000 * tm["render_s"] / max(tm["renders"], 1), 3),
        "step_ms": round(1000 * tm["step_s"] / max(tm["steps"], 1), 4),
        "scan_ms": round(1000 * tm["scan_s"] / max(tm["scans"], 1), 4),
        "frames": tm["renders"],
        "scans": tm["scans"],
        "steps": tm["steps"],
        "camera_hz": camera_hz,
        "lidar_hz": lidar_hz,
        "first_render_s": round(first_render_s, 3),
        "build_s": round(build_s, 3),
        "distance_m": round(path, 3),
        "collisions": len(sim.world.collisions),
        "bus_errors": len(bus.errors),
    }
    for n in (driver, tick):
        n.destroy()
    sim.close()
    if verbose:
        print(json.dumps(out))
    return out


if __name__ == "__main__":  # python -m sim.bench [duration_s] [scene]
    import sys
    run_sim_bench(float(sys.argv[1]) if len(sys.argv) > 1 else 30.0, sys.argv[2] if len(sys.argv) > 2 else "office")
