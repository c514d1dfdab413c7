"""Typed generated buildings (gen:10000..999999): contents fit the room type, with a share misplaced."""
from __future__ import annotations

import json

from sim.gen import SMALL_BY_ROOM, TYPED_SEEDS, generate_spec
from sim.scene import load_scene


def _kind(room: str) -> str:
    return room.rsplit("_", 1)[0]


def test_typed_rooms_hold_what_their_type_holds_and_some_things_are_misplaced():
    fitting = misplaced = 0
    kitchens = labs = 0
    for seed in range(10_000, 10_012):
        s = load_scene(f"gen:{seed}")
        by_room: dict[str, list[str]] = {}
        for o in s.objects:
            by_room.setdefault(o.room or "", []).append(o.category)
            if o.support and o.room and _kind(o.room) in SMALL_BY_ROOM:
                if o.category in SMALL_BY_ROOM[_kind(o.room)]:
                    fitting += 1
                else:
                    misplaced += 1
        for room, cats in by_room.items():
            if room.startswith("kitchen"):
                kitchens += 1
                assert {"fridge", "sink", "counter"} & set(cats), (seed, room, cats)
            if room.startswith("lab"):
                labs += 1
                assert "bench" in cats or "stool" in cats, (seed, room, cats)
    assert kitchens and labs
    share = misplaced / (fitting + misplaced)
    assert fitting > 40 and 0.03 < share < 0.3, (fitting, misplaced)


def test_other_seeds_keep_the_original_rules():
    assert 101 not in TYPED_SEEDS and 1_000_000 not in TYPED_SEEDS and 10_000 in TYPED_SEEDS
    for seed in (7, 101, 1_000_001):
        cats = {o["category"] for o in generate_spec(seed)["objects"]}
        assert not cats & {"bench", "counter", "fridge", "sink", "bottle", "monitor", "stool"}, (seed, cats)
    a = json.dumps(generate_spec(10_001), sort_keys=True)
    assert a == json.dumps(generate_spec(10_001), sort_keys=True)  # deterministic like every seed
