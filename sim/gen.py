"""Procedural ``gen:SEED`` scenes: a corridor with rows of furnished rooms (the "unseen" worlds).

Seeds ``TYPED_SEEDS`` (10,000 .. 999,999) give *typed* buildings: furniture and the small things on it fit
the room's type (kitchens: counter, fridge, sink, cups and bottles; offices: desks, monitors, laptops,
books; labs: benches, stools, laptops, bottles), except a share ``MISPLACED`` of small things drawn from
any type, so that a prior of where things usually are helps but cannot win alone. Every other seed
(gen:1..9, gen:101..103 of the bench, the vision data's seeds >= 1,000,000) keeps the original rules
unchanged.

Deterministic across machines: numpy's PCG64 generator seeded with SEED, every number
rounded to millimetres, ids assigned in generation order. The result is a plain scene
spec (the YAML format), so it goes through the same validation as hand-authored files;
free space is checked to be one connected region with every object reachable.
"""
from __future__ import annotations

import math

import numpy as np

from sim.geometry2d import Obstacles, Rect, rects_overlap

PALETTE = ["red", "green", "blue", "yellow", "orange", "purple", "white", "black", "gray", "brown", "pink"]
# category: (size ranges dx, dy, dz (m), placed against a wall?, can hold small objects?)
FURNITURE = {
    "table": ((0.9, 1.8), (0.6, 1.0), (0.7, 0.78), False, True),
    "desk": ((1.2, 1.6), (0.6, 0.8), (0.72, 0.78), True, True),
    "chair": ((0.42, 0.5), (0.42, 0.5), (0.85, 0.95), False, False),
    "sofa": ((0.8, 0.95), (1.6, 2.2), (0.8, 0.9), True, False),
    "shelf": ((0.3, 0.45), (0.9, 1.6), (1.4, 2.0), True, True),
    "plant": ((0.3, 0.5), (0.3, 0.5), (0.8, 1.4), False, False),
    "box": ((0.3, 0.6), (0.3, 0.6), (0.25, 0.6), False, False),
    "cabinet": ((0.4, 0.6), (0.6, 1.0), (0.8, 1.2), True, True),
    "bed": ((1.9, 2.1), (0.9, 1.6), (0.5, 0.65), True, False),
    "cart": ((0.6, 0.9), (0.4, 0.6), (0.8, 1.0), False, True),
}
ROOM_TYPES = {
    "office": ["desk", "chair", "shelf", "plant", "box", "cabinet", "chair"],
    "lounge": ["sofa", "table", "chair", "plant", "box", "shelf"],
    "meeting_room": ["table", "chair", "chair", "chair", "plant", "cabinet"],
    "storage_room": ["shelf", "shelf", "box", "box", "cart", "box"],
    "bedroom": ["bed", "table", "chair", "plant", "cabinet"],
    "kitchen": ["table", "chair", "chair", "cabinet", "box", "plant"],
}
SMALL = {"box": ((0.15, 0.3), (0.15, 0.3), (0.1, 0.25)), "book": ((0.15, 0.25), (0.1, 0.18), (0.03, 0.06)),
         "cup": ((0.07, 0.1), (0.07, 0.1), (0.08, 0.12)), "laptop": ((0.3, 0.36), (0.22, 0.26), (0.02, 0.03))}
TYPED_SEEDS = range(10_000, 1_000_000)
MISPLACED = 0.2  # share of small things (typed seeds) drawn from any room type: priors are not the answer
FURNITURE_TYPED = {**FURNITURE,
                   "bench": ((1.2, 1.8), (0.6, 0.8), (0.85, 0.95), True, True),
                   "counter": ((0.6, 0.7), (1.2, 2.0), (0.88, 0.92), True, True),
                   "fridge": ((0.6, 0.75), (0.6, 0.75), (1.7, 1.9), True, False),
                   "sink": ((0.5, 0.6), (0.5, 0.7), (0.85, 0.9), True, False),
                   "stool": ((0.35, 0.4), (0.35, 0.4), (0.6, 0.7), False, False),
                   "monitor": ((0.2, 0.25), (0.5, 0.6), (0.35, 0.45), True, False)}
ROOM_TYPES_TYPED = {
    "office": ["desk", "chair", "shelf", "cabinet", "plant", "desk", "chair"],
    "lounge": ["sofa", "table", "chair", "plant", "shelf"],
    "meeting_room": ["table", "chair", "chair", "chair", "cabinet", "plant"],
    "storage_room": ["shelf", "shelf", "cart", "box", "box", "cabinet"],
    "bedroom": ["bed", "table", "cabinet", "plant", "chair"],
    "kitchen": ["counter", "fridge", "sink", "table", "chair", "cabinet"],
    "lab": ["bench", "bench", "stool", "stool", "shelf", "cart"],
}
SMALL_TYPED = {**SMALL, "bottle": ((0.07, 0.09), (0.07, 0.09), (0.2, 0.3)),
               "monitor": ((0.15, 0.2), (0.45, 0.55), (0.3, 0.4))}
SMALL_BY_ROOM = {  # what usually stands on furniture in a room of each type
    "office": ["laptop", "book", "monitor", "cup"], "lounge": ["book", "cup"], "meeting_room": ["laptop", "cup"],
    "storage_room": ["box", "box", "bottle"], "bedroom": ["book", "book", "cup"],
    "kitchen": ["cup", "cup", "bottle"], "lab": ["laptop", "bottle", "box"],
}
WALL_T = 0.1  # m
CLEAR = 0.45  # m, free gap kept between floor objects and from walls (robot diameter 0.21 + slack)


def _r(v: float) -> float:
    return round(float(v), 3)


def _cuts(rng: np.random.Generator, length: float, lo: float, hi: float) -> list[float]:
    """Split [0, length] into pieces of about lo..hi metres; returns the inner cut positions."""
    cuts, x = [], 0.0
    while length - x > hi:
        w = rng.uniform(lo, hi)
        if length - (x + w) < lo:
            break
        x += w
        cuts.append(_r(x))
    return cuts


def _layout(rng: np.random.Generator, types: list[str] | None = None) -> dict:
    """Corridor along +x with a row of rooms north and (usually) south; returns walls/doors/windows/rooms."""
    L = _r(rng.uniform(11.0, 18.0))
    cw = _r(rng.uniform(1.6, 2.2))
    rows = [("n", _r(rng.uniform(3.6, 5.0)))]
    if rng.random() < 0.75:
        rows.append(("s", _r(rng.uniform(3.6, 5.0))))
    dn = rows[0][1]
    ds = rows[1][1] if len(rows) > 1 else 0.0
    walls = [{"from": [0, 0], "to": [L, 0]}, {"from": [0, cw], "to": [L, cw]},
             {"from": [0, -ds], "to": [0, cw + dn]}, {"from": [L, -ds], "to": [L, cw + dn]},
             {"from": [0, cw + dn], "to": [L, cw + dn]}]
    if ds:
        walls.append({"from": [0, -ds], "to": [L, -ds]})
    rooms = [{"name": "corridor", "rect": [0, 0, L, cw]}]
    doors, windows, room_boxes = [], [], []
    types = list(types or ROOM_TYPES)
    count = {}
    for side, depth in rows:
        y0, y1 = (cw, cw + dn) if side == "n" else (-ds, 0.0)
        xs = [0.0] + _cuts(rng, L, 3.0, 5.5) + [L]
        for c in xs[1:-1]:
            walls.append({"from": [c, y0], "to": [c, y1]})
        for i in range(len(xs) - 1):
            a, b = xs[i], xs[i + 1]
            kind = types[int(rng.integers(len(types)))]
            count[kind] = count.get(kind, 0) + 1
            name = f"{kind}_{count[kind]}"
            rooms.append({"name": name, "rect": [a, y0, b, y1]})
            dx = _r(rng.uniform(a + 0.8, b - 0.8))
            doors.append({"pos": [dx, cw if side == "n" else 0.0]})
            if rng.random() < 0.8:
                wy = y1 if side == "n" else y0
                windows.append({"pos": [_r((a + b) / 2 + rng.uniform(-0.4, 0.4)), wy], "width": 1.2})
            if i > 0 and rng.random() < 0.35:  # an inner door between neighbours makes loops
                doors.append({"pos": [a, _r(rng.uniform(y0 + 0.8, y1 - 0.8))]})
            room_boxes.append((name, kind, a, y0, b, y1, side))
    return {"L": L, "cw": cw, "walls": walls, "rooms": rooms, "doors": doors, "windows": windows,
            "room_boxes": room_boxes}


def _small_kind(rng, kind: str, typed: bool) -> str:
    """The category of a small thing on furniture: any (original rules), else mostly one of its room type."""
    if not typed:
        return str(rng.choice(list(SMALL)))
    if rng.random() < MISPLACED:
        return str(rng.choice(sorted(SMALL_TYPED)))
    return str(rng.choice(SMALL_BY_ROOM[kind]))


def _place_room(rng, kind, a, y0, b, y1, keepout: list[Rect], placed: list[Rect], counter: dict,
                typed: bool = False) -> list[dict]:
    """Furniture for one room by rejection sampling; keeps CLEAR metres between floor objects."""
    out = []
    furniture, small = (FURNITURE_TYPED, SMALL_TYPED) if typed else (FURNITURE, SMALL)
    for cat in (ROOM_TYPES_TYPED if typed else ROOM_TYPES)[kind]:
        (sx0, sx1), (sy0, sy1), (sz0, sz1), wall, holds = furniture[cat]
        dx, dy, dz = _r(rng.uniform(sx0, sx1)), _r(rng.uniform(sy0, sy1)), _r(rng.uniform(sz0, sz1))
        for _ in range(40):
            if wall:  # back (-x local) against one of the four walls
                side = int(rng.integers(4))
                yaw = [0, 180, -90, 90][side]
                hx, hy = dx / 2, dy / 2
                if side == 0:
                    x, y = a + WALL_T / 2 + hx + 0.01, rng.uniform(y0 + hy + 0.3, y1 - hy - 0.3)
                elif side == 1:
                    x, y = b - WALL_T / 2 - hx - 0.01, rng.uniform(y0 + hy + 0.3, y1 - hy - 0.3)
                elif side == 2:
                    x, y = rng.uniform(a + hy + 0.3, b - hy - 0.3), y1 - WALL_T / 2 - hx - 0.01
                else:
                    x, y = rng.uniform(a + hy + 0.3, b - hy - 0.3), y0 + WALL_T / 2 + hx + 0.01
            else:
                yaw = float(rng.choice([0, 90, 180, -90]))
                m = max(dx, dy) / 2 + CLEAR
                if b - a < 2 * m or y1 - y0 < 2 * m:
                    break
                x, y = rng.uniform(a + m, b - m), rng.uniform(y0 + m, y1 - m)
            x, y = _r(x), _r(y)
            rect = Rect("new", x, y, dx / 2, dy / 2, math.radians(yaw))
            if any(rects_overlap(rect, k) for k in keepout) or any(rects_overlap(rect, p, CLEAR) for p in placed):
                continue
            counter[cat] = counter.get(cat, 0) + 1
            oid = f"{cat}_{counter[cat]}"
            rect.owner = oid
            placed.append(rect)
            colour = str(rng.choice(PALETTE)) if cat != "plant" else "green"
            attrs = [colour] + (["wooden"] if cat in ("table", "desk", "shelf") and rng.random() < 0.4 else [])
            if typed and cat in ("fridge", "sink", "monitor"):
                attrs = ["white" if cat != "monitor" else "black"]
            out.append({"id": oid, "category": cat, "attributes": attrs, "pos": [x, y],
                        "size": [dx, dy, dz], "yaw": yaw})
            if holds and rng.random() < 0.7:
                scat = _small_kind(rng, kind, typed)
                (qx0, qx1), (qy0, qy1), (qz0, qz1) = small[scat]
                counter[scat] = counter.get(scat, 0) + 1
                lx, ly = rng.uniform(-dx / 4, dx / 4), rng.uniform(-dy / 4, dy / 4)
                c, s = math.cos(rect.yaw), math.sin(rect.yaw)
                out.append({"id": f"{scat}_{counter[scat]}", "category": scat,
                            "attributes": [str(rng.choice(PALETTE))], "on_top_of": oid,
                            "pos": [_r(x + lx * c - ly * s), _r(y + lx * s + ly * c)],
                            "size": [_r(rng.uniform(qx0, qx1)), _r(rng.uniform(qy0, qy1)), _r(rng.uniform(qz0, qz1))]})
            break
    return out


def _door_keepouts(doors: list[dict]) -> list[Rect]:
    """Squares in front of and behind every door where no furniture may stand."""
    return [Rect("door", d["pos"][0], d["pos"][1], 0.9, 0.9, 0.0) for d in doors]


def generate_spec(seed: int) -> dict:
    """The scene spec for ``gen:SEED`` (same format as a YAML scene file)."""
    from sim.groundtruth import reachable_mask
    from sim.scene_parse import parse_scene

    rng = np.random.default_rng(int(seed))
    typed = int(seed) in TYPED_SEEDS
    lay = _layout(rng, list(ROOM_TYPES_TYPED) if typed else None)
    keepout = _door_keepouts(lay["doors"])
    start = [0.8, _r(lay["cw"] / 2), 0]
    keepout.append(Rect("start", start[0], start[1], 0.6, 0.6, 0.0))
    counter: dict[str, int] = {}
    placed: list[Rect] = []
    objects: list[dict] = []
    for name, kind, a, y0, b, y1, side in lay["room_boxes"]:
        objects += _place_room(rng, kind, a, y0, b, y1, keepout, placed, counter, typed)
    spec = {"name": f"gen:{seed}", "description": f"procedurally generated scene, seed {seed}",
            "start": start, "rooms": lay["rooms"],
            "walls": [{"id": f"wall_{i + 1}", **w} for i, w in enumerate(lay["walls"])],
            "doors": [{"id": f"door_{i + 1}", **d} for i, d in enumerate(lay["doors"])],
            "windows": [{"id": f"window_{i + 1}", **w} for i, w in enumerate(lay["windows"])],
            "objects": objects}
    # drop anything whose footprint cannot be reached (and what stands on it), then re-check
    for _ in range(5):
        scene = parse_scene(spec, source=f"gen:{seed}")
        reach, origin = reachable_mask(scene)
        rows, cols = np.nonzero(reach)
        xs, ys = origin[0] + (cols + 0.5) * 0.05, origin[1] + (rows + 0.5) * 0.05
        bad = set()
        for o in scene.objects:
            if o.kind in ("small",) and o.support:
                continue
            d = Obstacles([o.rect()]).distances(xs, ys)[:, 0] if rows.size else np.array([np.inf])
            if d.min() > 0.35:
                bad.add(o.id)
        if not bad:
            return spec
        spec["objects"] = [e for e in spec["objects"] if e["id"] not in bad and e.get("on_top_of") not in bad]
        spec["doors"] = [d for d in spec["doors"] if d["id"] not in bad]
        spec["windows"] = [w for w in spec["windows"] if w["id"] not in bad]
    return spec
