"""Dialogue and locate suites: clarification when (and only when) needed; "where is X"."""
from __future__ import annotations

import random

from agent.bench.episodes import Episode
from agent.bench.suites import SceneSampler, describe_object, register_suite


@register_suite("dialogue")
def dialogue_suite(seed: int = 0, per_scene: int = 8) -> list[Episode]:
    """An ambiguous request, answered by the user, vs an unambiguous control (clarify: false).

    The target category is in view several times at the start, so the robot knows
    every candidate; the answer names what tells the chosen one apart.
    """
    eps: list[Episode] = []
    for scene in ("office", "apartment", "lab"):
        rnd = random.Random(f"dialogue:{scene}:{seed}")
        s = SceneSampler(scene)
        made, tries = 0, 0
        while made < per_scene and tries < 3000:
            tries += 1
            pose = s.random_pose(rnd)
            vis = s.visible(pose)
            by_cat: dict[str, list] = {}
            for o in s.scene.objects:
                if o.id in vis and o.category not in ("wall", "window", "door"):
                    by_cat.setdefault(o.category, []).append(o)
            multi = [(c, objs) for c, objs in by_cat.items() if len(objs) >= 2]
            if not multi:
                continue
            cat, objs = rnd.choice(multi)
            target = rnd.choice(objs)
            attr = next((a for a in target.attributes if sum(1 for o in objs if a in o.attributes) == 1), None)
            if attr is None:
                continue
            if made % 2 == 0:
                turns, clarify = [f"go to the {cat}", f"the {attr} one"], True
            else:
                turns, clarify = [f"go to the {attr} {cat}"], False
            eps.append(Episode(id=f"dialogue-{scene}-{made:02d}", scene=scene, start=list(pose), turns=turns,
                               level="dialogue", goal={"object_ids": [target.id], "clarify": clarify},
                               time_limit=200.0))
            made += 1
    return eps


@register_suite("locate")
def locate_suite(seed: int = 0, per_scene: int = 6) -> list[Episode]:
    """'Where is the X?' for an object the robot has seen: the answer names its room."""
    eps: list[Episode] = []
    for scene in ("office", "apartment", "lab"):
        rnd = random.Random(f"locate:{scene}:{seed}")
        s = SceneSampler(scene)
        made, tries = 0, 0
        while made < per_scene and tries < 3000:
            tries += 1
            pose = s.random_pose(rnd)
            vis = [o for o in s.targets if o.id in s.visible(pose) and o.room]
            if not vis:
                continue
            o = rnd.choice(vis)
            d = describe_object(o, s.scene.objects)
            if " in the " in d:  # the question would give the answer away
                continue
            q = rnd.choice(["where is the {d}", "where's the {d}?", "have you seen the {d}?"]).format(d=d)
            eps.append(Episode(id=f"locate-{scene}-{made:02d}", scene=scene, start=list(pose),
                               turns=["what do you see", q], level="locate",
                               goal={"answer_contains": [o.room.replace("_", " ")]}, time_limit=60.0))
            made += 1
    return eps
