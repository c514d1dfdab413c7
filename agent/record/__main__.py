"""`python -m agent.record FILE.mcap --bus ros2 [--duration S]`: record a running ROS 2 nacbot graph."""
from __future__ import annotations

import argparse
import signal
import sys
import threading
from typing import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agent.record", description=__doc__)
    p.add_argument("path", help="MCAP file to write")
    p.add_argument("--bus", default="ros2", choices=["ros2"], help="only ros2 reaches another process")
    p.add_argument("--namespace", default="")
    p.add_argument("--duration", type=float, default=0.0, help="wall seconds; 0 = until Ctrl-C")
    args = p.parse_args(argv)
    from agent.core.bus import make_bus
    from agent.record import McapRecorder, RecordConfig
    try:
        bus = make_bus(args.bus, namespace=args.namespace)
    except RuntimeError as e:
        print(f"nacbot record: {e}", file=sys.stderr)
        return 2
    rec = McapRecorder(bus, RecordConfig(path=args.path))
    done = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: done.set())
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    bus.start()
    done.wait(args.duration or None)
    counts = rec.close()
    bus.shutdown()
    for topic, n in sorted(counts.items()):
        print(f"{topic}\t{n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
