"""A* planner: optimality against a brute-force reference, pyastar2d parity, unreachable goals, caps, bad input."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ten.planning import PlannerCapExceeded, astar, astar_result, path_cost


def _reference_cost(w: np.ndarray, s, g, metric: str) -> float:
    """Dijkstra on an explicit graph with the same move rules (the reference)."""
    H, W = w.shape
    rows, cols, vals = [], [], []
    for r in range(H):
        for c in range(W):
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    if dr == dc == 0:
                        continue
                    rr, cc = r + dr, c + dc
                    if not (0 <= rr < H and 0 <= cc < W) or not np.isfinite(w[rr, cc]):
                        continue
                    diag = dr != 0 and dc != 0
                    if metric == "octile" and diag and (not np.isfinite(w[r, cc]) or not np.isfinite(w[rr, c])):
                        continue
                    step = math.sqrt(2) if (diag and metric == "octile") else 1.0
                    rows.append(r * W + c)
                    cols.append(rr * W + cc)
                    vals.append(float(w[rr, cc]) * step)
    G = csr_matrix((vals, (rows, cols)), shape=(H * W, H * W))
    d = dijkstra(G, indices=s[0] * W + s[1])
    return float(d[g[0] * W + g[1]])


def _random_grid(rng, H, W, p_block=0.25):
    w = (1.0 + 4.0 * rng.random((H, W))).astype(np.float32)
    w[rng.random((H, W)) < p_block] = np.inf
    return w


@pytest.mark.parametrize("metric", ["octile", "pyastar2d"])
def test_optimal_against_reference_on_small_grids(metric):
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(40):
        H, W = rng.integers(3, 14, 2)
        w = _random_grid(rng, H, W)
        s, g = (0, 0), (int(H - 1), int(W - 1))
        w[s] = w[g] = 1.0
        ref = _reference_cost(w, s, g, metric)
        res = astar_result(w, s, g, metric=metric)
        if not np.isfinite(ref):
            assert res.path is None and res.status == "unreachable"
            continue
        checked += 1
        assert res.path is not None
        assert tuple(res.path[0]) == s and tuple(res.path[-1]) == g
        assert res.path.dtype.kind == "i" and res.path.shape[1] == 2
        assert path_cost(w, res.path, metric) == pytest.approx(ref, rel=1e-4)
        assert res.cost == pytest.approx(ref, rel=1e-4)
    assert checked > 10


def test_same_cost_as_pyastar2d():
    pyastar2d = pytest.importorskip("pyastar2d")
    rng = np.random.default_rng(2)
    for _ in range(30):
        w = _random_grid(rng, 30, 30)
        s, g = (1, 1), (28, 27)
        w[s] = w[g] = 1.0
        ref = pyastar2d.astar_path(w, s, g, allow_diagonal=True)
        ours = astar(w, s, g, metric="pyastar2d")
        assert (ref is None) == (ours is None)
        if ref is not None:
            assert path_cost(w, ours, "pyastar2d") == pytest.approx(path_cost(w, ref, "pyastar2d"), rel=1e-5)


def test_no_corner_cutting_in_default_metric():
    w = np.ones((3, 3), np.float32)
    w[0, 1] = np.inf  # blocks the corner between (0,0) and (1,1)... and (0,2)
    w[1, 0] = np.inf
    assert astar(w, (0, 0), (2, 2)) is None  # the only exit is a diagonal squeezing past two blocks
    p = astar(w, (0, 0), (2, 2), metric="pyastar2d")  # pyastar2d's rules allow it
    assert p is not None and len(p) == 3
    w2 = np.ones((3, 3), np.float32)
    w2[1, 1] = np.inf
    p2 = astar(w2, (0, 1), (1, 2))
    steps = np.abs(np.diff(p2, axis=0)).sum(axis=1)
    assert (steps == 1).all()  # had to go around the corner of the blocked centre


def test_unreachable_goal_and_blocked_goal():
    w = np.ones((20, 20), np.float32)
    w[:, 10] = np.inf
    res = astar_result(w, (5, 2), (5, 15))
    assert res.path is None and res.status == "unreachable" and "not reachable" in res.reason
    assert res.expanded == 200 - 1 or res.expanded > 100  # explored the whole left half
    res2 = astar_result(w, (5, 2), (5, 10))
    assert res2.path is None and "blocked" in res2.reason


def test_expansion_cap_gives_reason():
    w = np.ones((200, 200), np.float32)
    res = astar_result(w, (0, 0), (199, 199), max_expansions=50)
    assert res.status == "capped" and "50" in res.reason and res.path is None
    with pytest.raises(PlannerCapExceeded):
        astar(w, (0, 0), (199, 199), max_expansions=50)
    assert astar(w, (0, 0), (199, 199)) is not None  # no cap: found


def test_start_equals_goal_and_bad_input():
    w = np.ones((5, 5), np.float32)
    p = astar(w, (2, 2), (2, 2))
    assert p.tolist() == [[2, 2]]
    with pytest.raises(ValueError, match="float32"):
        astar(np.ones((5, 5)), (0, 0), (4, 4))
    with pytest.raises(ValueError, match="outside"):
        astar(w, (0, 0), (9, 9))
    bad = w.copy()
    bad[0, 1] = 0.5
    bad[1, 0] = 0.5
    bad[1, 1] = 0.5
    with pytest.raises(ValueError, match=">= 1"):
        astar(bad, (0, 0), (4, 4))
    nan = w.copy()
    nan[2, :] = np.nan
    with pytest.raises(ValueError, match="nan"):
        astar(nan, (0, 0), (4, 4))
    with pytest.raises(ValueError, match="metric"):
        astar(w, (0, 0), (4, 4), metric="manhattan")


def test_costlier_band_is_avoided():
    w = np.ones((30, 30), np.float32)
    w[10:20, 5:25] = 20.0  # an expensive zone between start and goal
    p = astar(w, (15, 0), (15, 29))
    assert np.all(w[p[:, 0], p[:, 1]] == 1.0)  # went around


def test_bench_summary_keys_small():
    from ten.bench import run_planner_bench
    out = run_planner_bench(grid_size=200, trials=3, seed=0)
    for k in ("nacbot_ms", "pyastar2d_ms", "ratio", "cost_ratio", "teb_hz"):
        assert k in out and math.isfinite(out[k])
    assert out["cost_ratio"] <= 1.01
    assert out["teb_hz"] > 0


@pytest.mark.parametrize("metric", ["octile", "pyastar2d"])
def test_connectivity_labels_answer_unreachable_exactly_as_the_search_does(metric):
    from ten.planning import connectivity_labels
    rng = np.random.default_rng(7)
    seen = {"found": 0, "unreachable": 0}
    for _ in range(30):
        w = _random_grid(rng, 14, 14, p_block=0.4)
        lab = connectivity_labels(w, metric)
        for _ in range(6):
            s, g = tuple(rng.integers(0, 14, 2)), tuple(rng.integers(0, 14, 2))
            if s == g or not np.isfinite(w[s]):
                continue
            plain = astar_result(w, s, g, metric=metric)
            fast = astar_result(w, s, g, metric=metric, labels=lab)
            assert (plain.path is None) == (fast.path is None), (s, g)
            if plain.path is not None:
                assert fast.cost == plain.cost
            elif np.isfinite(w[g]):
                assert fast.expanded == 0 and "another connected region" in fast.reason
            seen[plain.status] = seen.get(plain.status, 0) + 1
    assert seen["found"] > 10 and seen["unreachable"] > 10  # both cases were exercised


def test_costmap_keeps_its_labels_and_a_wall_splits_them():
    from ten.config import TenConfig
    from ten.costmap import build_costmap
    occ = np.zeros((60, 60), bool)
    occ[:, 30] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), TenConfig())
    lab = cm.labels()
    assert lab is cm.labels()  # made once
    assert lab[30, 5] != lab[30, 55] and lab[30, 5] > 0 and lab[30, 55] > 0
    res = astar_result(cm.weights, (30, 5), (30, 55), labels=lab)
    assert res.status == "unreachable" and res.expanded == 0
    with pytest.raises(ValueError, match="shape"):
        astar_result(cm.weights, (30, 5), (30, 55), labels=lab[:10])
