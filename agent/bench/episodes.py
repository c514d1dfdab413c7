"""Episode format (DESIGN §6, contract): loading with clear errors, and validation."""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any

import yaml

# the episode levels, in the order reports list them (difficulty: navigation, then talk); the one copy
LEVELS = ("easy", "medium", "hard", "route", "dialogue", "locate", "describe", "chat")


class EpisodeError(ValueError):
    """A malformed episode file: the message names the file, line/episode and field."""


@dataclass
class Episode:
    id: str
    scene: str
    start: list[float] | None
    turns: list[str]
    level: str
    goal: dict
    time_limit: float = 300.0  # s of simulated time for the whole episode
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        d = {"id": self.id, "scene": self.scene, "start": self.start, "turns": self.turns,
             "level": self.level, "goal": self.goal, "time_limit": self.time_limit}
        d.update(self.extra)
        return d


def _check(d: Any, where: str) -> Episode:
    if not isinstance(d, dict):
        raise EpisodeError(f"{where}: an episode must be a mapping, got {type(d).__name__}")
    for key in ("id", "scene", "turns", "level", "goal"):
        if key not in d:
            raise EpisodeError(f"{where}: missing field {key!r}")
    if not isinstance(d["turns"], list) or not d["turns"] or not all(isinstance(t, str) for t in d["turns"]):
        raise EpisodeError(f"{where}: field 'turns' must be a non-empty list of strings")
    if d["level"] not in LEVELS:
        raise EpisodeError(f"{where}: field 'level' is {d['level']!r}; known: {', '.join(LEVELS)}")
    start = d.get("start")
    if start is not None:
        if (not isinstance(start, list) or len(start) != 3
                or not all(isinstance(v, (int, float)) and v == v for v in start)):
            raise EpisodeError(f"{where}: field 'start' must be [x, y, yaw] numbers")
        start = [float(v) for v in start]
    g = d["goal"]
    if not isinstance(g, dict) or not ({"object_ids", "point", "answer_contains", "plan"} & set(g)):
        raise EpisodeError(f"{where}: field 'goal' must have object_ids, point (+radius) or answer_contains")
    if "object_ids" in g and (not isinstance(g["object_ids"], list) or not g["object_ids"]):
        raise EpisodeError(f"{where}: field 'goal.object_ids' must be a non-empty list")
    if "point" in g:
        p = g["point"]
        if not isinstance(p, list) or len(p) != 2 or not all(isinstance(v, (int, float)) for v in p):
            raise EpisodeError(f"{where}: field 'goal.point' must be [x, y]")
        if not isinstance(g.get("radius", 1.0), (int, float)) or g.get("radius", 1.0) <= 0:
            raise EpisodeError(f"{where}: field 'goal.radius' must be a positive number")
    if "answer_contains" in g and not isinstance(g["answer_contains"], list):
        raise EpisodeError(f"{where}: field 'goal.answer_contains' must be a list of strings")
    known = {"id", "scene", "start", "turns", "level", "goal", "time_limit"}
    tl = d.get("time_limit", 300.0)
    if not isinstance(tl, (int, float)) or tl <= 0:
        raise EpisodeError(f"{where}: field 'time_limit' must be a positive number of seconds")
    return Episode(id=str(d["id"]), scene=str(d["scene"]), start=start, turns=list(d["turns"]),
                   level=d["level"], goal=g, time_limit=float(tl),
                   extra={k: v for k, v in d.items() if k not in known})


def load_episodes(path: str) -> list[Episode]:
    """Read episodes from YAML (a list, or {episodes: [...]}) or JSONL (one per line)."""
    if not os.path.exists(path):
        raise EpisodeError(f"{path}: no such file")
    eps: list[Episode] = []
    if path.endswith((".jsonl", ".ndjson")):
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    d = json.loads(line)
                except ValueError as e:
                    raise EpisodeError(f"{path}:{n}: not valid JSON ({e})") from None
                eps.append(_check(d, f"{path}:{n}"))
    else:
        try:
            with open(path, encoding="utf-8") as f:
                data = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise EpisodeError(f"{path}: not valid YAML ({e})") from None
        if isinstance(data, dict) and "episodes" in data:
            data = data["episodes"]
        if not isinstance(data, list):
            raise EpisodeError(f"{path}: expected a list of episodes")
        for i, d in enumerate(data):
            eps.append(_check(d, f"{path}: episode {i + 1}" + (f" ({d.get('id')})" if isinstance(d, dict) else "")))
    ids = [e.id for e in eps]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise EpisodeError(f"{path}: duplicate episode ids {sorted(dup)}")
    return eps
