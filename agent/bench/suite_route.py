"""The `route` suite: hallway directions in unknown maps (TEN issue H).

The ten basic instruction classes of 001 (Table 3.1-1) and plan examples of 000
(elbow, goal-L / goal-R), as utterances the LLMNode turns into plans. Worlds:
``office`` (T-intersections, an elbow, dead ends), the bench's ``corridors`` scene
(agent/bench/scenes/corridors.yaml, loaded by path)
(three branches per side, for "the second / third corner", which the office
cannot host) and ``gen:`` scenes (one corridor: classes 1 and 4, goals at doors).
Each episode's goal is the point where the directions end, radius 1.5 m; its
``route_class`` extra names the class for the per-class table.

``route_table(results)`` groups results by class; ``run_route_table`` runs the
suite (optionally only a few classes) and prints the table.
"""
from __future__ import annotations

import os
from collections import defaultdict

from agent.bench.episodes import Episode
from agent.bench.suites import register_suite

CORRIDORS = os.path.join(os.path.dirname(__file__), "scenes", "corridors.yaml")
CLASSES = {1: "go straight to the end", 2: "turn right", 3: "turn left", 4: "go back (turn around)",
           5: "turn right at the second corner", 6: "turn left at the second corner",
           7: "turn right at the third corner", 8: "turn left at the third corner",
           9: "go straight to the end and turn right", 10: "go straight to the end and turn left",
           "elbow": "000: around the corner / at the elbow", "goal-L": "000: it is on your left",
           "goal-R": "000: it is on your right"}
R = 1.5  # m, goal radius: "reached the place the directions describe"
LIMIT = 300.0  # s of sim time per episode

# (class, scene, start [x, y, deg], utterance, goal point)
OFFICE = [
    (1, "office", [1.0, 5.0, 0], "go straight to the end of the hallway and stop", [20.0, 5.0]),
    (2, "office", [1.0, 5.0, 0], "turn right, it is straight ahead", [15.0, 0.2]),
    (3, "office", [1.0, 5.0, 0], "turn left, it is straight ahead", [9.0, 10.9]),
    (4, "office", [12.0, 5.0, 0], "turn around and go to the end of the hallway, you are there", [1.2, 5.0]),
    (9, "office", [15.0, 0.5, 90], "go straight to the end and turn right, it is straight ahead", [20.0, 5.0]),
    (10, "office", [15.0, 0.5, 90], "go straight to the end and turn left, it is straight ahead", [1.2, 5.0]),
    ("elbow", "office", [1.0, 5.0, 0], "turn left at the first corner, turn right at the elbow, it is straight ahead",
     [15.0, 11.0]),
    ("elbow", "office", [9.0, 7.0, 90], "go around the corner, it is straight ahead", [15.0, 11.0]),
    ("goal-L", "office", [1.0, 5.0, 0], "turn right, it is on your left", [15.0, 1.5]),
]
CORR = [
    (1, [1.0, 5.0, 0], "go straight to the end of the hallway and stop", [18.5, 5.0]),
    (2, [1.0, 5.0, 0], "turn right, it is straight ahead", [7.0, 1.0]),
    (3, [1.0, 5.0, 0], "turn left, it is straight ahead", [4.5, 9.0]),
    (4, [12.0, 5.0, 0], "turn around and go to the end of the hallway, you are there", [1.5, 5.0]),
    (5, [1.0, 5.0, 0], "turn right at the second corner, it is straight ahead", [12.0, 1.0]),
    (6, [1.0, 5.0, 0], "turn left at the second corner, it is straight ahead", [9.5, 9.0]),
    (7, [1.0, 5.0, 0], "turn right at the third corner, it is straight ahead", [17.0, 1.0]),
    (8, [1.0, 5.0, 0], "turn left at the third corner, it is straight ahead", [14.5, 9.0]),
    (9, [7.0, 1.5, 90], "go straight to the end and turn right, it is straight ahead", [18.5, 5.0]),
    (10, [7.0, 1.5, 90], "go straight to the end and turn left, it is straight ahead", [1.5, 5.0]),
    ("goal-R", [1.0, 5.0, 0], "go straight, it is on your right", [7.0, 5.0]),
]


def _gen_episodes(seed: int) -> list[tuple]:
    """Classes 1 and 4 and door goals on a generated corridor (the corridor runs along +x, y in [0, cw])."""
    from sim.gen import generate_spec
    sp = generate_spec(seed)
    cw = sp["walls"][1]["from"][1]
    length = sp["walls"][0]["to"][0]
    y = round(cw / 2, 3)
    north = sorted(d["pos"][0] for d in sp["doors"] if abs(d["pos"][1] - cw) < 1e-6 and d["pos"][0] > 0.6)
    south = sorted(d["pos"][0] for d in sp["doors"] if abs(d["pos"][1]) < 1e-6 and d["pos"][0] > 0.6)
    name = f"gen:{seed}"
    out = [(1, name, [0.8, y, 0], "go straight to the end of the hallway and stop", [round(length - 1.0, 2), y]),
           (4, name, [round(length / 2, 2), y, 0], "turn around and go to the end of the hallway, you are there",
            [1.0, y])]
    if north:
        out.append(("goal-L", name, [0.8, y, 0], "go straight, it is on your left", [north[0], y]))
    if south:
        out.append(("goal-R", name, [0.8, y, 0], "go straight, it is on your right", [south[0], y]))
    return out


PREFIXES = ("", "please ", "okay, ")  # variant phrasings of the same directions


def _variant(start: list[float], k: int, seed: int) -> list[float]:
    """Start pose of variant k: the hand-placed pose (k = 0) moved up to 0.3 m along / 0.2 m across the
    heading and turned up to 12° (deterministic), so one layout is driven from several starts."""
    import math
    import random
    if k == 0:
        return [float(start[0]), float(start[1]), float(start[2])]
    rnd = random.Random(f"route:{seed}:{k}:{start}")
    a = math.radians(start[2])
    du, dv = rnd.uniform(-0.3, 0.3), rnd.uniform(-0.2, 0.2)
    return [round(start[0] + du * math.cos(a) - dv * math.sin(a), 3),
            round(start[1] + du * math.sin(a) + dv * math.cos(a), 3), round(start[2] + rnd.uniform(-12, 12), 2)]


@register_suite("route")
def route_suite(seed: int = 0, variants: int = 3) -> list[Episode]:
    """Route directions on office, corridors and gen: scenes, each layout from ``variants`` starts and
    phrasings; every episode has ``route_class``."""
    import math
    rows = list(OFFICE) + [(c, CORRIDORS, s, u, g) for c, s, u, g in CORR]
    for gs in (101, 102, 103):
        rows += _gen_episodes(gs)
    eps = []
    for k in range(max(1, variants)):
        for i, (cls, scene, start, utt, goal) in enumerate(rows):
            tag = os.path.basename(scene).replace(".yaml", "").replace(":", "")
            x, y, deg = _variant(start, k, seed)
            eps.append(Episode(id=f"route-{tag}-{cls}-{i:02d}" + (f"-v{k}" if k else ""), scene=scene,
                               start=[x, y, round(math.radians(deg), 4)], turns=[PREFIXES[k % len(PREFIXES)] + utt],
                               level="route", goal={"point": [float(goal[0]), float(goal[1])], "radius": R},
                               time_limit=LIMIT, extra={"route_class": str(cls)}))
    return eps


def route_table(results: list[dict]) -> dict:
    """Per-class {episodes, sr} from episode results that carry ``route_class`` (or ids made by this suite)."""
    groups: dict[str, list[dict]] = defaultdict(list)
    for r in results:
        cls = str(r.get("route_class") or r["id"].split("-")[2])
        groups[cls].append(r)
    return {c: {"episodes": len(v), "sr": round(sum(1 for r in v if r.get("success")) / len(v), 4),
                "what": CLASSES.get(int(c) if c.isdigit() else c, c)} for c, v in groups.items()}


def run_route_table(classes: list[str] | None = None, scenes: list[str] | None = None,
                    lidar_only: bool = False) -> dict:
    """Run (part of) the suite (real system, or :func:`run_lidar_only`) and return {"by_class", "episodes"}."""
    from agent.bench.runner import run_episode
    results = []
    for ep in route_suite(variants=1):
        if classes and ep.extra["route_class"] not in classes:
            continue
        if scenes and not any(s in ep.scene for s in scenes):
            continue
        r = run_lidar_only(ep) if lidar_only else run_episode(ep)
        r["route_class"] = ep.extra["route_class"]
        print(f"{ep.id}: {'ok' if r.get('success') else 'FAIL'} ne={r.get('ne')} {r.get('reply', '')[:80]}", flush=True)
        results.append(r)
    return {"by_class": route_table(results), "episodes": results}


def run_lidar_only(ep: Episode) -> dict:
    """One episode without camera or VLM: the rules LLM parses the turn, SimNode + TEN drive it.

    A fast check of the TEN's route following (about 3x faster than the full system
    on a loaded CPU); success = TEN succeeded, no collision, and the final ground-truth
    position within the goal radius (Euclidean here; the full runner uses geodesic NE).
    """
    import json
    import math

    from agent.bench.runner import payload_sink
    from agent.core.bus import InProcBus
    from agent.llm.backends import make_backend
    from agent.core.msgs import String
    from agent.core.node import Node
    from agent.core.payloads import Status
    from sim.config import SimConfig
    from sim.node import SimNode
    from ten.config import TenConfig
    from ten.node import TaskExecutionNode
    d = make_backend("rules").parse(ep.turns[0])
    out = {"id": ep.id, "level": ep.level, "scene": ep.scene, "route_class": ep.extra.get("route_class"),
           "plan": d.get("plan")}
    if d.get("intent") != "route" or "?" in (d.get("plan") or ["?"]):
        return dict(out, success=False, reason=f"not a complete route plan: {d}")
    bus = InProcBus(realtime_factor=None)
    sim = SimNode(bus, ep.scene, SimConfig(camera_hz=0.01), start=tuple(ep.start))
    ten = TaskExecutionNode(bus, TenConfig())
    probe = Node("route_probe", bus)
    st: list[dict] = []
    probe.create_subscription(String, "/ten/status", payload_sink(Status, st.append, "/ten/status"))
    try:
        bus.spin_until(lambda: ten.map is not None, timeout=2.0)
        probe.create_publisher(String, "/llm/directive").publish(
            String(json.dumps({"intent": "route", "id": ep.id, "plan": d["plan"]})))
        end = lambda: next((s for s in st if s["state"] in ("succeeded", "failed", "canceled")  # noqa: E731
                            and (s.get("goal") or {}).get("id") == ep.id), None)
        bus.spin_until(lambda: end() is not None, timeout=ep.time_limit)
        s = end()
        x, y, _ = sim.world.pose
        gx, gy = ep.goal["point"]
        ne = math.hypot(x - gx, y - gy)
        ok = bool(s and s["state"] == "succeeded" and ne <= ep.goal.get("radius", 1.0) and not sim.world.collisions)
        return dict(out, success=ok, ne=round(ne, 3), status=s["state"] if s else "timeout",
                    reply=(s or {}).get("message", ""), sim_time=round(bus.now(), 1),
                    collisions=len(sim.world.collisions), final_pose=[round(x, 2), round(y, 2)])
    finally:
        ten.destroy()
        sim.destroy()
        sim.world.close()
