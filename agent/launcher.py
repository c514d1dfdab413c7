"""Compose the world and every node on one bus; start and stop them cleanly.

This is the only module (with the CLI) that knows every package; nodes still
talk only through the bus.
"""
from __future__ import annotations

import logging
import signal
import threading
from typing import Any

from agent.core.bus import make_bus
from agent.config import SystemConfig

log = logging.getLogger("nacbot.launcher")


def _override(cfg: Any, overrides: dict) -> Any:
    """Set dataclass fields by name (nested: "teb.horizon"), each value checked (type, range, choices:
    agent.config); an unknown name lists the known ones. Raises ConfigError (a ValueError)."""
    from agent.config import apply_overrides
    return apply_overrides(cfg, overrides)


class System:
    """The running robot: bus + SimNode + VLMNode + TEN + LLMNode (+ RAG knowledge)."""

    def __init__(self, cfg: SystemConfig | None = None, world: Any = None):
        """``world``: an existing sim World to reuse (benchmarks: skips scene build and shader compile)."""
        self.cfg = cfg or SystemConfig()
        self._borrowed_world = world
        self.nodes: list[Any] = []
        self.bus = None
        self.sim = None
        self._stopped = threading.Event()

    def build(self) -> "System":
        """Create the bus and all nodes; raises before anything starts on bad config."""
        from sim.scene import load_scene  # validate the scene first: nothing half-built
        from agent.config import NacbotConfig
        scene = self._borrowed_world.scene if self._borrowed_world is not None else load_scene(self.cfg.scene)
        conf = self.conf = NacbotConfig.from_system(self.cfg).validate()  # every value checked before a node starts
        kwargs = ({"realtime_factor": self.cfg.realtime_factor} if self.cfg.bus == "inproc"
                  else {"namespace": self.cfg.namespace})
        self.bus = make_bus(self.cfg.bus, **kwargs)
        try:
            from sim.node import SimNode
            from vlmnode.node import VLMNode
            from ten.node import TaskExecutionNode
            from agent.llm.node import LLMNode

            # a borrowed world (the bench's warm one) keeps the SimConfig it was built with
            self.sim = SimNode(self.bus, scene, cfg=conf.sim if self._borrowed_world is None else None,
                               start=self.cfg.start, world=self._borrowed_world)
            self.nodes.append(self.sim)
            from sim.floorplan import FloorPlanNode  # the building's annotated map: /map/rooms
            self.nodes.append(FloorPlanNode(self.bus, scene))
            if self.cfg.memory_dir:
                conf.vlm.memory_path = f"{self.cfg.memory_dir}/objects.json"
            self.nodes.append(VLMNode(self.bus, conf.vlm))
            self.nodes.append(TaskExecutionNode(self.bus, conf.ten))
            self.nodes.append(LLMNode(self.bus, conf.llm, knowledge=self._knowledge(conf.rag)))
        except BaseException:
            self.shutdown()
            raise
        return self

    def _knowledge(self, rcfg: Any = None) -> Any:
        """The RAG answerer, or None when the store cannot be built (logged)."""
        try:
            from rag.answer import Answerer
            from rag.config import RagConfig
            from rag.store import RagStore
            rcfg = rcfg if rcfg is not None else RagConfig()
            if self.cfg.memory_dir:  # persistent: Unix-time stamps, so "just now" stays true across restarts
                rcfg.store_dir = f"{self.cfg.memory_dir}/rag"
                rcfg.wall_clock = True
            answerer = Answerer(RagStore(rcfg))
            # build the sentence cache off the bus thread: the first answers are then fast
            self._warm = threading.Thread(target=answerer.warm, name="rag-warm", daemon=True)
            self._warm.start()
            self._answerer = answerer
            return answerer
        except Exception:  # the robot still drives without retrieval
            log.exception("RAG store unavailable; chat answers will be limited")
            return None

    def bus_wait(self, predicate: Any, timeout: float = 60.0, wall_timeout: float = 600.0) -> bool:
        """Wait (off the bus thread) until ``predicate()`` or ``timeout`` s of bus time pass."""
        import time
        t_end = self.bus.now() + timeout
        w_end = time.monotonic() + wall_timeout
        while not predicate():
            if self.bus.now() >= t_end or time.monotonic() >= w_end:
                return bool(predicate())
            time.sleep(0.02)  # coarse: every wake-up takes the GIL from the bus thread
        return True

    def start(self) -> "System":
        self.bus.start()
        return self

    def shutdown(self) -> None:
        """Stop the robot, destroy nodes in reverse order, stop the bus. Idempotent."""
        if self._stopped.is_set():
            return
        self._stopped.set()
        for node in reversed(self.nodes):
            try:
                node.destroy()
            except Exception:
                log.exception("error destroying %s", getattr(node, "name", node))
        if self.bus is not None:
            self.bus.shutdown()
        warm = getattr(self, "_warm", None)
        if warm is not None:  # torch must not be mid-call in a daemon thread at interpreter exit
            warm.join(timeout=120.0)
        store = getattr(getattr(self, "_answerer", None), "store", None)
        if store is not None:
            try:
                store.close()
            except Exception:
                log.exception("error closing the RAG store")
        if self.sim is not None and hasattr(self.sim, "world") and self._borrowed_world is None:
            try:
                self.sim.world.close()
            except Exception:
                log.exception("error closing the world")

    def __enter__(self) -> "System":
        return self.build().start()

    def __exit__(self, *exc: Any) -> None:
        self.shutdown()


def install_signal_handlers(system: System) -> threading.Event:
    """Ctrl-C / SIGTERM shut the system down; returns an event set on shutdown."""
    done = threading.Event()

    def handler(signum: int, frame: Any) -> None:
        log.info("signal %s: shutting down", signum)
        done.set()

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    return done
