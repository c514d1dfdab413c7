"""Training grammar for talk that is not a request: chat frames, statements about things, and
requests that only sound like refusals ("don't worry, just go to the door")."""
from __future__ import annotations

import random

from agent.llm.nlu import talk_frames as TF
from agent.llm.nlu import grammar as G
from agent.llm.nlu.grammar import Clause, Seg, pick


def chat(rng: random.Random) -> Clause:
    r = rng.random()
    if r < 0.6:
        return G.chat(rng)
    if r < 0.75:
        f = pick(rng, TF.CHAT_FRAMES)
        return Clause(G.frame(f, {"X": [(pick(rng, TF.CHAT_TOPICS), None)]}), "chat", {"intent": "chat"})
    return statement(rng)


def statement(rng: random.Random) -> Clause:
    """'there's a lamp in the kitchen', 'i put my keys on the desk': about things, no request, no slots."""
    f = pick(rng, TF.STATEMENTS)
    t, _ = G.target_np(rng, rich=0.2, room=False)
    name = G.object_name(rng)
    ti: list[Seg] = [("an" if name[:1] in "aeiou" else "a", None), (name, None)]
    rs, _ = G.room_segs(rng)
    room, _ = G.room_segs(rng, lead=False)
    rel, _ = G.relation_segs(rng, allow_between=False)
    fill = {"T": t, "TI": ti, "T0": [(name, None)], "RL": rs, "R": [("the", None)] + room, "REL": rel}
    segs = [(txt, None) for txt, _ in G.frame(f, fill)]  # talk: nothing in it is a slot
    return Clause(segs, "chat", {"intent": "chat"})


def request_wrap(rng: random.Random, c: Clause) -> Clause:
    """A motion clause inside 'don't worry, just ...', 'I said ...' or with a negated side condition ('turn
    left, don't hit the wall'): still the same request."""
    r = rng.random()
    if r < 0.4:
        return Clause(G.frame(pick(rng, TF.REQ_WRAP), {"C": c.segs}), c.intent, c.directive)
    if r < 0.6:
        return Clause(G.frame(pick(rng, TF.REQ_EMPHATIC), {"C": c.segs}), c.intent, c.directive)
    x, _ = G.simple_np(rng, "TGT")
    tail = G.frame(pick(rng, TF.CONSTRAINT_TAILS), {"X": x, "Y": [(pick(rng, ["other", "big", "red", "blue", "small"]), None)]})
    join = [(pick(rng, [",", "", ",", "-", "and"]), None)] if rng.random() < 0.7 else []
    return Clause(c.segs + join + [(t, None) for t, _ in tail], c.intent, c.directive)


def answer(rng: random.Random) -> Clause:
    """A reply to the robot's question: 'the second one', 'the red one by the door' (class navigate with no
    object name: decoded as 'no place named', which the LLMNode reads against its open question), or
    yes / no / neither (chat)."""
    from agent.llm.nlu import vocab as V
    if rng.random() < 0.3:
        return Clause([(pick(rng, TF.ANSWER_YN), None)], "chat", {"intent": "chat"})
    f = pick(rng, TF.ANSWER_NP)
    w = pick(rng, [k for k in V.ORDINALS if " " not in k])
    a = G._attrs(rng) or [pick(rng, V.COLOURS)]
    side = pick(rng, ["left", "right"])
    t: dict = {"category": None}  # only "the one by the door" keeps a target: a spot by the anchor
    fill: dict[str, list[Seg]] = {"O": [(w, "ORD")], "A": [(x, "ATTR") for x in a], "D": [(side, None)]}
    if "{O}" in f:
        t["ordinal"] = V.ORDINALS[w]
    if "{A}" in f:
        t["attributes"] = a
    if "{REL}" in f:
        r_segs, rel = G.relation_segs(rng, allow_between=False)
        fill["REL"] = r_segs
        t["relation"] = rel
    if rng.random() < 0.15:  # "not the first one", "no, not the red one": a refusal of one choice (talk)
        segs = [(pick(rng, ["not", "no, not", "no not", "not that,", "definitely not"]), None)]
        return Clause(segs + [(txt, None) for txt, _ in G.frame(f, fill)], "chat", {"intent": "chat"})
    if "{REL}" not in f:  # nothing to go to by itself
        return Clause(G.frame(f, fill), "navigate", {"intent": "unknown", "reason": "I did not catch where to go."})
    return Clause(G.frame(f, fill), "navigate", {"intent": "navigate", "target": t})
