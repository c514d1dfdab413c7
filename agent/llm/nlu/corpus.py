"""The generated training corpus: grammar clauses + noise -> (words, BIO tags, class, directive).

`build(n, seed)` is deterministic: the same seed gives the same corpus on every machine.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

from agent.llm import routes
from agent.llm.nlu import grammar as G
from agent.llm.nlu import gpsr, noise, sequences, speaker, styles, talk
from agent.llm.nlu import queries as Q
from agent.llm.nlu.decode import route_plan
from agent.llm.nlu.tags import words as split_words
from agent.llm.normalize import clean

_PUNCT = set(",.!?;:-'\"()[]{}…")


@dataclass
class Example:
    text: str
    words: list[str]
    tags: list[str]
    intent: str
    directive: dict


def to_example(segs: list[G.Seg], intent: str, directive: dict, rng: random.Random, typo_rate: float) -> Example:
    ws: list[str] = []
    tags: list[str] = []
    for text, slot in segs:
        first = True
        for w in split_words(text):
            if slot is None or (w in _PUNCT and first and slot != "SEP"):  # a lone "," can be a step boundary
                tags.append("O")
            else:
                tags.append(("B-" if first else "I-") + slot)
                first = False
            if w.isalpha() and rng.random() < typo_rate:
                w = noise.typo(rng, w)
            ws.append(w)
    return Example(" ".join(ws), ws, tags, intent, directive)


_ROUTE_PARTS = {
    "start": ["go down the hall", "go straight down the corridor", "head down this hallway", "go out the door and turn left",
              "turn around and go down the hall", "go to the end of the hallway", "walk straight ahead",
              "turn right out of the room", "keep going straight", "head straight down the hall", "go left down the corridor"],
    "mid": ["take the second left", "take the first right", "turn left at the end", "turn right at the intersection",
            "go past two intersections", "make a left at the corner", "hang a right at the t junction",
            "take the next left", "turn left at the elbow", "go right at the end of the hall",
            "at the junction go left", "follow the corridor around the bend", "take the third right"],
    "lift": ["take the elevator up to the second floor", "take the lift to the third floor",
             "go up the stairs to the first floor", "take the elevator down to the ground floor",
             "ride the elevator to floor 2", "take the stairs up one floor"],
    "goal": ["it's the door on your right", "it's on the left", "it's straight ahead", "you'll see it on your left",
             "the room is on your right", "it's the last door on the left", "it is right in front of you",
             "it's at the end of the hall", "and it's the second door on the right"],
}


def route(rng: random.Random) -> G.Clause | None:
    """Hallway directions; the plan comes from the route grammar (kept: it is exact on what it reads)."""
    parts = [G.pick(rng, _ROUTE_PARTS["start" if rng.random() < 0.85 else "lift"])]
    for _ in range(rng.choice([0, 1, 1, 2])):
        parts.append(G.pick(rng, _ROUTE_PARTS["mid"]))
    if rng.random() < 0.85:
        parts.append(G.pick(rng, _ROUTE_PARTS["goal"]))
    joins = [", then ", " and then ", ", ", " then ", ", and "]
    text = parts[0] + "".join(G.pick(rng, joins) + p for p in parts[1:])
    frag = routes.plan_fragment(text)
    if not frag:
        return None
    return G.Clause([(text, None)], "route", {"intent": "route", "plan": routes.complete(frag)})


# class -> (generator, share of the corpus); the compound and talk grammars replace the basic ones
GENERATORS = {
    "navigate": (G.navigate, 0.2), "find": (G.find, 0.08), "rotate": (G.rotate, 0.06), "forward": (G.forward, 0.045),
    "backward": (G.backward, 0.035), "stop": (G.stop, 0.035), "describe": (G.describe, 0.035),
    "where": (Q.where, 0.06), "count": (Q.count, 0.05), "property": (Q.property_q, 0.045),
    "placement": (Q.placement, 0.05), "exists": (Q.exists, 0.04), "state": (G.state, 0.03),
    "capabilities": (G.capabilities, 0.025), "unsupported": (G.unsupported, 0.06), "chat": (talk.chat, 0.05),
    "non_request": (G.non_request, 0.05), "sequence": (sequences.sequence, 0.09), "answer": (talk.answer, 0.02),
    "gpsr": (gpsr.command, 0.09),  # the second, structurally different grammar (competition-style commands)
    "styles": (styles.command, 0.09),  # corrections, statements then "go to it", lead-ins, room lists (task D)
    # task L6: verb-less goal lists, remarks before/after a request, goals named as goals, "{N}-wards",
    # telegraphic fragments (the kinds of miss of the third tuning probe, nlu_probe3.md)
    "lists": (sequences.bare_list, 0.035), "asides": (styles.asided, 0.06), "goals": (styles.goal_frame, 0.025),
    "wards": (styles.wards, 0.008), "telegraphic": (styles.telegraphic, 0.015),
    # with `speaker=True` only (session 3; off for the committed weights, see TrainConfig.speaker):
    "enumerated": (sequences.enumerated, 0.03),  # "waypoint one: X. waypoint two: Y", "1) X 2) Y"
    "speaker": (speaker.utterance, 0.18),  # the second, independently written source: a compositional speaker
}
SPEAKER_SOURCES = ("enumerated", "speaker")
_WRAPPABLE = {"navigate", "find", "rotate", "forward", "backward", "sequence"}


def sample(rng: random.Random, speaker_sources: bool = False) -> G.Clause:
    """One clause; without `speaker_sources` their weight is 0, so the draws are those of the corpus before them."""
    names = list(GENERATORS) + ["route"]
    weights = [w if speaker_sources or k not in SPEAKER_SOURCES else 0.0 for k, (_, w) in GENERATORS.items()] + [0.03]
    while True:
        name = rng.choices(names, weights)[0]
        c = route(rng) if name == "route" else GENERATORS[name][0](rng)
        if c is None:
            continue
        if name in _WRAPPABLE and rng.random() < 0.07:
            c = talk.request_wrap(rng, c)
        if name == "navigate" and rng.random() < 0.06:  # a false start: only the corrected target counts
            wrong = G.navigate(rng)
            c = G.Clause(noise.false_start(rng, wrong.segs, c.segs), c.intent, c.directive)
        return c


def build(n: int, seed: int = 0, typo_rate: float = 0.035, speaker: bool = False) -> list[Example]:
    """n distinct examples from one seed (duplicates of the same text are skipped); `speaker` mixes in the
    second source (speaker.py) and enumerated lists."""
    rng = random.Random(seed)
    out: list[Example] = []
    seen: set[str] = set()
    tries = 0
    while len(out) < n and tries < n * 5:
        tries += 1
        c = sample(rng, speaker)
        segs = noise.realise(rng, c.segs, c.intent) if not c.dressed else \
            noise.nonnative(rng, c.segs) if rng.random() < 0.1 else noise.textspeak(rng, c.segs) if rng.random() < 0.06 \
            else c.segs
        ex = to_example(segs, c.intent, c.directive, rng, typo_rate)
        if not ex.words or ex.text in seen:
            continue
        if c.intent == "route":  # the plan of what was finally said (noise may drop words)
            if not routes.plan_fragment(clean(" ".join(ex.words)).text):
                continue
            ex.directive = {"intent": "route", "plan": route_plan(ex.words)}
        seen.add(ex.text)
        out.append(ex)
    return out
