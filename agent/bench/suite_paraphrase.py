"""The `paraphrase` suite (issue L §3): the nav suite's episodes, each request as people say it.

Same ids, scenes, starts, goals, levels and time limits as `nav`; only the turns differ. They come
from ``agent/bench/scenes/paraphrase.yaml``, written by hand in the voices of
``tests/data/nlu_dev_heldout.md`` (how: ``paraphrase.md`` beside it). Each paraphrase records the
nav turn it was written for, and the suite refuses to build if the nav suite's turn has changed.

``paraphrase-sample`` / ``nav-sample``: the same stratified 30 episodes in both phrasings, for a
quick comparison (``paraphrase-pair``: both in one run); ``python -m agent.bench.suite_paraphrase compare
NAV_OUT [PARA_OUT]`` prints SR by level for both and, for each paraphrase failure, whether the request
was misunderstood.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import sys
from collections import Counter, defaultdict
from dataclasses import dataclass
from functools import lru_cache

import yaml

from agent.bench.episodes import Episode
from agent.bench.suites import nav_suite, register_suite

DATA = os.path.join(os.path.dirname(__file__), "scenes", "paraphrase.yaml")
VOICES = ("hurried", "elderly", "nonnative", "child", "roboticist", "casual")  # nlu_dev_heldout.md "Voices"
SAMPLE_PER_CELL = {"easy": 3, "medium": 2, "hard": 2}  # per level on office/apartment/lab; 1 per gen: cell
MOTION_INTENTS = ("navigate", "find", "sequence")


class ParaphraseError(ValueError):
    """The paraphrase file is malformed or no longer matches the nav suite (names the entry)."""


@dataclass(frozen=True)
class Paraphrase:
    """One nav episode's turns as a person in ``voice`` would say them; ``template`` is the nav turn."""
    id: str
    voice: str
    template: str
    turns: tuple[str, ...]

    def __post_init__(self) -> None:
        if self.voice not in VOICES:
            raise ParaphraseError(f"{self.id}: voice {self.voice!r}; known: {', '.join(VOICES)}")
        if not self.turns or not all(isinstance(t, str) and t.strip() for t in self.turns):
            raise ParaphraseError(f"{self.id}: turns must be a non-empty list of non-empty strings")


def load_paraphrases(path: str = DATA) -> dict[str, Paraphrase]:
    """The paraphrase file as id -> Paraphrase, with errors that name the entry."""
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict) or not isinstance(data.get("paraphrases"), list):
        raise ParaphraseError(f"{path}: expected a mapping with a 'paraphrases' list")
    out: dict[str, Paraphrase] = {}
    for i, d in enumerate(data["paraphrases"], 1):
        missing = [k for k in ("id", "voice", "template", "turns") if not isinstance(d, dict) or k not in d]
        if missing:
            raise ParaphraseError(f"{path}: entry {i}: missing {missing}")
        if d["id"] in out:
            raise ParaphraseError(f"{path}: entry {i}: duplicate id {d['id']!r}")
        if not isinstance(d["turns"], list):
            raise ParaphraseError(f"{path}: entry {i} ({d['id']}): turns must be a list")
        out[d["id"]] = Paraphrase(str(d["id"]), str(d["voice"]), str(d["template"]), tuple(d["turns"]))
    return out


def paraphrase_episodes(nav: list[Episode], paraphrases: dict[str, Paraphrase]) -> list[Episode]:
    """The nav episodes that have a paraphrase, with its turns; ``voice`` and ``template`` kept as extras."""
    eps: list[Episode] = []
    for e in nav:
        p = paraphrases.get(e.id)
        if p is None:
            continue
        if e.turns != [p.template]:
            raise ParaphraseError(f"{e.id}: the nav suite now says {e.turns!r}, the paraphrase was written for "
                                  f"{p.template!r}: rewrite it by hand")
        eps.append(Episode(id=e.id, scene=e.scene, start=e.start, turns=list(p.turns), level=e.level,
                           goal=e.goal, time_limit=e.time_limit,
                           extra={**e.extra, "voice": p.voice, "template": p.template}))
    unknown = sorted(set(paraphrases) - {e.id for e in nav})
    if unknown:
        raise ParaphraseError(f"paraphrases for ids the nav suite does not have: {unknown[:5]}")
    return eps


@lru_cache(maxsize=1)
def _nav() -> tuple[Episode, ...]:
    """The nav suite of seed 0, generated once per process (~17 s: start poses and visibility)."""
    return tuple(nav_suite(0))


@register_suite("paraphrase")
def paraphrase_suite(seed: int = 0) -> list[Episode]:
    """The nav suite (207 episodes) with every turn in a person's own words, voices in rotation."""
    if seed != 0:
        raise ParaphraseError("the paraphrases were written for the nav suite of seed 0")
    return paraphrase_episodes(list(_nav()), load_paraphrases())


def sample_ids(eps: list[Episode], seed: int = 0) -> list[str]:
    """A stratified sample: SAMPLE_PER_CELL per level on each named scene, one per gen: scene and level;
    within a cell the least-used voices so far first (random among equals), so voices stay balanced."""
    cells: dict[tuple[str, str], list[Episode]] = defaultdict(list)
    for e in eps:
        cells[(e.scene, e.level)].append(e)
    rnd = random.Random(f"paraphrase-sample:{seed}")
    used: Counter = Counter()
    picked: set[str] = set()
    for (scene, level), cell in sorted(cells.items()):
        k = 1 if scene.startswith("gen:") else SAMPLE_PER_CELL.get(level, 1)
        order = sorted(cell, key=lambda e: rnd.random())
        for _ in range(min(k, len(cell))):
            e = min((e for e in order if e.id not in picked), key=lambda e: used[e.extra.get("voice")])
            picked.add(e.id)
            used[e.extra.get("voice")] += 1
    return [e.id for e in eps if e.id in picked]


@register_suite("paraphrase-sample")
def paraphrase_sample_suite(seed: int = 0) -> list[Episode]:
    """~30 stratified paraphrase episodes (the same ids as `nav-sample`)."""
    eps = paraphrase_suite(0)
    keep = set(sample_ids(eps, seed))
    return [e for e in eps if e.id in keep]


@register_suite("nav-sample")
def nav_sample_suite(seed: int = 0) -> list[Episode]:
    """The template phrasing of the `paraphrase-sample` episodes."""
    keep = {e.id for e in paraphrase_sample_suite(seed)}
    return [e for e in _nav() if e.id in keep]


PAIR_SUFFIX = "~p"  # a paraphrase episode's id in the `paraphrase-pair` suite


@register_suite("paraphrase-pair")
def paraphrase_pair_suite(seed: int = 0) -> list[Episode]:
    """`nav-sample` and `paraphrase-sample` in one run (one pool, worlds built once): paraphrase ids end "~p"."""
    para = [Episode(id=e.id + PAIR_SUFFIX, scene=e.scene, start=e.start, turns=e.turns, level=e.level, goal=e.goal,
                    time_limit=e.time_limit, extra=e.extra) for e in paraphrase_sample_suite(seed)]
    return nav_sample_suite(seed) + para


def understood(r: dict) -> str:
    """Why a failed episode failed, from its first turn: misread before the robot moved (no motion intent, the
    wrong number of steps, a first target other than the goal, or it answered and never moved), or not."""
    turns = r.get("turns") or []
    d = (turns[0].get("directive") if turns else None) or {}
    goal_ids = (r.get("goal") or {}).get("object_ids") or []
    if d.get("intent") not in MOTION_INTENTS:
        return f"misunderstood: intent {d.get('intent')!r}"
    steps = d.get("steps") if d.get("intent") == "sequence" else [d]
    if len(steps or []) != len(goal_ids):
        return f"misunderstood: {len(steps or [])} steps for {len(goal_ids)} goals"
    tid = turns[0].get("target_id")
    if tid and goal_ids and tid != goal_ids[0]:
        return f"misunderstood: first target {tid}, goal {goal_ids[0]}"
    if turns[0].get("status") != "succeeded" and float(r.get("tl") or 0.0) < 0.1:  # e.g. "I don't see a stand"
        return f"misunderstood: never moved ({turns[0].get('status')}: {str(turns[0].get('reply'))[:60]})"
    return "understood (failed in execution)"


def _read(out_dir: str) -> dict[str, dict]:
    with open(os.path.join(out_dir, "episodes.jsonl"), encoding="utf-8") as f:
        return {r["id"]: r for r in (json.loads(line) for line in f if line.strip())}


def compare(nav_out: str, para_out: str | None = None) -> dict:
    """SR by level for two runs on their common episodes (or one `paraphrase-pair` run), the gap in points,
    and each paraphrase failure."""
    nav = _read(nav_out)
    if para_out is None:
        para = {i[:-len(PAIR_SUFFIX)]: r for i, r in nav.items() if i.endswith(PAIR_SUFFIX)}
        nav = {i: r for i, r in nav.items() if not i.endswith(PAIR_SUFFIX)}
    else:
        para = _read(para_out)
    ids = [i for i in nav if i in para]
    table: dict[str, dict] = {}
    for level in ("easy", "medium", "hard", "all"):
        sel = [i for i in ids if level == "all" or nav[i]["level"] == level]
        if not sel:
            continue
        sr_n = sum(bool(nav[i].get("success")) for i in sel) / len(sel)
        sr_p = sum(bool(para[i].get("success")) for i in sel) / len(sel)
        table[level] = {"n": len(sel), "sr_nav": round(sr_n, 3), "sr_paraphrase": round(sr_p, 3),
                        "gap_points": round(100 * (sr_n - sr_p), 1)}
    fails = [{"id": i, "voice": para[i].get("voice"), "utterance": (para[i].get("turns") or [{}])[0].get("utterance"),
              "nav_success": bool(nav[i].get("success")), "why": understood(para[i]),
              "directive": (para[i].get("turns") or [{}])[0].get("directive"), "reason": para[i].get("reason")}
             for i in ids if not para[i].get("success")]
    by_voice = Counter(para[i].get("voice") for i in ids)
    ok_voice = Counter(para[i].get("voice") for i in ids if para[i].get("success"))
    return {"by_level": table, "by_voice": {v: f"{ok_voice[v]}/{n}" for v, n in sorted(by_voice.items())},
            "paraphrase_failures": fails,
            "misunderstood": sum(f["why"].startswith("misunderstood") for f in fails)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agent.bench.suite_paraphrase")
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare", help="SR by level of a nav-sample and a paraphrase-sample run (or one "
                                       "paraphrase-pair run), and why each paraphrase failure failed")
    c.add_argument("nav_out", help="OUT of nav-sample, or of paraphrase-pair")
    c.add_argument("para_out", nargs="?", default=None, help="OUT of paraphrase-sample")
    args = ap.parse_args(argv)
    print(json.dumps(compare(args.nav_out, args.para_out), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
