"""Shared fixtures: a whole running system (real bus, SAPIEN world and nodes)."""
from __future__ import annotations

import math
import os
import shutil
import threading
import time
from pathlib import Path
from typing import Iterator

import pytest

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


class Recorder:
    """Records every /cmd_vel with its bus time (thread-safe reads)."""

    def __init__(self, system):
        from agent.core.msgs import Twist
        from agent.core.node import Node
        self.node = Node("recorder", system.bus)
        self.bus = system.bus
        self.cmds: list[tuple[float, float, float]] = []
        self._lock = threading.Lock()
        self.node.create_subscription(Twist, "/cmd_vel", self._on_cmd)

    def _on_cmd(self, msg) -> None:
        with self._lock:
            self.cmds.append((self.bus.now(), msg.linear.x, msg.angular.z))

    def moving_cmds(self) -> list[tuple[float, float, float]]:
        with self._lock:
            return [c for c in self.cmds if abs(c[1]) > 1e-6 or abs(c[2]) > 1e-6]


@pytest.fixture(scope="module")
def learned():
    """The `--llm learned` backend (nacbot-nlu on the committed weights), one per test module."""
    pytest.importorskip("torch")
    from agent.llm.backends import make_backend
    from agent.llm.config import LlmConfig
    return make_backend("learned", LlmConfig())


@pytest.fixture
def make_system() -> Iterator:
    """Factory: make_system(scene="demo", start=None) -> (system, client, recorder)."""
    from agent.client import RobotClient
    from agent.config import SystemConfig
    from agent.launcher import System
    made = []

    def factory(scene: str = "demo", start=None, **kw):
        system = System(SystemConfig(scene=scene, start=start, realtime_factor=None, **kw)).build()
        client = RobotClient(system.bus, name="test_client")
        rec = Recorder(system)
        made.append(system)
        system.start()
        assert client.wait_ready(timeout=120), "perception never processed a camera frame"
        return system, client, rec

    yield factory
    for s in made:
        s.shutdown()


def watch_directives(system) -> list[dict]:
    """Every /llm/directive the system's LLMNode sends, decoded, in order (a listener node on its bus)."""
    from agent.core.msgs import String
    from agent.core.node import Node
    from agent.core.payloads import Directive, decode_dict
    sent: list[dict] = []
    Node("directive_watch", system.bus).create_subscription(
        String, "/llm/directive", lambda m: sent.append(decode_dict(Directive, m.data)))
    return sent


def footprint_distance(obj: dict, x: float, y: float) -> float:
    """Distance from (x, y) to an object's yawed rectangular footprint (0 inside)."""
    cx, cy = obj["position"][0], obj["position"][1]
    yaw = obj.get("yaw", 0.0)
    dx, dy = x - cx, y - cy
    c, s = math.cos(-yaw), math.sin(-yaw)
    lx, ly = c * dx - s * dy, s * dx + c * dy
    hx, hy = obj["size"][0] / 2, obj["size"][1] / 2
    ex, ey = max(abs(lx) - hx, 0.0), max(abs(ly) - hy, 0.0)
    return math.hypot(ex, ey)


# ---------------------------------------------------------------- markers (issue O)
# Applied here so nobody has to remember them: `pytest -m "not world and not ros and not browser and not slow"`
# is the fast part (README). Decided per test module from what it uses; a module that builds a world for
# one test marks all of its tests `world` (conservative: the fast part stays fast).
WORLD_SIGNS = ("make_system", "System(", "World(", "SimNode(", "_world_for", "sim.world", "nacbot\", \"chat",
               "NACBOT + [\"chat", "run_episode(", "FloorPlanNode(", "fault_restart", "_Child(")
# modules that load the trained models, train, or generate many buildings: each took >= 5 s on the
# shared 2-core box (pytest --durations, 2026-12-17); they run in the full suite, not the fast part
SLOW_MODULES = {"test_nlu_weights.py", "test_nlu_train.py", "test_perception_learned.py", "test_perception_train.py",
                "test_learned_backend.py", "test_learned_rooms.py", "test_gen_typed.py", "test_rag_answer.py",
                "test_bench_paraphrase.py", "test_llm_hostile.py", "test_llm_language.py", "test_llm_ask.py"}
ROS_SIGNS = ("rclpy", "make_bus(\"ros2\"", "make_bus('ros2'", "Ros2Bus", "ros_clients")
BROWSER_SIGNS = ("playwright",)
_SIGNS_CACHE: dict[str, set[str]] = {}


def _module_marks(path: str) -> set[str]:
    if path not in _SIGNS_CACHE:
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError:
            text = ""
        marks = set()
        if any(s in text for s in WORLD_SIGNS):
            marks.add("world")
        if any(s in text for s in ROS_SIGNS) or os.path.basename(path).startswith("test_ros"):
            marks.add("ros")
        if any(s in text for s in BROWSER_SIGNS):
            marks.add("browser")
        if os.path.basename(path) in SLOW_MODULES:
            marks.add("slow")
        _SIGNS_CACHE[path] = marks
    return _SIGNS_CACHE[path]


def pytest_collection_modifyitems(config, items) -> None:
    for item in items:
        marks = set(_module_marks(str(item.fspath)))
        if "make_system" in getattr(item, "fixturenames", ()):
            marks.add("world")
        if "ros2" in item.name:
            marks.add("ros")
        for m in sorted(marks):
            item.add_marker(getattr(pytest.mark, m))


# the README's picture of the page: the browser test's screenshot of a navigation, refreshed whenever
# that test took it in this session (tests/test_gui_browser.py writes artifacts/screenshots/)
_ROOT = Path(__file__).resolve().parents[1]
_SESSION_T0 = time.time()
README_SHOT = (_ROOT / "artifacts" / "screenshots" / "07_navigating.png", _ROOT / "docs" / "page.png")


def pytest_sessionfinish(session, exitstatus) -> None:
    src, dst = README_SHOT
    if src.exists() and src.stat().st_mtime >= _SESSION_T0:
        shutil.copyfile(src, dst)
