"""The `search` suite: find an object that is out of view at the start (Hi-Nav "medium"), TEN issue H.

Sampled like the `nav` suite's medium level (random free start, target not visible
from it) on office, apartment, lab and unseen gen: scenes, but phrased as a search
("find the blue box") so the LLMNode sends a `find` directive and the TEN explores.
Targets are named by category and attributes only (no room words: the robot does
not know the rooms of an unseen building). The Hi-Nav Table 5 ablation is the TEN
switch: ``nacbot bench --suite search --ten search_guidance=frontier``; ``--suite search-arms`` runs
every `search` episode under both arms in one run (paired; the report's ``arm_pairs`` gives the difference).
"""
from __future__ import annotations

import random

from agent.bench.episodes import Episode
from agent.bench.suites import SceneSampler, describe_object, register_suite

FIND_TEMPLATES = ["find the {d}", "look for the {d}", "search for the {d}", "can you find the {d}"]
LIMIT = 300.0  # s of sim time per episode


def search_episodes(scene_name: str, n: int, seed: int, prefix: str = "search") -> list[Episode]:
    """``n`` medium-level find episodes on one scene (deterministic for a seed)."""
    rnd = random.Random(f"search:{scene_name}:{seed}")
    s = SceneSampler(scene_name)
    eps: list[Episode] = []
    for pose, vis in s.starts(rnd):
        if len(eps) >= n:
            break
        if s.scene.rooms and s.scene.room_at(pose[0], pose[1]) is None:
            continue  # inside the building only
        cands = [o for o in s.targets if o.id not in vis]
        cands = [o for o in cands if " in the " not in (describe_object(o, s.scene.objects) or " in the ")]
        if not cands:
            continue
        o = rnd.choice(cands)
        text = rnd.choice(FIND_TEMPLATES).format(d=describe_object(o, s.scene.objects).replace("_", " "))
        eps.append(Episode(id=f"{prefix}-{scene_name.replace(':', '')}-medium-{len(eps):02d}", scene=scene_name,
                           start=list(pose), turns=[text], level="medium", goal={"object_ids": [o.id]},
                           time_limit=LIMIT))
    return eps


@register_suite("search")
def search_suite(seed: int = 0, per_scene: int = 6) -> list[Episode]:
    """Medium (target out of view) find episodes: office, apartment, lab + gen:101..103."""
    eps: list[Episode] = []
    for scene in ("office", "apartment", "lab"):
        eps += search_episodes(scene, per_scene, seed)
    for scene in ("gen:101", "gen:102", "gen:103"):
        eps += search_episodes(scene, max(1, per_scene // 2), seed, prefix="unseen")
    return eps


ARMS = ("interest", "frontier")  # ten.search.GUIDANCE, interest first: report diff = interest - frontier


@register_suite("search-arms")
def search_arms_suite(seed: int = 0) -> list[Episode]:
    """The `search` suite twice, once per guidance arm (Hi-Nav Table 5 ablation on the same episodes)."""
    eps: list[Episode] = []
    for e in search_suite(seed):
        for arm in ARMS:
            eps.append(Episode(id=f"{e.id}@{arm}", scene=e.scene, start=e.start, turns=e.turns, level=e.level,
                               goal=e.goal, time_limit=e.time_limit,
                               extra={"arm": arm, "pair": e.id, "ten": {"search_guidance": arm}}))
    return eps


@register_suite("search-typed")
def search_typed_suite(seed: int = 0, per_scene: int = 3) -> list[Episode]:
    """Find episodes in typed generated buildings (gen:10001..10006, sim/gen.py TYPED_SEEDS): rooms hold what
    their type holds, 20 % of small things misplaced, so where-things-usually-are priors can be right or wrong."""
    eps: list[Episode] = []
    for k in range(1, 7):
        eps += search_episodes(f"gen:{10000 + k}", per_scene, seed, prefix="typed")
    return eps


@register_suite("search-smoke")
def search_smoke_suite(seed: int = 0) -> list[Episode]:
    """Two search episodes (demo and one gen: scene) for a quick check of both guidance modes."""
    return search_episodes("demo", 1, seed) + search_episodes("gen:101", 1, seed, prefix="unseen")
