"""One order of the episode levels: the episode checker's list and the report's grouping are the same constant."""
from __future__ import annotations

import json

import pytest

from agent.bench.episodes import LEVELS, EpisodeError, load_episodes
from agent.bench.report import full_summary, write_episode_report


def test_report_groups_levels_in_the_order_of_LEVELS(tmp_path) -> None:
    eps = [{"id": f"e{i}", "level": lv, "scene": "demo", "success": i % 2 == 0}
           for i, lv in enumerate(reversed(LEVELS))]
    s = full_summary(eps)
    assert list(s["by_level"]) == list(LEVELS)
    write_episode_report(str(tmp_path), "t", eps, s)
    md = (tmp_path / "report.md").read_text()
    rows = [ln.split("|")[1].strip() for ln in md.splitlines() if ln.startswith("| ") and ln.split("|")[1].strip()
            in LEVELS]
    assert rows == list(LEVELS)


def test_an_unknown_level_is_refused_with_the_levels_in_that_order(tmp_path) -> None:
    p = tmp_path / "eps.json"
    p.write_text(json.dumps([{"id": "x", "scene": "demo", "start": [0, 0, 0], "turns": ["hi"], "level": "epic",
                              "goal": {"answer_contains": []}}]))
    with pytest.raises(EpisodeError, match="known: " + ", ".join(LEVELS)):
        load_episodes(str(p))
