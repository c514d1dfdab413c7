"""`nacbot train perception --stage instances`: the whole-instance classifier on the training caches (a tool above
the node packages: it renders the extra cache and takes the simulator's camera model, which caches do not store).

Training instances: the network's cache (gen:1,000,000–1,000,083; its last scenes 1,000,084–089 validate) and a
second cache of scenes the network never saw (EXTRA_SCENES: gen:1,000,110–1,000,199), so that most of the
classifier's data shows the network's features as they are at run time, not on its own training frames.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

from vlmnode.learn.data import RenderConfig
from vlmnode.learn.train import TrainConfig, load_cache
from vlmnode.learn.train_instances import InstanceConfig, train_instances

EXTRA_SCENES = RenderConfig(first_seed=1_000_110, scenes=90, frames_per_scene=40, fixed_last=0)  # all training data


def train_instance_stage(cfg: TrainConfig, log: Callable[[str], None] = print) -> dict:
    """Train the classifier next to cfg.out's network weights (caches rendered now when missing)."""
    from agent.training.perception_render import camera_model, render_dataset
    data, _ = load_cache(cfg, log, render_dataset)
    more_cfg = TrainConfig(seed=cfg.seed, render=dataclasses.replace(EXTRA_SCENES))
    more, _ = load_cache(more_cfg, log, render_dataset)
    k, t_base_cam, shape = camera_model()
    feats = cfg.cache.replace(".npz", "_instances.npz")  # next to the network's cache, outside the tree
    icfg = InstanceConfig(seed=cfg.seed, out=cfg.out, val_scenes=cfg.val_scenes, features=feats)
    return train_instances(icfg, data, cfg.render.frames_per_scene, k, t_base_cam, shape, log=log, extra=(more,))
