"""`search-arms`: both guidance arms on the same episodes in one run, and the paired report (issue N)."""
from __future__ import annotations

from agent.bench.report import arm_pairs, full_summary
from agent.bench.suite_search import ARMS, search_arms_suite, search_suite


def test_every_search_episode_runs_once_per_arm_with_that_arms_ten_setting():
    base = search_suite(0, per_scene=1)
    eps = [e for e in search_arms_suite(0) if e.extra["pair"] in {b.id for b in base}]
    assert len(eps) == 2 * len(base) and ARMS == ("interest", "frontier")
    for e in eps:
        assert e.id == f"{e.extra['pair']}@{e.extra['arm']}"
        assert e.extra["ten"] == {"search_guidance": e.extra["arm"]}
        assert e.to_json()["ten"] == {"search_guidance": e.extra["arm"]}  # travels to the worker


def test_arm_pairs_compares_the_arms_on_the_episodes_both_ran():
    eps = [{"id": f"{p}@{a}", "pair": p, "arm": a, "success": ok, "level": "medium"}
           for p, a, ok in [("e1", "interest", True), ("e1", "frontier", False), ("e2", "interest", True),
                            ("e2", "frontier", True), ("e3", "interest", False)]]  # e3: one arm only
    ap = arm_pairs(eps)
    assert ap["pairs"] == 2 and ap["sr"] == {"interest": 1.0, "frontier": 0.5} and ap["diff"] == 0.5
    assert ap["only_interest"] == ["e1"] and ap["only_frontier"] == []
    s = full_summary(eps)
    assert set(s["by_arm"]) == {"interest", "frontier"} and s["arm_pairs"]["diff"] == 0.5
