"""Render nacbot-vision's training set once to an npz cache: RGB-D frames of training scenes with
per-pixel targets (a tool above the node packages: it drives `sim`).

Frames are rendered at the camera's run-time size (SimConfig 320×240) and reduced the way the backend
reduces its input (vlmnode.learn.model.reduce_frame), so training and run time see the same pixels.
Lighting (ambient level, an extra directional light), wall and floor colours, robot poses and each frame's camera
mount (height and pitch, `RenderConfig.mount`; stored per frame as T_base_camera) are drawn from generators seeded
by the data seed: the same seed renders the same cache.
"""
from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from vlmnode.learn.classes import IGNORE, category_index, colour_index, material_index
from vlmnode.learn.model import INPUT_HW, reduce_frame, reduce_labels
from agent.training.perception_scenes import training_scene
from vlmnode.learn.data import CACHE_FORMAT, RenderConfig
from agent.core.geometry import planar


def _world(seed: int, rng: np.random.Generator, size_jitter: float = 0.0):
    """A World of training scene `seed` with randomised structure colours and lighting."""
    from sim import colors
    from sim.world import World
    scene = training_scene(seed, size_jitter=size_jitter)
    saved = dict(colors.STRUCTURE)
    try:
        for k in ("wall", "floor"):
            colors.STRUCTURE[k] = tuple(float(np.clip(c * rng.uniform(0.8, 1.15) + rng.normal(0, 0.03), 0, 1))
                                        for c in saved[k])
        world = World(scene)
    finally:
        colors.STRUCTURE.clear()
        colors.STRUCTURE.update(saved)
    amb = float(rng.uniform(0.3, 0.6))
    world._sp.set_ambient_light([amb, amb, amb])
    d = rng.normal(0, 1, 3)
    d[2] = -abs(d[2]) - 0.3
    world._sp.add_directional_light(d.tolist(), [float(rng.uniform(0.0, 0.35))] * 3, shadow=False)
    return world


def _poses(world, cfg: RenderConfig, rng: np.random.Generator) -> list[tuple[float, float, float]]:
    objs = [o for o in world.scene.objects if o.seg_id > 0]
    x0, y0, x1, y1 = world.scene.bounds()
    out: list[tuple[float, float, float]] = []
    tries = 0
    while len(out) < cfg.frames_per_scene and tries < cfg.frames_per_scene * 60:
        tries += 1
        if objs and rng.random() < cfg.facing_share:
            o = objs[int(rng.integers(len(objs)))]
            r, a = rng.uniform(cfg.min_dist, cfg.max_dist), rng.uniform(-math.pi, math.pi)
            x, y = o.position[0] + r * math.cos(a), o.position[1] + r * math.sin(a)
            yaw = math.atan2(o.position[1] - y, o.position[0] - x) + rng.normal(0, 0.25)
        else:
            x, y, yaw = rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-math.pi, math.pi)
        try:
            world.set_pose(x, y, yaw)
        except ValueError:
            continue
        out.append((x, y, yaw))
    return out


def render_dataset(cfg: RenderConfig, path: str, data_seed: int = 0,
                   log: Callable[[str], None] = print) -> dict:
    """Render every frame, write `path` (npz) and return its summary {frames, seconds, bytes}."""
    rng = np.random.default_rng([data_seed, 3])
    h, w = INPUT_HW
    n = cfg.scenes * cfg.frames_per_scene
    rng_m = np.random.default_rng([data_seed, 4])  # camera mounts (its own stream: poses stay as they were)
    x = np.zeros((n, h, w, 5), np.float16)  # r, g, b in [0, 1], depth m, height m
    tbc = np.zeros((n, 4, 4), np.float32)  # T_base_camera of each frame
    mount = np.zeros((n, 2), np.float32)  # (camera height m, pitch deg down) of each frame
    cls = np.zeros((n, h, w), np.uint8)
    inst = np.zeros((n, h, w), np.int16)
    col = np.full((n, h, w), IGNORE, np.uint8)
    mat = np.full((n, h, w), IGNORE, np.uint8)
    k = 0
    t0 = time.monotonic()
    for s in range(cfg.first_seed, cfg.first_seed + cfg.scenes):
        world = _world(s, rng, cfg.size_jitter)
        mcfg = cfg.mount_of_scene(s)
        try:
            lut_c = np.zeros(max(o.seg_id for o in world.scene.objects) + 1, np.uint8)
            lut_col, lut_mat = np.full_like(lut_c, IGNORE), np.full_like(lut_c, IGNORE)
            for o in world.scene.objects:
                lut_c[o.seg_id] = category_index(o.category)
                lut_col[o.seg_id] = colour_index(o.attributes)
                lut_mat[o.seg_id] = material_index(o.attributes)
            for p in _poses(world, cfg, rng):
                mount[k] = mcfg.draw(rng_m)
                world.T_base_camera = tbc[k] = mount_transform(*(float(v) for v in mount[k]))
                world._frame_cache = None  # the picture cache is keyed by the base pose only
                rgb, depth, seg = world.render(p)
                x[k] = reduce_frame(rgb, depth, world.K, planar(*p) @ world.T_base_camera)
                sg = reduce_labels(seg)
                cls[k], inst[k], col[k], mat[k] = lut_c[sg], sg, lut_col[sg], lut_mat[sg]
                k += 1
        finally:
            world.close()
        log(f"rendered scene {s}: {k}/{n} frames, {time.monotonic() - t0:.0f} s")
    x, cls, inst, col, mat, tbc, mount = x[:k], cls[:k], inst[:k], col[:k], mat[:k], tbc[:k], mount[:k]
    np.savez(path, x=x, cls=cls, inst=inst, col=col, mat=mat, t_base_cam=tbc, mount=mount, settings=cfg.key(),
             meta=np.array([cfg.first_seed, cfg.scenes, cfg.frames_per_scene, data_seed, CACHE_FORMAT]))
    import os
    return {"frames": int(k), "seconds": round(time.monotonic() - t0, 1), "bytes": os.path.getsize(path)}


def mount_transform(cam_z: float, pitch_deg: float) -> np.ndarray:
    """T_base_camera of the simulator's camera at height `cam_z` m, pitched `pitch_deg` down (the World's maths)."""
    from dataclasses import replace
    from types import SimpleNamespace
    from sim.config import SimConfig
    from sim.world import World
    cfg = replace(SimConfig(), cam_z=float(cam_z), cam_pitch_deg=float(pitch_deg)).validate()
    return World._camera_model(SimpleNamespace(cfg=cfg))[1].astype(np.float32)


def camera_model() -> tuple[np.ndarray, np.ndarray, tuple[int, int]]:
    """(K, T_base_camera, (H, W)) of the simulator's default camera (caches since format 3 keep each frame's own
    T_base_camera, which the instance classifier's features use; this one is the fallback of older caches)."""
    from types import SimpleNamespace
    from sim.config import SimConfig
    from sim.world import World
    cfg = SimConfig().validate()
    k, t = World._camera_model(SimpleNamespace(cfg=cfg))  # the same maths a World uses, without building one
    return k, t, (int(cfg.height), int(cfg.width))
