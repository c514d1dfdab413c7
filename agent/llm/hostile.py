"""`nacbot bench --suite hostile`: non-requests that mention motion, through the real LLMNode.

Every utterance of tests/data/hostile.jsonl (dev split) and hostile_heldout.jsonl (never tuned
on) is published on /nac/user_text of an in-process bus as a request envelope {"text", "id"};
the LLMNode's /llm/directive and /nac/reply are collected. Reported: motions from non-requests
(goal 0), motion recall on the genuine requests phrased alike, per category, and the fuzz
(3000 fixed-seed utterances through the parser: exceptions, out-of-bound or non-finite amounts).
No world is needed: a scripted object list stands in for the VLMNode (one object per kind, so
requests never need a clarification).
"""
from __future__ import annotations

import json
import time
from collections import Counter, defaultdict
from pathlib import Path

from agent.core.payloads import Directive, Reply, decode_dict, user_text
from agent.llm import fuzz
from agent.llm.backends import make_backend
from agent.llm.config import LlmConfig

DATA = Path(__file__).resolve().parents[2] / "tests" / "data"
MOTION = ("navigate", "find", "move", "route", "sequence")

# One object per kind: a grounded request moves at once (no "which one?").
OBJECTS = [
    {"id": "table_1", "label": "table", "confidence": 0.9, "attributes": ["wooden"], "position": [2.0, 1.0, 0.375], "size": [1.2, 0.8, 0.75], "room": "living room"},
    {"id": "chair_1", "label": "chair", "confidence": 0.9, "attributes": ["black"], "position": [2.0, 0.3, 0.45], "size": [0.5, 0.5, 0.9], "room": "living room"},
    {"id": "box_red", "label": "box", "confidence": 0.9, "attributes": ["red"], "position": [3.5, -1.0, 0.2], "size": [0.4, 0.4, 0.4], "room": "kitchen"},
    {"id": "box_blue", "label": "box", "confidence": 0.9, "attributes": ["blue"], "position": [4.0, 2.5, 0.15], "size": [0.3, 0.3, 0.3], "room": "kitchen"},
    {"id": "door_1", "label": "door", "confidence": 0.9, "attributes": [], "position": [5.0, 0.0, 1.0], "size": [0.1, 0.9, 2.0], "room": "kitchen"},
    {"id": "sofa_1", "label": "sofa", "confidence": 0.9, "attributes": ["grey"], "position": [-1.5, 1.0, 0.4], "size": [2.0, 0.9, 0.8], "room": "living room"},
    {"id": "fridge_1", "label": "fridge", "confidence": 0.9, "attributes": ["white"], "position": [4.5, -2.0, 0.9], "size": [0.7, 0.7, 1.8], "room": "kitchen"},
    {"id": "window_1", "label": "window", "confidence": 0.9, "attributes": [], "position": [-3.0, 2.0, 1.2], "size": [0.1, 1.2, 1.0], "room": "living room"},
    {"id": "plant_1", "label": "plant", "confidence": 0.9, "attributes": ["green"], "position": [-2.5, -1.5, 0.4], "size": [0.4, 0.4, 0.8], "room": "living room"},
    {"id": "lamp_1", "label": "lamp", "confidence": 0.9, "attributes": [], "position": [-2.0, 2.2, 0.8], "size": [0.3, 0.3, 1.6], "room": "living room"},
    {"id": "counter_1", "label": "kitchen counter", "confidence": 0.9, "attributes": [], "position": [3.8, -2.2, 0.45], "size": [2.0, 0.6, 0.9], "room": "kitchen"},
]


def load(path: Path | str) -> list[dict]:
    """Rows {"text", "category", "motion"} of a hostile data file."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


# The rig's floor plan (/map/rooms), consistent with OBJECTS' rooms: rooms are goals and filters.
FLOOR_PLAN = [{"name": "living room", "polygon": [[-3.5, -3.0], [2.8, -3.0], [2.8, 3.0], [-3.5, 3.0]]},
              {"name": "kitchen", "polygon": [[2.8, -3.0], [5.5, -3.0], [5.5, 3.0], [2.8, 3.0]]},
              {"name": "hallway", "polygon": [[5.5, -1.0], [9.0, -1.0], [9.0, 1.0], [5.5, 1.0]]}]


class NodeRig:
    """An in-process bus with the real LLMNode and a tester node playing the VLMNode."""

    def __init__(self, cfg: LlmConfig | None = None, objects: list[dict] | None = None):
        from agent.core.bus import InProcBus
        from agent.llm.node import LLMNode
        from agent.core.msgs import Odometry, String, json_msg
        from agent.core.node import Node
        self._String = String
        self.bus = InProcBus(realtime_factor=None)
        self.node = LLMNode(self.bus, cfg or LlmConfig())
        self.tester = Node("hostile_bench", self.bus)
        self.replies: list[dict] = []
        self.directives: list[dict] = []
        self.tester.create_subscription(String, "/nac/reply", lambda m: self.replies.append(decode_dict(Reply, m.data)))
        self.tester.create_subscription(String, "/llm/directive",
                                        lambda m: self.directives.append(decode_dict(Directive, m.data)))
        self.pub_text = self.tester.create_publisher(String, "/nac/user_text")
        self.tester.create_publisher(String, "/vlm/objects").publish(json_msg(objects or OBJECTS))
        self.tester.create_publisher(String, "/vlm/detections").publish(
            json_msg({"stamp": 0.0, "perception": "simulator ground truth", "objects": []}))
        self.tester.create_publisher(Odometry, "/odom").publish(Odometry())
        self.tester.create_publisher(String, "/map/rooms").publish(json_msg(FLOOR_PLAN))
        self._n = 0
        self.spin()

    def spin(self) -> None:
        """Deliver everything queued (bus time, no wall-clock waits)."""
        self.bus.spin_until(lambda: False, timeout=0.0)
        for _ in range(20):
            self.bus.spin_once(0.0)

    def say(self, text: str) -> tuple[list[dict], list[dict]]:
        """(motion directives, replies to this request) for one utterance; then a stop resets the node."""
        self._n += 1
        rid = f"hostile-{self._n}"
        nd, nr = len(self.directives), len(self.replies)
        self.pub_text.publish(self._String(user_text(text, id=rid)))
        self.spin()
        moves = [d for d in self.directives[nd:] if d.get("intent") != "stop"]
        replies = [r for r in self.replies[nr:] if r.get("in_reply_to") in (rid, None)]
        self.pub_text.publish(self._String(user_text("stop", id=rid + "-reset")))
        self.spin()  # no task or open question carries over to the next utterance
        return moves, replies


def score_file(rig: NodeRig, rows: list[dict]) -> dict:
    """Motions from non-requests and recall on requests for one data file."""
    false_moves: list[dict] = []
    missed: list[dict] = []
    by_cat: dict[str, Counter] = defaultdict(Counter)
    episodes: list[dict] = []
    no_reply = 0
    for i, r in enumerate(rows):
        moves, replies = rig.say(r["text"])
        final = [x for x in replies if x.get("final")]
        no_reply += not final and not r["motion"]
        moved = bool(moves)
        asked = any(x.get("kind") == "clarify" or str(x.get("text", "")).rstrip().endswith("?") for x in replies)
        c = by_cat[r["category"]]
        c["n"] += 1
        c["moved"] += moved
        ok = moved if r["motion"] else not moved
        if not r["motion"] and moved:
            false_moves.append({"text": r["text"], "category": r["category"], "directives": moves})
        c["asked"] += asked and not moved
        if r["motion"] and not moved:
            missed.append({"text": r["text"], "asked": asked, "reply": (final or replies or [{}])[-1].get("text")})
        episodes.append({"id": f"hostile_{i:04d}", "level": r["category"], "scene": "none", "success": ok,
                         "text": r["text"]})
    non = [r for r in rows if not r["motion"]]
    req = [r for r in rows if r["motion"]]
    return {
        "n": len(rows), "non_requests": len(non), "requests": len(req),
        "motions_from_non_requests": len(false_moves),
        "request_motion_recall": (len(req) - len(missed)) / max(1, len(req)),
        "requests_moved": len(req) - len(missed),
        "requests_moved_or_asked_back": len(req) - sum(not m["asked"] for m in missed),
        "non_requests_without_final_reply": no_reply,
        "by_category": {k: dict(v) for k, v in sorted(by_cat.items())},
        "false_motions": false_moves, "missed_requests": missed, "episodes": episodes,
    }


def run_fuzz(n: int = 3000, seed: int = 0, cfg: LlmConfig | None = None) -> dict:
    """`n` fuzzed utterances through the rules parser: exceptions and bound violations (goal 0, 0)."""
    cfg = cfg or LlmConfig()
    b = make_backend("rules", cfg)
    exc: list[str] = []
    bad: list[dict] = []
    intents: Counter = Counter()
    t0 = time.perf_counter()
    for u in fuzz.utterances(n, seed):
        try:
            d = b.parse(u)
        except Exception as e:  # counted, never raised: the figure is the point
            exc.append(f"{u[:80]!r}: {type(e).__name__}: {e}")
            continue
        intents[d.get("intent")] += 1
        p = fuzz.amount_problem(d, cfg.parse_max_move_m, cfg.parse_max_rotate_deg)
        if p:
            bad.append({"text": u[:200], "problem": p})
    return {"n": n, "seed": seed, "exceptions": len(exc), "bad_amount_directives": len(bad),
            "motion_directives": sum(intents[k] for k in MOTION), "intents": dict(intents),
            "wall_s": round(time.perf_counter() - t0, 3), "exception_examples": exc[:5], "bad_examples": bad[:5]}


def run_hostile_bench(cfg: LlmConfig | None = None, fuzz_n: int = 3000, seed: int = 0) -> dict:
    """The whole suite; summary numbers first, then the failures for reading."""
    cfg = cfg or LlmConfig()
    t0 = time.perf_counter()
    rig = NodeRig(cfg)
    dev = score_file(rig, load(DATA / "hostile.jsonl"))
    held = score_file(rig, load(DATA / "hostile_heldout.jsonl"))
    fz = run_fuzz(fuzz_n, seed, cfg)
    return {
        "motions_from_non_requests": dev["motions_from_non_requests"] + held["motions_from_non_requests"],
        "non_requests": dev["non_requests"] + held["non_requests"],
        "request_motion_recall": (dev["requests_moved"] + held["requests_moved"]) / max(1, dev["requests"] + held["requests"]),
        "heldout_motions_from_non_requests": held["motions_from_non_requests"],
        "heldout_request_motion_recall": held["request_motion_recall"],
        "dev": {k: v for k, v in dev.items() if k != "episodes"},
        "heldout": {k: v for k, v in held.items() if k != "episodes"},
        "fuzz_utterances": fz["n"], "fuzz_exceptions": fz["exceptions"],
        "fuzz_bad_amount_directives": fz["bad_amount_directives"],
        "fuzz": fz,
        "bus_errors": len(rig.bus.errors),
        "wall_s": round(time.perf_counter() - t0, 2),
        "episodes": dev["episodes"] + [dict(e, id=e["id"].replace("hostile_", "hostile_held_")) for e in held["episodes"]],
    }


if __name__ == "__main__":  # python -m agent.llm.hostile
    rep = run_hostile_bench()
    print(json.dumps({k: v for k, v in rep.items() if k != "episodes"}, indent=1, default=str))
