"""The `rooms` suite: "find the X in the R" with X out of view and R another room than the start's (issue 22).

Sampled like `search` (random free start inside the building, target not visible from it), but the
target is named with its room, and the start lies in a different room, so the robot must go to R. The
report adds the share of the episode's time spent outside R (from the ground-truth trajectory: each
stretch between two pose samples counts where it starts), overall and from the first moment in R on:
``python -m agent.bench.suite_rooms report OUT [OUT2 ...]``. Targets are named so that R holds exactly
one thing of that description; the category may also exist in other rooms (then only the room word
tells them apart).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import sys
from collections import defaultdict

from agent.bench.episodes import Episode
from agent.bench.suites import SceneSampler, register_suite

TEMPLATES = ["find the {d} in the {r}", "look for the {d} in the {r}", "search for the {d} in the {r}",
             "can you find the {d} in the {r}"]
LIMIT = 300.0  # s of sim time per episode
SCENES = ("office", "apartment", "lab", "gen:10001", "gen:10002", "gen:10003")  # gen:10000+: typed rooms


def _human(room: str) -> str:
    from sim.floorplan import human_room_name
    return human_room_name(room)


def _describe_in_room(obj, objects) -> str | None:
    """The shortest 'X' such that 'the X in the R' picks ``obj`` out (category, else attribute + category)."""
    same = [o for o in objects if o.category == obj.category and o.room == obj.room]
    if len(same) == 1:
        return obj.category.replace("_", " ")
    for a in obj.attributes:
        if sum(1 for o in same if a in o.attributes) == 1:
            return f"{a} {obj.category}".replace("_", " ")
    return None


def room_episodes(scene_name: str, n: int, seed: int) -> list[Episode]:
    """``n`` room-directed find episodes on one scene (deterministic for a seed)."""
    rnd = random.Random(f"rooms:{scene_name}:{seed}")
    s = SceneSampler(scene_name)
    if not s.scene.rooms:
        return []
    targets = [o for o in s.scene.objects if o.room and o.kind not in ("door", "window", "wall")
               and o.category not in ("wall", "floor", "ceiling", "door", "window")
               and _describe_in_room(o, s.scene.objects)]
    eps: list[Episode] = []
    for pose, vis in s.starts(rnd):
        if len(eps) >= n:
            break
        here = s.scene.room_at(pose[0], pose[1])
        if here is None:
            continue
        cands = [o for o in targets if o.id not in vis and o.room != here]
        if not cands:
            continue
        o = rnd.choice(cands)
        text = rnd.choice(TEMPLATES).format(d=_describe_in_room(o, s.scene.objects), r=_human(o.room))
        eps.append(Episode(id=f"rooms-{scene_name.replace(':', '')}-{len(eps):02d}", scene=scene_name,
                           start=list(pose), turns=[text], level="medium", goal={"object_ids": [o.id]},
                           time_limit=LIMIT, extra={"room": o.room, "start_room": here}))
    return eps


@register_suite("rooms")
def rooms_suite(seed: int = 0, per_scene: int = 4) -> list[Episode]:
    """Room-directed find episodes: ``per_scene`` on each of office, apartment, lab, gen:101..103."""
    eps: list[Episode] = []
    for scene in SCENES:
        eps += room_episodes(scene, per_scene, seed)
    return eps


def outside_share(r: dict, scene, after_entry: bool = False) -> float | None:
    """Share of the episode's time the robot spent outside the named room (``after_entry``: counted from
    the first moment it stood in it, so the way there is not counted; None when it never got in)."""
    traj = r.get("trajectory") or []
    room = r.get("room")
    if len(traj) < 2 or not room:
        return None
    out = tot = 0.0
    inside_yet = not after_entry
    for a, b in zip(traj, traj[1:]):
        here = scene.room_at(float(a[1]), float(a[2])) == room
        inside_yet = inside_yet or here
        if not inside_yet:
            continue
        dt = float(b[0]) - float(a[0])
        tot += dt
        if not here:
            out += dt
    return out / tot if tot > 0 else None


def report(paths: list[str], out=sys.stdout) -> dict:
    """SR, SPL and time outside the named room for each run directory (its episodes.jsonl)."""
    from sim.scene import load_scene
    scenes: dict = {}
    table = {}
    for p in paths:
        rows = [json.loads(x) for x in open(os.path.join(p, "episodes.jsonl"), encoding="utf-8") if x.strip()]
        by = defaultdict(list)
        for r in rows:
            sc = scenes.setdefault(r["scene"], load_scene(r["scene"]))
            r["outside"] = outside_share(r, sc)
            r["outside_after"] = outside_share(r, sc, after_entry=True)
            by[r["scene"]].append(r)
        res = {}
        for key, rs in [("all", rows), *sorted(by.items())]:
            sh = [r["outside"] for r in rs if r.get("outside") is not None]
            sa = [r["outside_after"] for r in rs if r.get("outside_after") is not None]
            res[key] = {"n": len(rs), "sr": round(sum(bool(r.get("success")) for r in rs) / len(rs), 3),
                        "spl": round(sum(float(r.get("spl") or 0.0) for r in rs) / len(rs), 3),
                        "outside_share": round(sum(sh) / len(sh), 3) if sh else None,
                        "outside_after_entry": round(sum(sa) / len(sa), 3) if sa else None,
                        "entered": f"{len(sa)}/{len(rs)}",
                        "wall_s": round(sum(float(r.get("wall_time") or 0) for r in rs) / len(rs), 1),
                        "reasons": sorted({str(r.get("reason")) for r in rs if not r.get("success")})}
        table[p] = res
        print(f"== {p}", file=out)
        for key, v in res.items():
            print(f"  {key:10s} n={v['n']:3d} SR={v['sr']:.2f} SPL={v['spl']:.2f} outside={v['outside_share']} "
                  f"outside_after_entry={v['outside_after_entry']} entered={v['entered']} "
                  f"wall={v['wall_s']}s {'; '.join(v['reasons'])[:160]}", file=out)
    return table


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agent.bench.suite_rooms")
    sub = ap.add_subparsers(dest="cmd", required=True)
    rp = sub.add_parser("report", help="SR, SPL and share of time outside the named room per run")
    rp.add_argument("runs", nargs="+")
    a = ap.parse_args(argv)
    report(a.runs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
