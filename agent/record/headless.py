"""Run the whole robot without the web page (ROS interop tests, servers): `python -m agent.record.headless`.

Same System as `nacbot run`, realtime, on the chosen bus; optional MCAP recording.
Prints "nacbot: ready" once built and started; SIGINT/SIGTERM stop it cleanly.
"""
from __future__ import annotations

import argparse
import logging
import sys
from typing import Any, Sequence


def _build_sim_only(system: "Any") -> "Any":
    """Bus + SimNode only: the sensors a ROS client reads, without perception, planning or language."""
    from agent.core.bus import make_bus
    from sim.node import SimNode
    from sim.scene import load_scene
    cfg = system.cfg
    kwargs = {"realtime_factor": cfg.realtime_factor} if cfg.bus == "inproc" else {"namespace": cfg.namespace}
    system.bus = make_bus(cfg.bus, **kwargs)
    system.sim = SimNode(system.bus, load_scene(cfg.scene), start=cfg.start)
    system.nodes.append(system.sim)
    return system


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agent.record.headless", description=__doc__)
    p.add_argument("--scene", default="demo")
    p.add_argument("--bus", default="ros2", choices=["inproc", "ros2"])
    p.add_argument("--namespace", default="")
    p.add_argument("--perception", default="oracle", choices=["oracle", "models"])
    p.add_argument("--record", default=None, help="MCAP file to write")
    p.add_argument("--only-sim", action="store_true", help="start only the SimNode (sensor tests)")
    p.add_argument("--realtime", type=float, default=1.0, help="inproc only: sim s per wall s")
    p.add_argument("-v", "--verbose", action="count", default=0)
    args = p.parse_args(argv)
    logging.basicConfig(level=[logging.WARNING, logging.INFO, logging.DEBUG][min(args.verbose, 2)],
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    from agent.config import SystemConfig
    from agent.launcher import System, install_signal_handlers
    try:
        system = System(SystemConfig(scene=args.scene, bus=args.bus, namespace=args.namespace,
                                     perception=args.perception, realtime_factor=args.realtime))
        system = _build_sim_only(system) if args.only_sim else system.build()
    except RuntimeError as e:  # e.g. --bus ros2 without rclpy
        print(f"nacbot: {e}", file=sys.stderr)
        return 2
    recorder = None
    if args.record:
        from agent.record import McapRecorder, RecordConfig
        recorder = McapRecorder(system.bus, RecordConfig(path=args.record), namespace="")
    done = install_signal_handlers(system)
    try:
        system.start()
        print("nacbot: ready", flush=True)
        while not done.wait(0.2):
            pass
    finally:
        if recorder is not None:
            counts = recorder.close()
            print(f"nacbot: recorded {sum(counts.values())} messages to {args.record}", flush=True)
        system.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
