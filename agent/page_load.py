"""The page's load figures on the real system: the robot, its world and the page on a free port
(nacgui.loadtest measures against the URL). An app-layer module: it composes every package.

    nice .venv/bin/python -m agent.page_load [--chats 60] [--clients 20] [--per-client 5] [--rounds 20]
prints one JSON object; agent.bench's `faults` suite calls run_all().
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

from nacgui.loadtest import EstopProbe, estop_under_load, misrouting, two_clients


def start_real_page(scene: str = "demo", ready_timeout_s: float = 300.0) -> tuple[Any, Any]:
    """The real system (agent.launcher, in-process bus, real time) with the page on a free port."""
    from agent.client import RobotClient
    from agent.config import GuiConfig, SystemConfig
    from agent.launcher import System
    from nacgui.app import launch
    system = System(SystemConfig(scene=scene, llm="rules", perception="oracle", realtime_factor=1.0)).build()
    probe = RobotClient(system.bus, name="loadtest_probe")
    system.start()
    try:
        probe.wait_ready(timeout=ready_timeout_s)
    finally:
        probe.destroy()
    server = launch(system, GuiConfig(host="127.0.0.1", port=0))
    return system, server


def run_all(n_chats: int = 60, clients: int = 20, per_client: int = 5, rounds: int = 20,
            estop_rounds: int = 5, scene: str = "demo") -> dict:
    """Every figure above against one real system; the e-stop is released at the end."""
    from nacgui.app import close_all
    system, server = start_real_page(scene)
    try:
        t0 = time.perf_counter()
        probe, sent = EstopProbe(system.bus), []
        out = {"url": server.url, "estop": estop_under_load(server.url, n_chats, estop_rounds, sent=sent)}
        out["estop_bus_delivery"] = probe.delivery(sent)
        out["estop_base_latch"] = probe.delivery(sent, base=True)
        probe.destroy()
        out.update({
               "misrouting": misrouting(server.url, clients, per_client),
               "two_clients": two_clients(server.url, rounds)})
        out["wall_s"] = round(time.perf_counter() - t0, 1)
        return out
    finally:
        close_all()
        system.shutdown()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agent.page_load", description=__doc__.split("\n\n")[0])
    ap.add_argument("--chats", type=int, default=60, help="chat calls in flight during the e-stop")
    ap.add_argument("--clients", type=int, default=20)
    ap.add_argument("--per-client", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=20, help="rounds of the two-client case")
    ap.add_argument("--estop-rounds", type=int, default=5)
    ap.add_argument("--scene", default="demo")
    a = ap.parse_args(argv)
    print(json.dumps(run_all(a.chats, a.clients, a.per_client, a.rounds, a.estop_rounds, a.scene)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
