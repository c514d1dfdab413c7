"""NacbotConfig: every field's value checked, --set reaching nested fields, one source of robot limits."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from agent.config import CHOICES, ConfigError, NacbotConfig, SystemConfig, apply_overrides, parse_sets
from agent.core.robot import PLANNER_ANG_ACC, TURTLEBOT3_BURGER

ROOT = Path(__file__).resolve().parents[1]


def test_defaults_validate_and_sections_are_the_package_configs():
    cfg = NacbotConfig().validate()
    from rag.config import RagConfig
    from sim.config import SimConfig
    from ten.config import TenConfig
    assert isinstance(cfg.sim, SimConfig) and isinstance(cfg.ten, TenConfig) and isinstance(cfg.rag, RagConfig)


def test_set_reaches_nested_and_every_section():
    cfg = NacbotConfig()
    cfg.set("ten.teb.horizon", "2.5").set("sim.camera_hz", "5").set("rag.top_k", "4").set("vlm.verify", "false")
    cfg.set("system.realtime_factor", "none").set("page.max_choices", "3").set("llm.decompose", "off")
    assert (cfg.ten.teb.horizon, cfg.sim.camera_hz, cfg.rag.top_k) == (2.5, 5.0, 4)
    assert cfg.vlm.verify is False and cfg.llm.decompose is False and cfg.system.realtime_factor is None
    assert cfg.page.max_choices == 3
    cfg.validate()


@pytest.mark.parametrize("key, value, words", [
    ("ten.search_guidance", "frontiers", ["ten.search_guidance", "frontiers", "interest, frontier"]),
    ("ten.teb.horizon", "-1", ["ten.teb.horizon", "-1.0", ">= 0"]),
    ("sim.camera_hz", "0", ["sim.camera_hz", "> 0"]),
    ("vlm.threshold", "1.5", ["vlm.threshold", "[0.0, 1.0]"]),
    ("vlm.verify", "flase", ["vlm.verify", "true or false"]),
    ("rag.top_k", "2.5", ["rag.top_k", "integer"]),
    ("sim.max_lin", "inf", ["sim.max_lin", "finite"]),
    ("llm.backend", "gpt", ["llm.backend", "gpt", "rules"]),
    ("ten.nope", "1", ["no field 'nope'", "max_vel"]),
    ("ten.teb", "1", ["section", "ten.teb.horizon"]),
    ("robot.x", "1", ["unknown config section", "ten"]),
])
def test_bad_values_name_field_value_and_what_is_allowed(key, value, words):
    with pytest.raises(ConfigError) as e:
        NacbotConfig().set(key, value)
    assert all(w in str(e.value) for w in words), str(e.value)


def test_package_validate_runs_after_overrides():
    from rag.config import RagConfig
    with pytest.raises(ConfigError, match="rerank_depth"):
        apply_overrides(RagConfig(), {"top_k": "50"})


def test_choices_come_from_the_registries():
    from agent.core.bus import _BACKENDS
    from agent.llm.backends import BACKENDS as LLM
    from ten.search import GUIDANCE
    from vlmnode.backends import BACKENDS as VLM
    assert set(CHOICES["system.llm"]()) == set(LLM) and set(CHOICES["system.perception"]()) == set(VLM)
    assert set(CHOICES["ten.search_guidance"]()) == set(GUIDANCE)
    assert set(CHOICES["system.bus"]()) == set(_BACKENDS) | {"ros2"}
    from agent.cli import build_parser
    llm = next(a for a in build_parser()._subparsers._group_actions[0].choices["chat"]._actions if a.dest == "llm")
    assert sorted(llm.choices) == sorted(LLM)


def test_one_source_for_robot_limits():
    cfg = NacbotConfig()
    assert (cfg.sim.max_lin, cfg.sim.max_ang, cfg.sim.max_lin_acc, cfg.sim.max_ang_acc) == (
        TURTLEBOT3_BURGER.max_lin, TURTLEBOT3_BURGER.max_ang, TURTLEBOT3_BURGER.max_lin_acc,
        TURTLEBOT3_BURGER.max_ang_acc)
    assert cfg.ten.max_ang_acc == PLANNER_ANG_ACC <= cfg.sim.max_ang_acc
    assert cfg.ten.max_vel <= cfg.sim.max_lin and cfg.ten.max_acc <= cfg.sim.max_lin_acc
    with pytest.raises(ConfigError, match="ten.max_ang_acc=7.0 exceeds the robot's sim.max_ang_acc=6.0"):
        NacbotConfig().set("ten.max_ang_acc", "7").validate()


def test_from_system_keeps_the_old_flags_and_controller_wins():
    sc = SystemConfig(llm="rules", perception="oracle", controller="pure_pursuit",
                      ten_overrides={"controller": "teb", "teb.iterations": "10"}, vlm_overrides={"verify": "false"},
                      overrides=parse_sets(["sim.lidar_hz=10", "rag.top_k=2"]))
    cfg = NacbotConfig.from_system(sc).validate()
    assert cfg.ten.controller == "pure_pursuit" and cfg.ten.teb.iterations == 10 and cfg.vlm.verify is False
    assert cfg.llm.backend == "rules" and cfg.sim.lidar_hz == 10.0 and cfg.rag.top_k == 2
    with pytest.raises(ConfigError, match="SECTION.FIELD=VALUE"):
        parse_sets(["horizon=2"])


def _nacbot(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "agent.cli", *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)


def test_bench_bad_override_value_exits_2_before_any_episode(tmp_path):
    r = _nacbot("bench", "--suite", "smoke", "--ten", "search_guidance=frontiers", "--out", str(tmp_path))
    assert r.returncode == 2, r.stderr[-2000:]
    assert "ten.search_guidance='frontiers'" in r.stderr and "interest, frontier" in r.stderr
    assert not (tmp_path / "episodes.jsonl").exists()
    r = _nacbot("bench", "--suite", "smoke", "--set", "ten.teb.horizon=-3", "--out", str(tmp_path))
    assert r.returncode == 2 and "ten.teb.horizon=-3.0" in r.stderr and ">= 0" in r.stderr
    assert not (tmp_path / "episodes.jsonl").exists()
    r = _nacbot("bench", "--suite", "smoke", "--ten", "max_ang_acc=9.0", "--out", str(tmp_path))
    assert r.returncode == 2 and "ten.max_ang_acc=9.0 exceeds the robot's sim.max_ang_acc" in r.stderr
    assert not (tmp_path / "episodes.jsonl").exists()


def test_chat_bad_set_exits_2_before_the_world():
    r = _nacbot("chat", "--set", "sim.camera_hz=0", "hello")
    assert r.returncode == 2 and "sim.camera_hz=0.0" in r.stderr and "> 0" in r.stderr
