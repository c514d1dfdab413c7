"""Planner benchmark: our A* vs pyastar2d on procedural indoor grids, and the TEB cycle rate.

``run_planner_bench()`` returns the planner suite summary of DESIGN §6:
``{"nacbot_ms", "pyastar2d_ms", "ratio", "cost_ratio", "teb_hz"}`` plus extras.
Both planners run on the same grids in the same process after warm-up.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ten.config import TenConfig
from ten.costmap import inflate


def indoor_grid(size: int = 1000, seed: int = 0, resolution: float = 0.05,
                sealed_room: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """A (size, size) occupancy mask of rooms, doors and furniture; returns (occupied, free_mask).

    With ``sealed_room`` one room has no doors (for unreachable-goal tests); the
    second return value then marks that room's interior.
    """
    rng = np.random.default_rng(seed)
    occ = np.zeros((size, size), bool)
    t = max(2, int(round(0.15 / resolution)))          # wall thickness
    door = max(4, int(round(0.9 / resolution)))        # door width
    occ[:t, :] = occ[-t:, :] = occ[:, :t] = occ[:, -t:] = True
    rooms: list[tuple[int, int, int, int]] = []
    min_room = int(round(3.0 / resolution))

    def split(r0, c0, r1, c1, depth):
        h, w = r1 - r0, c1 - c0
        if depth > 6 or (h < 2 * min_room and w < 2 * min_room):
            rooms.append((r0, c0, r1, c1))
            return
        vertical = w > h if abs(w - h) > min_room // 2 else bool(rng.random() < 0.5)
        if vertical and w >= 2 * min_room:
            cut = int(rng.integers(c0 + min_room, c1 - min_room + 1))
            occ[r0:r1, cut:cut + t] = True
            for _ in range(1 + int(h > 6 * min_room)):
                d0 = int(rng.integers(r0 + t, max(r0 + t + 1, r1 - door - t)))
                occ[d0:d0 + door, cut:cut + t] = False
            split(r0, c0, r1, cut, depth + 1)
            split(r0, cut + t, r1, c1, depth + 1)
        elif h >= 2 * min_room:
            cut = int(rng.integers(r0 + min_room, r1 - min_room + 1))
            occ[cut:cut + t, c0:c1] = True
            for _ in range(1 + int(w > 6 * min_room)):
                d0 = int(rng.integers(c0 + t, max(c0 + t + 1, c1 - door - t)))
                occ[cut:cut + t, d0:d0 + door] = False
            split(r0, c0, cut, c1, depth + 1)
            split(cut + t, c0, r1, c1, depth + 1)
        else:
            rooms.append((r0, c0, r1, c1))

    split(t, t, size - t, size - t, 0)
    for (r0, c0, r1, c1) in rooms:  # furniture: a few boxes per room, away from walls
        for _ in range(int(rng.integers(1, 4))):
            bh, bw = int(rng.integers(8, 30)), int(rng.integers(8, 30))
            if r1 - r0 <= bh + 31 or c1 - c0 <= bw + 31:
                continue
            rr = int(rng.integers(r0 + 15, r1 - bh - 15))
            cc = int(rng.integers(c0 + 15, c1 - bw - 15))
            occ[rr:rr + bh, cc:cc + bw] = True
    sealed = np.zeros_like(occ)
    if sealed_room:
        r0, c0, r1, c1 = rooms[int(rng.integers(len(rooms)))]
        occ[max(r0 - t, 0):r0 + t, c0:c1] = True
        occ[r1 - t:r1 + t, c0:c1] = True
        occ[r0:r1, max(c0 - t, 0):c0 + t] = True
        occ[r0:r1, c1 - t:c1 + t] = True
        sealed[r0 + t:r1 - t, c0 + t:c1 - t] = True
    return occ, sealed


def _free_cell(rng: np.random.Generator, w: np.ndarray, mask: np.ndarray | None = None) -> tuple[int, int]:
    ok = np.isfinite(w) & (w < 1.5)
    if mask is not None:
        ok &= mask
    cells = np.flatnonzero(ok)
    i = int(cells[rng.integers(len(cells))])
    return divmod(i, w.shape[1])


def _time(fn, *args) -> tuple[float, object]:
    t0 = time.perf_counter()
    out = fn(*args)
    return (time.perf_counter() - t0) * 1e3, out


def bench_astar(grid_size: int = 1000, trials: int = 20, seed: int = 0) -> dict:
    """Median times (ms) of ours vs pyastar2d on reachable and unreachable goals."""
    import pyastar2d
    from ten.planning import astar, astar_result, connectivity_labels, path_cost

    cfg = TenConfig()
    rng = np.random.default_rng(seed)
    ours, ours_compat, ref, cost_ratio, cost_ratio_octile = [], [], [], [], []
    un_ours, un_ref, un_labels, un_labelled, label_ms = [], [], [], [], []
    min_sep = grid_size * 0.5
    for k in range(trials):
        occ, sealed = indoor_grid(grid_size, seed=seed * 1000 + k, sealed_room=True)
        w, _ = inflate(occ, 0.05, cfg)
        outside = ~sealed
        for _ in range(100):
            s, g = _free_cell(rng, w, outside), _free_cell(rng, w, outside)
            if math.dist(s, g) >= min_sep:
                break
        if k == 0:  # warm-up, not timed
            astar(w, s, g)
            pyastar2d.astar_path(w, s, g, allow_diagonal=True)
        t_ref, p_ref = _time(pyastar2d.astar_path, w, s, g, True)
        t_our, p_our = _time(astar, w, s, g)
        t_cmp, r_cmp = _time(lambda: astar_result(w, s, g, metric="pyastar2d"))
        if p_ref is None or p_our is None:
            continue
        ref.append(t_ref)
        ours.append(t_our)
        ours_compat.append(t_cmp)
        c_ref = path_cost(w, p_ref, "pyastar2d")
        cost_ratio.append(path_cost(w, r_cmp.path, "pyastar2d") / c_ref)
        cost_ratio_octile.append(path_cost(w, p_our, "octile") / path_cost(w, p_ref, "octile"))
        if sealed.any():  # unreachable: goal inside the sealed room
            gu = _free_cell(rng, np.where(sealed, w, np.inf).astype(np.float32))
            t_r, pr = _time(pyastar2d.astar_path, w, s, gu, True)
            t_o, po = _time(astar, w, s, gu)
            t_l, lab = _time(connectivity_labels, w)  # what the costmap keeps: made once per costmap
            t_q, pq = _time(lambda: astar(w, s, gu, labels=lab))
            if pr is None and po is None and pq is None:
                un_ref.append(t_r)
                un_ours.append(t_o)
                un_labels.append(t_q)
                un_labelled.append(t_l + t_q)
                label_ms.append(t_l)
    med = lambda a: float(np.median(a)) if a else float("nan")  # noqa: E731
    return {
        "nacbot_ms": med(ours), "pyastar2d_ms": med(ref),
        "ratio": med(ours) / med(ref) if ref else float("nan"),
        "cost_ratio": float(np.max(cost_ratio)) if cost_ratio else float("nan"),
        "ratio_pyastar2d_metric": med(ours_compat) / med(ref) if ref else float("nan"),
        "octile_cost_ratio": float(np.median(cost_ratio_octile)) if cost_ratio_octile else float("nan"),
        "unreachable_nacbot_ms": med(un_ours), "unreachable_pyastar2d_ms": med(un_ref),  # exhaustive A*
        "unreachable_ratio": med(un_labels) / med(un_ref) if un_ref else float("nan"),
        "unreachable_labels_ms": med(un_labels), "labels_ms": med(label_ms),
        "unreachable_ratio_labelling_included": med(un_labelled) / med(un_ref) if un_ref else float("nan"),
        "unreachable_ratio_exhaustive": med(un_ours) / med(un_ref) if un_ref else float("nan"),
        "trials": len(ref), "grid_size": grid_size,
    }


def bench_teb(cycles: int = 60, seed: int = 0) -> dict:
    """TEB cycles per second on a 3 m horizon through a cluttered corridor."""
    from ten.costmap import build_costmap
    from ten.teb import TebPlanner

    cfg = TenConfig()
    rng = np.random.default_rng(seed)
    occ = np.zeros((120, 120), bool)
    occ[:3, :] = occ[-3:, :] = occ[:, :3] = occ[:, -3:] = True
    for _ in range(8):
        r, c = rng.integers(20, 100, 2)
        occ[r:r + 4, c:c + 4] = True
    cm = build_costmap(occ, 0.05, (0.0, 0.0), cfg)
    xs = np.linspace(0.4, 5.6, 60)
    path = np.stack([xs, 3.0 + 0.4 * np.sin(xs)], axis=1)
    teb = TebPlanner(cfg)
    pose = (0.4, 3.0, 0.0)
    teb.plan(pose, (0.0, 0.0), path, cm)  # warm-up
    times = []
    for i in range(cycles):
        t0 = time.perf_counter()
        teb.plan(pose, (0.1, 0.0), path, cm)
        times.append(time.perf_counter() - t0)
    mean = float(np.mean(times))
    return {"teb_hz": 1.0 / mean, "teb_ms_mean": mean * 1e3, "teb_ms_p95": float(np.percentile(times, 95)) * 1e3,
            "teb_poses": int(teb.last_band_size)}


def run_planner_bench(grid_size: int = 1000, trials: int = 20, seed: int = 0) -> dict:
    """The `nacbot bench --suite planner` summary (contract keys first, extras after)."""
    out = bench_astar(grid_size, trials, seed)
    out.update(bench_teb(seed=seed))
    keys = ["nacbot_ms", "pyastar2d_ms", "ratio", "cost_ratio", "teb_hz"]
    return {k: out[k] for k in keys} | {k: v for k, v in out.items() if k not in keys}
