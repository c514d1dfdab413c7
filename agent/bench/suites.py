"""Episode suites, registered by name with a decorator (as ManiSkill registers tasks).

Suites are generated deterministically from the scenes and a seed, so the same
command gives the same episodes on every machine.
"""
from __future__ import annotations

import math
import random
from typing import Callable

import numpy as np

from agent.bench.episodes import Episode

EPISODE_SUITES: dict[str, Callable[[int], list[Episode]]] = {}

NAV_TEMPLATES = ["go to the {d}", "take me to the {d}", "navigate to the {d}", "please go to the {d}",
                 "can you go to the {d}", "drive to the {d}", "head over to the {d}", "move to the {d}"]
SEQ_TEMPLATES = ["go to the {a}, then the {b}", "go to the {a} and then to the {b}",
                 "first go to the {a}, then go to the {b}"]
SEQ3_TEMPLATES = ["go to the {a}, then the {b}, then the {c}"]
SKIP_TARGETS = {"wall", "floor", "ceiling"}


def register_suite(name: str) -> Callable:
    def deco(fn: Callable[[int], list[Episode]]) -> Callable[[int], list[Episode]]:
        EPISODE_SUITES[name] = fn
        return fn
    return deco


def describe_object(obj, objects) -> str | None:
    """The shortest description that picks ``obj`` out uniquely (category, attribute, room)."""
    same = [o for o in objects if o.category == obj.category]
    if len(same) == 1:
        return obj.category
    for a in obj.attributes:
        if sum(1 for o in same if a in o.attributes) == 1:
            return f"{a} {obj.category}"
    if obj.room and sum(1 for o in same if o.room == obj.room) == 1:
        return f"{obj.category} in the {obj.room.replace('_', ' ')}"
    for a in obj.attributes:
        if obj.room and sum(1 for o in same if a in o.attributes and o.room == obj.room) == 1:
            return f"{a} {obj.category} in the {obj.room.replace('_', ' ')}"
    return None


class SceneSampler:
    """Free start poses and visibility for generating episodes on one scene."""

    def __init__(self, scene_name: str):
        from agent.bench.geodesic import GeodesicMap
        from sim.groundtruth import occupancy_grid
        from sim.scene import load_scene
        self.scene = load_scene(scene_name)
        grid, origin = occupancy_grid(self.scene, res=0.05)
        self.gmap = GeodesicMap(grid, origin, 0.05, robot_radius=0.25)  # start well clear of obstacles
        # only the free space the robot can reach from the scene's own start: inside the building
        home = self.gmap.nearest_free(self.scene.start[0], self.scene.start[1])
        inside = np.isfinite(self.gmap.distance_field([home]))
        self.free_cells = np.argwhere(self.gmap.free & inside)
        self.targets = [o for o in self.scene.objects if o.category not in SKIP_TARGETS
                        and describe_object(o, self.scene.objects)]

    def visible(self, pose: tuple[float, float, float]) -> set[str]:
        from sim.groundtruth import visible_objects
        return set(visible_objects(self.scene, pose))

    def starts(self, rnd: random.Random, tries: int = 4000):
        """Up to ``tries`` random free start poses with the objects visible from each: (pose, visible ids)."""
        for _ in range(tries):
            pose = self.random_pose(rnd)
            yield pose, self.visible(pose)

    def random_pose(self, rnd: random.Random) -> tuple[float, float, float]:
        r, c = self.free_cells[rnd.randrange(len(self.free_cells))]
        x, y = self.gmap.point((int(r), int(c)))
        return (round(x, 3), round(y, 3), round(rnd.uniform(-math.pi, math.pi), 3))


def _nav_episodes(scene_name: str, level: str, n: int, seed: int, prefix: str) -> list[Episode]:
    rnd = random.Random(f"{scene_name}:{level}:{seed}")
    s = SceneSampler(scene_name)
    eps: list[Episode] = []
    for pose, vis in s.starts(rnd):
        if len(eps) >= n:
            break
        if level == "easy":
            cands = [o for o in s.targets if o.id in vis]
        else:
            cands = [o for o in s.targets if o.id not in vis]
        if not cands:
            continue
        if level == "hard":
            k = 2 if rnd.random() < 0.6 else 3
            if len(s.targets) < k:
                continue
            picks = rnd.sample(s.targets, k)
            if picks[0].id in vis and rnd.random() < 0.5:
                continue
            descs = [describe_object(o, s.scene.objects) for o in picks]
            tpl = rnd.choice(SEQ_TEMPLATES if k == 2 else SEQ3_TEMPLATES)
            text = tpl.format(a=descs[0], b=descs[1], c=descs[2] if k == 3 else "")
            goal = {"object_ids": [o.id for o in picks]}
            limit = 420.0
        else:
            o = rnd.choice(cands)
            text = rnd.choice(NAV_TEMPLATES).format(d=describe_object(o, s.scene.objects))
            goal = {"object_ids": [o.id]}
            limit = 240.0 if level == "medium" else 150.0
        eps.append(Episode(id=f"{prefix}-{scene_name.replace(':', '')}-{level}-{len(eps):02d}",
                           scene=scene_name, start=list(pose), turns=[text], level=level,
                           goal=goal, time_limit=limit))
    return eps


@register_suite("nav")
def nav_suite(seed: int = 0, per_cell: int = 20) -> list[Episode]:
    """Hi-Nav's protocol: easy / medium / hard × office, apartment, lab × ``per_cell`` (Hi-Nav runs 20 trials
    per level), plus the same levels on three unseen gen: scenes, ``per_cell // 6`` each (207 episodes)."""
    eps: list[Episode] = []
    for scene in ("office", "apartment", "lab"):
        for level in ("easy", "medium", "hard"):
            eps += _nav_episodes(scene, level, per_cell, seed, "nav")
    for scene in ("gen:101", "gen:102", "gen:103"):
        for level in ("easy", "medium", "hard"):
            eps += _nav_episodes(scene, level, max(1, per_cell // 6), seed, "unseen")
    return eps


@register_suite("smoke")
def smoke_suite(seed: int = 0) -> list[Episode]:
    """A handful of episodes for CI: one easy, one medium, one describe, one question."""
    eps = _nav_episodes("demo", "easy", 1, seed, "smoke") + _nav_episodes("demo", "medium", 1, seed, "smoke")
    eps.append(Episode(id="smoke-describe", scene="demo", start=None, turns=["what do you see"],
                       level="describe", goal={"answer_contains": ["see"]}, time_limit=60.0))
    eps.append(Episode(id="smoke-state", scene="demo", start=None, turns=["where are you"],
                       level="chat", goal={"answer_contains": []}, time_limit=60.0))
    return eps


@register_suite("describe")
def describe_suite(seed: int = 0, n: int = 10) -> list[Episode]:
    """'What do you see' from random poses: CHAIR-i and recall against the true view."""
    eps: list[Episode] = []
    for scene in ("office", "apartment", "lab"):
        rnd = random.Random(f"describe:{scene}:{seed}")
        s = SceneSampler(scene)
        while sum(1 for e in eps if e.scene == scene) < n:
            pose = s.random_pose(rnd)
            if not s.visible(pose):
                continue
            eps.append(Episode(id=f"describe-{scene}-{len(eps):02d}", scene=scene, start=list(pose),
                               turns=[rnd.choice(["what do you see", "what's in front of you",
                                                  "describe what you see"])],
                               level="describe", goal={"answer_contains": []}, time_limit=60.0))
    return eps
import agent.bench.suite_paraphrase  # noqa: E402,F401  (registers paraphrase, paraphrase-sample, nav-sample)
import agent.bench.suite_rooms  # noqa: E402,F401  (registers rooms)
