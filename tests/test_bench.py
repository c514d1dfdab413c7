"""`nacbot bench`: episode validation, metric definitions, and the smoke suite end to end."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from agent.bench.episodes import EpisodeError, load_episodes
from agent.bench.geodesic import GeodesicMap
from agent.bench.metrics import NavScorer, smoothness, wilson

NACBOT = [sys.executable, "-m", "agent.cli"]


def test_malformed_episode_file_names_line_and_field(tmp_path):
    p = tmp_path / "eps.jsonl"
    p.write_text('{"id": "a", "scene": "demo", "turns": ["hi"], "level": "easy", "goal": {"object_ids": ["x"]}}\n'
                 '{"id": "b", "scene": "demo", "turns": "go", "level": "easy", "goal": {"object_ids": ["x"]}}\n')
    with pytest.raises(EpisodeError, match=r"eps.jsonl:2: field 'turns'"):
        load_episodes(str(p))
    r = subprocess.run(NACBOT + ["bench", "--episodes", str(p), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "eps.jsonl:2" in r.stderr


def test_unknown_suite_exits_2_listing_suites(tmp_path):
    r = subprocess.run(NACBOT + ["bench", "--suite", "nope", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "smoke" in r.stderr and "planner" in r.stderr


def test_yaml_episode_with_bad_level(tmp_path):
    p = tmp_path / "eps.yaml"
    p.write_text("- {id: a, scene: demo, turns: [hi], level: impossible, goal: {object_ids: [x]}}\n")
    with pytest.raises(EpisodeError, match="level"):
        load_episodes(str(p))


def _corridor_map() -> GeodesicMap:
    occ = np.zeros((40, 100), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    occ[:30, 50] = True  # a wall with a gap at the top... bottom rows 30..38 open
    return GeodesicMap(occ, (0.0, 0.0), 0.05, robot_radius=0.105)


def test_geodesic_ne_goes_around_walls_and_spl_definition():
    g = _corridor_map()
    scorer = NavScorer(g)
    obj = {"position": [4.0, 0.5, 0.2], "size": [0.2, 0.2, 0.4], "yaw": 0.0}
    traj = [(0.0, 1.0, 0.5, 0.0), (1.0, 1.0, 0.5, 0.0)]  # never moved
    m = scorer.score(traj, [], [obj], stopped_on_own=True, collisions=0, timed_out=False)
    assert not m["success"] and m["ne"] > 3.3  # around the wall (straight line: 2.85 m)
    # drove the shortest path exactly: SPL 1, success
    field = g.distance_field(scorer.goal_cells([obj], (1.0, 0.5))[0])
    start = g.nearest_free(1.0, 0.5)
    path = [start]
    while field[path[-1]] > 0:
        r, c = path[-1]
        nb = [(r + dr, c + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr or dc)]
        path.append(min(nb, key=lambda rc: field[rc] if 0 <= rc[0] < 40 and 0 <= rc[1] < 100 else math.inf))
    traj = [(i * 0.1, *g.point(rc), 0.0) for i, rc in enumerate(path)]
    m = scorer.score(traj, [traj[-1]], [obj], stopped_on_own=True, collisions=0, timed_out=False)
    assert m["success"] and m["ne"] <= 0.01 and m["spl"] > 0.97 and m["os"]
    m2 = scorer.score(traj, [traj[-1]], [obj], stopped_on_own=True, collisions=1, timed_out=False)
    assert not m2["success"] and m2["spl"] == 0.0


def test_smoothness_and_wilson():
    straight = [(i, i * 0.01, 0.0, 0.0) for i in range(200)]
    zigzag = [(i, i * 0.025, 0.0433 * (i % 2), 0.0) for i in range(100)]
    assert smoothness(straight) == pytest.approx(1.0)
    assert smoothness(zigzag) < 0.5
    lo, hi = wilson(18, 20)
    assert 0.68 < lo < 0.9 and 0.95 < hi <= 1.0


@pytest.mark.slow
def test_smoke_suite_runs_and_writes_report(tmp_path):
    r = subprocess.run(NACBOT + ["bench", "--suite", "smoke", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["suite"] == "smoke" and len(rep["episodes"]) >= 4
    assert {"sr", "latency_ms", "by_level", "by_scene"} <= set(rep["summary"])
    assert (tmp_path / "report.md").read_text().startswith("# nacbot bench")
    lines = (tmp_path / "episodes.jsonl").read_text().splitlines()   # streamed as they finish
    assert sorted(json.loads(x)["id"] for x in lines) == sorted(e["id"] for e in rep["episodes"])
    # an interrupted run resumes: kept episodes are not run again (one line cut mid-write is tolerated)
    (tmp_path / "episodes.jsonl").write_text("\n".join(lines[:-1]) + "\n" + lines[-1][:20])
    r = subprocess.run(NACBOT + ["bench", "--suite", "smoke", "--out", str(tmp_path), "--resume"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    rep2 = json.loads((tmp_path / "report.json").read_text())
    assert rep2["summary"]["run"]["resumed"] == len(lines) - 1
    assert sorted(e["id"] for e in rep2["episodes"]) == sorted(e["id"] for e in rep["episodes"])


def test_goal_of_a_box_on_a_cabinet_against_a_thin_wall_is_on_the_cabinets_side():
    """The box's nearest reachable cells in a straight line are across the wall (wall 0.1 m + inflation is
    nearer than the cabinet's depth); NE is measured around walls, so a robot beside the cabinet is there."""
    occ = np.zeros((80, 80), bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    walls = occ.copy()
    walls[:60, 40:42] = True  # a thin wall x = 2.0-2.1 with a way round at the top (y > 3.0)
    occ |= walls
    occ[30:46, 30:40] = True  # a cabinet x = 1.5-2.0 against it, y = 1.5-2.3
    box = {"position": [1.9, 1.9, 0.95], "size": [0.2, 0.2, 0.2], "yaw": 0.0}  # on the cabinet, by the wall
    traj = [(0.0, 1.0, 1.0, 0.0), (50.0, 1.75, 1.3, math.pi / 2)]  # ends beside the cabinet, 0.5 m from the box
    old = NavScorer(GeodesicMap(occ, (0.0, 0.0), 0.05)).score(traj, [traj[-1]], [box], True, 0, False)
    new = NavScorer(GeodesicMap(occ, (0.0, 0.0), 0.05, walls=walls)).score(traj, [traj[-1]], [box], True, 0, False)
    assert old["ne"] > 2.0 and not old["success"]  # the straight-line nearest cells were behind the wall
    assert new["ne"] < 0.5 and new["success"]


def test_success_around_walls_is_a_diagnostic_beside_the_contracts_success():
    """A failure whose stop is within 1 m of g only when g is taken around walls is counted apart; SR keeps
    DESIGN sec. 6's straight-line g."""
    from agent.bench.report import full_summary
    eps = [{"id": "a", "level": "medium", "scene": "s", "success": False, "ne": 6.7, "os": False,
            "ne_around_walls": 0.05, "success_around_walls": True, "reason": "stopped 6.7 m from the goal"},
           {"id": "b", "level": "medium", "scene": "s", "success": False, "ne": 3.0, "os": False,
            "ne_around_walls": 3.0, "success_around_walls": False, "reason": "time limit"},
           {"id": "c", "level": "medium", "scene": "s", "success": True, "ne": 0.2, "os": True}]
    s = full_summary(eps)
    assert s["sr"] == pytest.approx(1 / 3, abs=1e-3)
    assert s["failure_analysis"]["success_around_walls_only"] == 1
