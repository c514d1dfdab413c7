"""Summaries, report.json / report.md and plots for episode suites."""
from __future__ import annotations

import json
import math
import os
from collections import defaultdict
from typing import Any

from agent.bench.episodes import LEVELS
from agent.bench.metrics import med, summarize, wilson


def summary_of(eps: list[dict]) -> dict:
    """DESIGN §6 summary keys over a group of episode results."""
    nav = [e for e in eps if "ne" in e]
    n, k = len(eps), sum(1 for e in eps if e.get("success"))
    s: dict[str, Any] = {"episodes": n, "sr": round(k / n, 4) if n else None, "sr_ci95": wilson(k, n)}
    if nav:
        s.update({
            "spl": summarize(e.get("spl") for e in nav),
            "ne": summarize(e.get("ne") for e in nav if math.isfinite(e.get("ne", math.inf))),
            "os": summarize(1.0 if e.get("os") else 0.0 for e in nav),
            "tl": summarize(e.get("tl") for e in nav),
            "collisions": sum(e.get("collisions", 0) for e in nav),
            "goal_pose_error_cm": summarize(e.get("goal_pose_error_cm") for e in nav),
            "goal_pose_error_deg": summarize(e.get("goal_pose_error_deg") for e in nav),
            "smoothness": summarize(e.get("smoothness") for e in nav),
            "avg_velocity": summarize(e.get("avg_velocity") for e in nav),
        })
        s["os_ci95"] = wilson(sum(1 for e in nav if e.get("os")), len(nav))
    s["latency_ms"] = {k2: med(e.get("latency_ms", {}).get(k2) for e in eps) for k2 in ("directive", "first_motion", "reply")}
    desc = [e for e in eps if "chair_i" in e]
    if desc:
        s["chair_i"] = summarize(e["chair_i"] for e in desc)
        s["recall"] = summarize(e["recall"] for e in desc)
    ans = [e for e in eps if "answer_ok" in e]
    if ans:
        s["answer_accuracy"] = summarize(1.0 if e["answer_ok"] else 0.0 for e in ans)
    cl = [e for e in eps if "clarify_expected" in e]
    if cl:
        tp = sum(1 for e in cl if e["clarify_asked"] and e["clarify_expected"])
        asked = sum(1 for e in cl if e["clarify_asked"])
        needed = sum(1 for e in cl if e["clarify_expected"])
        s["clarify_precision"] = round(tp / asked, 4) if asked else None
        s["clarify_recall"] = round(tp / needed, 4) if needed else None
    s["wall_time_s"] = round(sum(e.get("wall_time", 0.0) for e in eps), 1)
    return {k2: v for k2, v in s.items() if v is not None}


def full_summary(eps: list[dict]) -> dict:
    s = summary_of(eps)
    for key, name in (("level", "by_level"), ("scene", "by_scene"), ("route_class", "by_class"), ("arm", "by_arm")):
        if not any(key in e for e in eps):
            continue
        groups: dict[str, list[dict]] = defaultdict(list)
        for e in eps:
            groups[str(e.get(key))].append(e)
        s[name] = {g: summary_of(v) for g, v in sorted(groups.items(), key=lambda kv: _order(kv[0]))}
    if any("arm" in e and "pair" in e for e in eps):
        s["arm_pairs"] = arm_pairs(eps)
    fails = [e for e in eps if not e.get("success") and "ne" in e]
    if fails:
        nes = [e["ne"] for e in fails if math.isfinite(e.get("ne", math.inf))]
        s["failure_analysis"] = {
            "ne_histogram": _hist(nes, [0, 1, 2, 3, 5, 10, 1e9]),
            "near_misses": sum(1 for e in fails if e.get("os")),  # came within 1 m but did not stop there
            # failures whose stop is within 1 m of g measured around walls (a diagnostic; success stays DESIGN's)
            "success_around_walls_only": sum(1 for e in fails if e.get("success_around_walls")),
            "loops": sum(1 for e in fails if e.get("tl", 0) > 3 * max(e.get("shortest", 0), 0.5)),
            "reasons": _count(e.get("reason", "?").split(":")[0] for e in fails),
        }
    return s


def arm_pairs(eps: list[dict]) -> dict:
    """Ablation arms on the same episodes (``pair``): SR per arm over the pairs every arm ran, the
    difference of the first two arms (first - second, in suite order) and the episodes only one arm won."""
    by_pair: dict[str, dict[str, bool]] = defaultdict(dict)
    arms: list[str] = []
    for e in eps:
        if "arm" in e and "pair" in e:
            by_pair[str(e["pair"])][str(e["arm"])] = bool(e.get("success"))
            if str(e["arm"]) not in arms:
                arms.append(str(e["arm"]))
    full = {p: r for p, r in by_pair.items() if all(a in r for a in arms)}
    out: dict = {"arms": arms, "pairs": len(full)}
    if not full:
        return out
    out["sr"] = {a: round(sum(r[a] for r in full.values()) / len(full), 4) for a in arms}
    if len(arms) >= 2:
        a, b = arms[0], arms[1]
        out["diff"] = round(out["sr"][a] - out["sr"][b], 4)
        out[f"only_{a}"] = sorted(p for p, r in full.items() if r[a] and not r[b])
        out[f"only_{b}"] = sorted(p for p, r in full.items() if r[b] and not r[a])
    return out


def _hist(vals: list[float], edges: list[float]) -> dict:
    out = {}
    for a, b in zip(edges, edges[1:]):
        label = f"{a:g}-{b:g} m" if b < 1e8 else f">{a:g} m"
        out[label] = sum(1 for v in vals if a <= v < b)
    return out


def _count(items) -> dict:
    d: dict[str, int] = defaultdict(int)
    for i in items:
        d[i] += 1
    return dict(d)


def _fmt(v: Any) -> str:
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.3f}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _order(g: str) -> tuple:
    """Levels in LEVELS' order, route classes by number, the rest by name."""
    if g in LEVELS:
        return (0, LEVELS.index(g), "")
    if str(g).isdigit():
        return (1, int(g), "")
    return (2, 0, str(g))


def write_episode_report(out: str, suite: str, eps: list[dict], summary: dict) -> None:
    """report.json (contract), report.md (people) and plots (PNG)."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "report.json")
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump({"suite": suite, "episodes": eps, "summary": summary}, f, indent=1, default=float)
    os.replace(path + ".tmp", path)
    cols = ["episodes", "sr", "sr_ci95", "spl", "ne", "os", "tl", "collisions", "goal_pose_error_cm",
            "goal_pose_error_deg", "smoothness", "avg_velocity"]
    L = [f"# nacbot bench — suite `{suite}`", "",
         f"{summary.get('episodes')} episodes, success rate {_fmt(summary.get('sr'))} "
         f"(95 % CI {_fmt(summary.get('sr_ci95'))}); perception and language backends as run "
         f"(oracle perception = simulator ground truth).", ""]
    for group in ("by_level", "by_scene", "by_class", "by_arm"):
        rows = summary.get(group, {})
        if not rows:
            continue
        used = [c for c in cols if any(c in r for r in rows.values())]
        L += [f"## {group.replace('_', ' ')}", "", "| " + group[3:] + " | " + " | ".join(used) + " |",
              "|---" * (len(used) + 1) + "|"]
        for g, r in rows.items():
            L.append(f"| {g} | " + " | ".join(_fmt(r.get(c)) for c in used) + " |")
        L.append("")
    ap = summary.get("arm_pairs")
    if ap and "diff" in ap:
        a, b = ap["arms"][:2]
        L += [f"- arms on the same {ap['pairs']} episodes: SR {a} {_fmt(ap['sr'][a])}, {b} {_fmt(ap['sr'][b])}, "
              f"difference {_fmt(ap['diff'])}; only {a}: {len(ap['only_' + a])}, only {b}: {len(ap['only_' + b])}", ""]
    lat = summary.get("latency_ms", {})
    L += ["## latency (median, ms)", "", "| directive | first motion | reply |", "|---|---|---|",
          f"| {_fmt(lat.get('directive'))} | {_fmt(lat.get('first_motion'))} | {_fmt(lat.get('reply'))} |", ""]
    for k in ("chair_i", "recall", "answer_accuracy", "clarify_precision", "clarify_recall"):
        if k in summary:
            L.append(f"- {k}: {_fmt(summary[k])}")
    run = summary.get("run")
    if run:
        walls = [e.get("wall_time") or 0.0 for e in eps]
        sims = [e.get("sim_time") or 0.0 for e in eps]
        L += ["", f"- run: {run.get('wall_s')} s wall with {run.get('jobs')} job(s)"
                  + (f", {run['resumed']} episodes kept from an interrupted run" if run.get("resumed") else "")
                  + f"; per episode {sum(walls) / max(len(walls), 1):.1f} s wall, {sum(sims) / max(len(sims), 1):.1f} s sim"]
        if run.get("cpu_s_per_episode") is not None:
            L.append(f"- cost: {run['cpu_s_per_episode']} CPU-s per episode run; speed-up over one worker ≈ "
                     f"{run.get('speedup_est')} (Σ episode CPU-s / wall: an upper estimate, blind to each extra "
                     f"worker's own cold start (~30 CPU-s); measure it with a --jobs 1 run, docs/RAY.md); "
                     f"{run.get('busy_workers_mean')} workers busy on average (Σ episode wall / wall)")
        if run.get("executor") == "ray":
            L.append(f"- ray: {run.get('workers')} workers on {run.get('address')}, "
                     f"{run.get('ray_overhead_s_per_episode')} s Ray overhead per episode (round trip − time in the "
                     f"worker), once per run {run.get('ray_init_s')} s ray.init + {run.get('worker_start_s')} s to start the "
                     f"workers; {run.get('worker_deaths')} worker deaths, {run.get('reruns')} episodes rerun")
    fa = summary.get("failure_analysis")
    if fa:
        L += ["", "## failure analysis", "", f"- NE of failures: {fa['ne_histogram']}",
              f"- near misses (came within 1 m, did not stop there): {fa['near_misses']}",
              f"- loops (path > 3× shortest): {fa['loops']}", f"- reasons: {fa['reasons']}",
              f"- failed only because g is nearest in a straight line, through a wall (NE around walls ≤ 1 m): "
              f"{fa.get('success_around_walls_only', 0)}"]
    failed = [e for e in eps if not e.get("success")]
    if failed:
        L += ["", "## failed episodes", "", "| id | level | scene | reason | NE | utterance |", "|---|---|---|---|---|---|"]
        for e in failed:
            utt = "; ".join(t.get("utterance", "") for t in e.get("turns", []))[:80]
            L.append(f"| {e['id']} | {e['level']} | {e['scene']} | {str(e.get('reason', e.get('error', '')))[:90]} "
                     f"| {_fmt(e.get('ne'))} | {utt} |")
    plots = _plots(out, eps, summary)
    if plots:
        L += ["", "## plots", ""] + [f"![{p}]({p})" for p in plots]
    with open(os.path.join(out, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(L) + "\n")


def _plots(out: str, eps: list[dict], summary: dict) -> list[str]:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    names = []
    lv = summary.get("by_level", {})
    if lv:
        fig, ax = plt.subplots(1, 2, figsize=(8, 3))
        ks = list(lv)
        ax[0].bar(ks, [lv[k].get("sr", 0) for k in ks]); ax[0].set_title("SR per level"); ax[0].set_ylim(0, 1)
        ax[1].bar(ks, [lv[k].get("ne", 0) or 0 for k in ks]); ax[1].set_title("NE per level (m)")
        fig.tight_layout(); fig.savefig(os.path.join(out, "sr_ne_by_level.png"), dpi=80); plt.close(fig)
        names.append("sr_ne_by_level.png")
    lats = {k: [e["latency_ms"][k] for e in eps if e.get("latency_ms", {}).get(k) is not None]
            for k in ("directive", "first_motion", "reply")}
    if any(lats.values()):
        fig, ax = plt.subplots(1, 3, figsize=(9, 2.6))
        for a, (k, v) in zip(ax, lats.items()):
            a.hist(v, bins=20); a.set_title(f"{k} (ms)")
        fig.tight_layout(); fig.savefig(os.path.join(out, "latency_hist.png"), dpi=80); plt.close(fig)
        names.append("latency_hist.png")
    traj_eps = [e for e in eps if e.get("trajectory") and not e.get("success")][:12]
    traj_eps += [e for e in eps if e.get("trajectory") and e.get("success")][:4]
    by_scene: dict[str, list[dict]] = defaultdict(list)
    for e in traj_eps:
        by_scene[e["scene"]].append(e)
    for scene, group in by_scene.items():
        try:
            from sim.groundtruth import occupancy_grid
            from sim.scene import load_scene
            sc = load_scene(scene)
            grid, origin = occupancy_grid(sc, res=0.05)
        except Exception:
            continue
        fig, ax = plt.subplots(figsize=(6, 6))
        h, w = grid.shape
        ax.imshow(grid, origin="lower", cmap="Greys",
                  extent=[origin[0], origin[0] + w * 0.05, origin[1], origin[1] + h * 0.05])
        for e in group:
            t = e["trajectory"]
            ax.plot([p[1] for p in t], [p[2] for p in t], "-", lw=1.2,
                    color="tab:green" if e.get("success") else "tab:red", label=e["id"])
            ax.plot(t[0][1], t[0][2], "o", color="k", ms=3)
        for o in sc.objects:
            if o.id in {i for e in group for i in e.get("goal", {}).get("object_ids", [])} or True:
                ax.text(o.position[0], o.position[1], o.id, fontsize=5)
        ax.set_title(f"{scene}: failures (red) and successes (green)")
        fn = f"traj_{scene.replace(':', '_')}.png"
        fig.tight_layout(); fig.savefig(os.path.join(out, fn), dpi=90); plt.close(fig)
        names.append(fn)
    return names
