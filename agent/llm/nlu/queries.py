"""Training grammar for questions about the world: where, how many, which property, what is placed
there, is there (issue L's `locate` question kinds)."""
from __future__ import annotations

import random

from agent.llm.nlu import frames as F
from agent.llm.nlu import vocab as V
from agent.llm.nlu.grammar import (Clause, Seg, _attrs, category_of, frame, object_name, pick, relation_segs,
                                   room_segs, target_np)


def where(rng: random.Random) -> Clause:
    f = pick(rng, F.WHERE)
    segs, t = target_np(rng, rich=0.35)
    ps, tp = target_np(rng, plural=True, rich=0.3)
    return Clause(frame(f, {"T": segs, "TP": ps}), "where",
                  {"intent": "locate", "question": "where", "target": tp if "{TP}" in f else t})


def _fill_relation(rng: random.Random, f: str, fill: dict[str, list[Seg]], t: dict) -> None:
    """A frame's {REL} slot: a relation phrase (never 'between') that becomes the target's relation."""
    if "{REL}" in f:
        r_segs, rel = relation_segs(rng, allow_between=False)
        fill["REL"] = r_segs
        t["relation"] = rel


def count(rng: random.Random) -> Clause:
    f = pick(rng, F.COUNT)
    name = object_name(rng)
    attrs = _attrs(rng) if rng.random() < 0.5 else []
    tp: list[Seg] = [(a, "ATTR") for a in attrs] + [(V.plural(name), "TGT")]
    t: dict = {"category": category_of(name, True)}
    if attrs:
        t["attributes"] = attrs
    fill = {"TP": tp}
    if "{RL}" in f:
        if rng.random() < 0.7:
            rs, room = room_segs(rng)
            fill["RL"] = rs
            t["room"] = room
        else:
            r_segs, rel = relation_segs(rng, allow_between=False)
            fill["RL"] = r_segs
            t["relation"] = rel
    _fill_relation(rng, f, fill, t)
    return Clause(frame(f, fill), "count", {"intent": "locate", "question": "count", "target": t})


def property_q(rng: random.Random) -> Clause:
    r = rng.random()
    segs, t = target_np(rng, rich=0.3)
    ps, tp = target_np(rng, plural=True, rich=0.2)
    fill = {"T": segs, "TP": ps}
    if r < 0.55:
        f = pick(rng, F.PROPERTY)
        fill["P"] = [(pick(rng, ["colour", "color", "colour", "shade"]), "PROP")]
        prop = "colour"
    elif r < 0.82:
        f = pick(rng, F.PROPERTY_MAT)
        for key in ("made of", "made from", "made out of", "material", "built from"):
            if key in f:
                a, b = f.split(key, 1)
                f = a + "{P}" + b
                fill["P"] = [(key, "PROP")]
                break
        prop = "material"
    else:
        f = pick(rng, F.PROPERTY_SIZE)
        for key in ("how big", "how large", "how tall", "how wide", "how long", "size", "dimensions"):
            if key in f:
                a, b = f.split(key, 1)
                f = a + "{P}" + b
                fill["P"] = [(key, "PROP")]
                break
        prop = "size"
    target = tp if "{TP}" in f else t
    return Clause(frame(f, fill), "property",
                  {"intent": "locate", "question": "property", "property": prop, "target": target})


def placement(rng: random.Random) -> Clause:
    f = pick(rng, F.PLACEMENT)
    r_segs, rel = relation_segs(rng)
    return Clause(frame(f, {"REL": r_segs}), "placement",
                  {"intent": "locate", "question": "placement", "target": {"category": None, "relation": rel}})


def exists(rng: random.Random) -> Clause:
    f = pick(rng, F.EXISTS)
    name = object_name(rng)
    attrs = _attrs(rng) if rng.random() < 0.5 else []
    art = "an" if (attrs[0] if attrs else name)[:1] in "aeiou" else "a"
    ti: list[Seg] = [(pick(rng, [art, art, "any"]), None)] + [(a, "ATTR") for a in attrs] + [(name, "TGT")]
    t0: list[Seg] = [(a, "ATTR") for a in attrs] + [(name, "TGT")]
    tp: list[Seg] = [(a, "ATTR") for a in attrs] + [(V.plural(name), "TGT")]
    t: dict = {"category": category_of(name, "{TP}" in f)}
    if attrs:
        t["attributes"] = attrs
    fill = {"TI": ti, "T0": t0, "TP": tp}
    if "{RL}" in f:
        rs, room = room_segs(rng)
        fill["RL"] = rs
        t["room"] = room
    if "{R}" in f:
        rs, room = room_segs(rng, lead=False)
        fill["R"] = ([("the", None)] if not rs[0][0].startswith("room") else []) + rs
        t["room"] = room
    _fill_relation(rng, f, fill, t)
    return Clause(frame(f, fill), "exists", {"intent": "locate", "question": "exists", "target": t})
