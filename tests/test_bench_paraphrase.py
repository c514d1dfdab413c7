"""The `paraphrase` suite: the nav suite's episodes, each turn hand-written in a person's own voice."""
from __future__ import annotations

import glob
import json
import os
import re
from collections import Counter

import pytest

from agent.bench import EPISODE_SUITES
from agent.bench.suite_paraphrase import (VOICES, Paraphrase, ParaphraseError, compare, load_paraphrases,
                                          paraphrase_episodes)
from agent.bench.suites import nav_suite

DATA = os.path.join(os.path.dirname(__file__), "data")


def _norm(text: str) -> str:
    """Case, punctuation and spacing ignored: 'Go to the box!' equals 'go to the box'."""
    return " ".join(re.findall(r"[a-z0-9']+", text.lower()))


@pytest.fixture(scope="module")
def nav():
    return nav_suite(0)


@pytest.fixture(scope="module")
def para(nav):
    return paraphrase_episodes(nav, load_paraphrases())


def test_every_nav_episode_has_a_paraphrase_and_the_suite_is_registered(nav, para):
    assert len(nav) == 207
    assert [e.id for e in para] == [e.id for e in nav]
    assert {"paraphrase", "paraphrase-sample", "nav-sample"} <= set(EPISODE_SUITES)


def test_same_episodes_only_the_turns_differ(nav, para):
    for n, p in zip(nav, para):
        assert (p.scene, p.start, p.level, p.goal, p.time_limit) == (n.scene, n.start, n.level, n.goal, n.time_limit)
        assert p.extra["template"] == n.turns[0] and p.extra["voice"] in VOICES
        assert all(_norm(t) != _norm(n.turns[0]) for t in p.turns), p.id


def test_voices_rotate_evenly(para):
    counts = Counter(e.extra["voice"] for e in para)
    assert set(counts) == set(VOICES)
    assert max(counts.values()) - min(counts.values()) <= 1, counts
    for level in ("easy", "medium", "hard"):  # every voice speaks at every level
        assert {e.extra["voice"] for e in para if e.level == level} == set(VOICES), level


def test_no_line_is_a_template_a_data_set_sentence_or_a_repeat(nav, para):
    known = {_norm(t) for e in nav for t in e.turns}  # every filled bench nav template
    for path in glob.glob(os.path.join(DATA, "*.jsonl")):  # incl. nlu_dev_heldout.jsonl: a mechanical check only
        with open(path, encoding="utf-8") as f:
            for line in f:
                text = json.loads(line).get("text") if line.strip() else None
                if isinstance(text, str):
                    known.add(_norm(text))
    lines = [_norm(t) for e in para for t in e.turns]
    assert not [t for t in lines if t in known]
    assert [t for t, c in Counter(lines).items() if c > 1] == []


def test_a_changed_nav_turn_or_bad_entry_is_refused(nav, tmp_path):
    ps = load_paraphrases()
    moved = [nav[0].__class__(**{**nav[0].__dict__, "turns": ["go to the moon"]})] + nav[1:]
    with pytest.raises(ParaphraseError, match=nav[0].id):
        paraphrase_episodes(moved, ps)
    with pytest.raises(ParaphraseError, match="voice 'pirate'"):
        Paraphrase("x", "pirate", "go to the box", ("arr, the box",))
    bad = tmp_path / "p.yaml"
    bad.write_text("paraphrases:\n  - {id: a, voice: child, template: t, turns: [x]}\n"
                   "  - {id: a, voice: child, template: t, turns: [y]}\n")
    with pytest.raises(ParaphraseError, match="duplicate id 'a'"):
        load_paraphrases(str(bad))


def test_sample_is_the_same_stratified_episodes_in_both_phrasings(para):
    ps, ns = EPISODE_SUITES["paraphrase-sample"](0), EPISODE_SUITES["nav-sample"](0)
    assert [e.id for e in ps] == [e.id for e in ns] and 25 <= len(ps) <= 35
    pair = EPISODE_SUITES["paraphrase-pair"](0)
    assert [e.id for e in pair] == [e.id for e in ns] + [e.id + "~p" for e in ps]
    assert {(e.scene, e.level) for e in ps} == {(e.scene, e.level) for e in para}  # every cell
    counts = Counter(e.extra["voice"] for e in ps)
    assert set(counts) == set(VOICES) and max(counts.values()) - min(counts.values()) <= 1
    assert all(p.turns != n.turns and p.goal == n.goal and p.start == n.start for p, n in zip(ps, ns))


def test_compare_gives_sr_by_level_and_why_each_failure_failed(tmp_path):
    def ep(i, level, ok, directive, target_id=None, goal=("a",)):
        return {"id": i, "level": level, "success": ok, "goal": {"object_ids": list(goal)}, "voice": "child",
                "turns": [{"utterance": "u", "directive": directive, "target_id": target_id}]}
    nav_d = {"intent": "navigate", "target": {"category": "box"}}
    runs = {"nav": [ep("e1", "easy", True, nav_d), ep("e2", "easy", True, nav_d), ep("e3", "hard", False, nav_d)],
            "para": [ep("e1", "easy", False, {"intent": "unknown"}),
                     ep("e2", "easy", False, nav_d, target_id="b"),
                     ep("e3", "hard", False, nav_d, goal=("a", "c"))]}
    runs["nav"].append({**ep("e4", "medium", True, nav_d), "tl": 4.0})
    runs["para"].append({**ep("e4", "medium", False, nav_d), "tl": 0.0})
    runs["para"][-1]["turns"][0].update(status="answered", reply="I don't see a stand")
    runs["nav"].append({**ep("e5", "medium", True, nav_d), "tl": 4.0})
    runs["para"].append({**ep("e5", "medium", False, nav_d), "tl": 3.0})
    runs["para"][-1]["turns"][0]["status"] = "failed"
    for name, rows in runs.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "episodes.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    c = compare(str(tmp_path / "nav"), str(tmp_path / "para"))
    assert c["by_level"]["easy"] == {"n": 2, "sr_nav": 1.0, "sr_paraphrase": 0.0, "gap_points": 100.0}
    assert c["by_level"]["all"]["gap_points"] == pytest.approx(80.0)
    why = {f["id"]: f["why"] for f in c["paraphrase_failures"]}
    assert why["e1"] == "misunderstood: intent 'unknown'"
    assert why["e2"] == "misunderstood: first target b, goal a"
    assert why["e3"] == "misunderstood: 1 steps for 2 goals"
    assert why["e4"] == "misunderstood: never moved (answered: I don't see a stand)"
    assert why["e5"] == "understood (failed in execution)"  # it drove 3 m and failed
    assert c["misunderstood"] == 4
    (tmp_path / "pair").mkdir()  # one paraphrase-pair run: the paraphrase ids end "~p"
    (tmp_path / "pair" / "episodes.jsonl").write_text("".join(
        json.dumps(r) + "\n" for r in runs["nav"] + [{**r, "id": r["id"] + "~p"} for r in runs["para"]]))
    assert compare(str(tmp_path / "pair")) == c
