"""Training grammar for talk that is not a request: chat frames, statements about things, and
requests that only sound like refusals ("don't worry, just go to the door")."""
from __future__ import annotations

import random

from agent.llm.nlu import frames as F
from agent.llm.nlu import grammar as G
from agent.llm.nlu.grammar import Clause, Seg, pick


def chat(rng: random.Random) -> Clause:
    r = rng.random()
    if r < 0.6:
        return G.chat(rng)
    if r < 0.75:
        f = pick(rng, F.CHAT_FRAMES)
        return Clause(G.frame(f, {"X": [(pick(rng, F.CHAT_TOPICS), None)]}), "chat", {"intent": "chat"})
    return statement(rng)


def statement(rng: random.Random) -> Clause:
    """'there's a lamp in the kitchen', 'i put my keys on the desk': about things, no request, no slots."""
    f = pick(rng, F.STATEMENTS)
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
    """A motion clause inside 'don't worry, just ...': still the same request."""
    return Clause(G.frame(pick(rng, F.REQ_WRAP), {"C": c.segs}), c.intent, c.directive)
