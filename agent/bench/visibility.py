"""Can the robot's camera see a bench target at all? The most segmentation pixels over reachable poses.

The camera stands 0.40 m high, so a flat thing far from the edges of a tall support shows as a sliver
or not at all; perception needs ``VlmConfig.min_mask_px`` (30) pixels. This renders the real camera
from reachable poses on a grid around the object, facing it, and reports the best pixel count:
``python -m agent.bench.visibility SUITE`` lists a suite's targets under the threshold (ground truth,
for reading the bench's failures; the robot never sees it).
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np


def max_pixels(world, object_id: str, radius: float = 4.0, step: float = 0.4) -> tuple[int, tuple | None]:
    """(best pixel count, (x, y) it was seen from) over free poses within ``radius`` m, facing the object."""
    from agent.bench.geodesic import GeodesicMap
    from sim.groundtruth import occupancy_grid, seg_to_object
    sc = world.scene
    ids = [k for k, v in seg_to_object(sc).items() if v == object_id]
    o = next(x for x in sc.objects if x.id == object_id)
    grid, origin = occupancy_grid(sc, res=0.05)
    free = GeodesicMap(grid, origin, 0.05, robot_radius=0.2).free
    best: tuple[int, tuple | None] = (0, None)
    for x in np.arange(o.position[0] - radius, o.position[0] + radius + 1e-9, step):
        for y in np.arange(o.position[1] - radius, o.position[1] + radius + 1e-9, step):
            r, c = int((y - origin[1]) / 0.05), int((x - origin[0]) / 0.05)
            if not (0 <= r < free.shape[0] and 0 <= c < free.shape[1]) or not free[r, c]:
                continue
            world.set_pose(float(x), float(y), math.atan2(o.position[1] - y, o.position[0] - x))
            n = int(np.isin(world.render()[2], ids).sum())
            if n > best[0]:
                best = (n, (round(float(x), 2), round(float(y), 2)))
    return best


def main(argv: list[str] | None = None) -> int:
    import agent.bench  # noqa: F401  (registers every suite)
    from agent.bench.suites import EPISODE_SUITES
    from sim.scene import load_scene
    from sim.world import World
    from vlmnode.config import VlmConfig
    ap = argparse.ArgumentParser(prog="python -m agent.bench.visibility")
    ap.add_argument("suite", choices=sorted(EPISODE_SUITES))
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    need = VlmConfig().min_mask_px
    worlds: dict = {}
    seen: dict = {}
    for ep in EPISODE_SUITES[a.suite](a.seed):
        for oid in ep.goal.get("object_ids") or []:
            key = (ep.scene, oid)
            if key not in seen:
                w = worlds.get(ep.scene) or worlds.setdefault(ep.scene, World(load_scene(ep.scene)))
                seen[key] = max_pixels(w, oid)
            n, where = seen[key]
            if n < need:
                print(f"{ep.id}: {oid} at most {n} px (from {where}); perception needs {need}", flush=True)
    for w in worlds.values():
        w.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
