"""Can the robot's camera see a bench target at all? The most segmentation pixels over reachable poses.

From a low camera (the old 0.40 m mount) a flat thing far from the edges of a tall support shows as a
sliver or not at all; perception needs ``VlmConfig.min_mask_px`` (30) pixels. This renders the real camera
(``SimConfig``'s mount) from reachable poses on a grid around the object, facing it, and reports the best
pixel count: ``python -m agent.bench.visibility SUITE`` lists a suite's targets under the threshold (ground
truth, for reading the bench's failures; the robot never sees it). ``--ring SCENE:OBJECT ...`` counts, for
each mount given with ``--mount Z:PITCH``, the poses of a ring 0.8-5 m around each object that see it
with at least that many pixels.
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


RING_RADII = (0.8, 1.2, 1.6, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0)  # m from the object's centre
RING_BEARINGS = 16


def ring_pixels(world, object_id: str, radii=RING_RADII, bearings: int = RING_BEARINGS) -> list[tuple[float, int]]:
    """(ring radius m, segmentation pixels of the object) from each free pose of a ring around it (facing it)."""
    from agent.bench.geodesic import GeodesicMap
    from sim.groundtruth import occupancy_grid, seg_to_object
    sc = world.scene
    ids = [k for k, v in seg_to_object(sc).items() if v == object_id]
    o = next(x for x in sc.objects if x.id == object_id)
    grid, origin = occupancy_grid(sc, res=0.05)
    gm = GeodesicMap(grid, origin, 0.05, robot_radius=world.cfg.radius)
    out = []
    for r in radii:
        for k in range(bearings):
            a = 2.0 * math.pi * k / bearings
            x, y = o.position[0] + r * math.cos(a), o.position[1] + r * math.sin(a)
            i, j = gm.cell(x, y)
            if not (0 <= i < gm.free.shape[0] and 0 <= j < gm.free.shape[1]) or not gm.free[i, j]:
                continue
            try:
                world.set_pose(float(x), float(y), a + math.pi)
            except ValueError:  # inside an object's clearance the grid missed
                continue
            out.append((r, int(np.isin(world.render()[2], ids).sum())))
    return out


def ring_table(targets: list[str], mounts: list[tuple[float, float]], need: int) -> list[str]:
    """Markdown rows: per target and mount, free ring poses, poses with >= ``need`` px, the best count."""
    from sim.config import SimConfig
    from sim.scene import load_scene
    from sim.world import World
    rows = [f"| target | camera z (m) / pitch (deg) | free poses | poses >= {need} px | at radii (m) | best px |",
            "|---|---|---|---|---|---|"]
    for z, pitch in mounts:
        worlds: dict = {}
        for t in targets:
            scene, oid = t.rsplit(":", 1)
            w = worlds.get(scene) or worlds.setdefault(
                scene, World(load_scene(scene), SimConfig(cam_z=z, cam_pitch_deg=pitch)))
            px = ring_pixels(w, oid)
            ok = sorted(r for r, n in px if n >= need)
            span = f"{ok[0]:g}-{ok[-1]:g}" if ok else "-"
            best = max((n for _, n in px), default=0)
            rows.append(f"| {t} | {z:.2f} / {pitch:g} | {len(px)} | {len(ok)} | {span} | {best} |")
        for w in worlds.values():
            w.close()
    return rows


def main(argv: list[str] | None = None) -> int:
    import agent.bench  # noqa: F401  (registers every suite)
    from agent.bench.suites import EPISODE_SUITES
    from sim.scene import load_scene
    from sim.world import World
    from vlmnode.config import VlmConfig
    ap = argparse.ArgumentParser(prog="python -m agent.bench.visibility")
    ap.add_argument("suite", nargs="?", choices=sorted(EPISODE_SUITES))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ring", nargs="*", default=[], help="SCENE:OBJECT_ID targets for the ring count")
    ap.add_argument("--mount", nargs="*", default=[], help="Z:PITCH_DEG camera mounts (default: SimConfig's)")
    a = ap.parse_args(argv)
    need = VlmConfig().min_mask_px
    if a.ring:
        from sim.config import SimConfig
        d = SimConfig()
        mounts = [tuple(float(v) for v in m.split(":")) for m in a.mount] or [(d.cam_z, d.cam_pitch_deg)]
        print("\n".join(ring_table(a.ring, mounts, need)), flush=True)
        return 0
    if a.suite is None:
        ap.error("a suite or --ring targets are needed")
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
