"""A second training grammar, built unlike grammar.py: commands in the style of service-robot competitions.

RoboCup@Home's GPSR (general purpose service robot) commands chain a place, an object and a person in
one sentence ("Navigate to the bedside table, then find a cup", "Tell me how many drinks there are on
the shelf", "Locate the person sitting on the couch"). This generator composes such commands from
slots of its own (places, placements, people, "tell me" reports) so the model does not learn one
grammar's surface. Written from how such commands are phrased in general, not from any test set.
"""
from __future__ import annotations

import random

from agent.llm.nlu import grammar as G
from agent.llm.nlu import vocab as V
from agent.llm.nlu.grammar import Clause, Seg, pick

GO = ["go to", "navigate to", "move to", "head to", "reach", "get to", "drive to", "proceed to", "walk to",
      "go over to", "make your way to", "travel to", "enter", "go into", "visit"]
FIND = ["find", "locate", "look for", "search for", "spot", "seek", "try to find", "look around for",
        "find out where", "search the area for"]
FIND_PERSON = ["find", "locate", "look for", "search for", "meet", "go to", "approach", "reach"]
PEOPLE = ["person", "man", "woman", "child", "guest", "visitor", "girl", "boy", "lady", "gentleman", "kid"]
POSES = [("sitting on", "on"), ("standing next to", "next_to"), ("standing by", "near"), ("sitting at", "near"),
         ("lying on", "on"), ("waiting by", "near"), ("next to", "next_to"), ("near", "near"), ("beside", "next_to"),
         ("standing in front of", "in_front_of"), ("behind", "behind"), ("at", "near")]
JOIN = [", then", " then", " and", ", and", ", and then", " and then", ". then", ", after that", " and after that",
        "; then", ", next", " and next", ", afterwards", ". after that", ", once there", " and once there"]
PRE = ["", "", "", "", "please", "could you", "could you please", "can you", "i want you to", "i need you to",
       "robot,", "robot, please", "would you", "you have to", "your task is to", "i would like you to", "kindly"]
POST = ["", "", "", "", ".", "please", "please.", "thanks", "thank you", "now", "for me"]
TELL = ["tell me", "say", "report", "let me know", "inform me", "tell me please", "can you tell me",
        "could you tell me", "please tell me", "find out and tell me", "go and tell me", "count and tell me"]
UNSUPPORTED = [("bring me {T} from {L}", "bring"), ("get me {T} from {L}", "bring"), ("fetch {T} from {L}", "bring"),
               ("carry {T} from {L} to {L2}", "carry"), ("deliver {T} to {L2}", "give"),
               ("give {T} to the {P} in {R}", "give"), ("hand {T} to the {P}", "give"),
               ("put {T} on {L2}", "put"), ("place {T} on {L2}", "put"), ("grasp {T} from {L}", "pick_up"),
               ("pick up {T} from {L}", "pick_up"), ("grab {T} on {L}", "pick_up"), ("take {T} off {L}", "pick_up"),
               ("follow the {P} at {L}", "follow"), ("follow the {P} from {L} to {L2}", "follow"),
               ("guide the {P} from {L} to {L2}", "guide"), ("escort the {P} to {R}", "guide"),
               ("lead the {P} to {L2}", "guide"), ("clean {R}", "clean"), ("tidy up {R}", "clean"),
               ("open the door of {R}", "open"), ("switch on the lights in {R}", "other"),
               ("make me a coffee", "other"), ("wash {T}", "other"), ("water the plants in {R}", "other"),
               ("throw away {T}", "other")]


def _np(rng: random.Random, role: str = "TGT", indefinite: bool = False) -> tuple[list[Seg], dict]:
    """A plain object phrase (no relation): the things GPSR commands name."""
    return G.simple_np(rng, role, structure=rng.random() < 0.1, indefinite=indefinite)


def _room(rng: random.Random, det: bool = True) -> tuple[list[Seg], str]:
    said, norm = G.room_name(rng)
    segs: list[Seg] = [("the", None)] if det and not said.startswith("room") and rng.random() < 0.8 else []
    return segs + [(said, "ROOM")], norm


def _words(text: str) -> list[Seg]:
    return [(text, None)] if text else []


def go_room(rng: random.Random) -> Clause:
    rs, room = _room(rng)
    return Clause(_words(pick(rng, GO)) + rs, "navigate", {"intent": "navigate", "target": {"category": "room", "room": room}})


def go_place(rng: random.Random) -> Clause:
    segs, t = _np(rng)
    if rng.random() < 0.35:
        rs, room = _room(rng)
        segs = segs + [(pick(rng, ["in", "in", "inside", "of"]), None)] + rs
        t = dict(t, room=room)
    return Clause(_words(pick(rng, GO)) + segs, "navigate", {"intent": "navigate", "target": t})


def find_thing(rng: random.Random) -> Clause:
    segs, t = _np(rng, indefinite=rng.random() < 0.5)
    r = rng.random()
    if r < 0.35:
        rs, room = _room(rng)
        segs = segs + [(pick(rng, ["in", "in", "inside"]), None)] + rs
        t = dict(t, room=room)
    elif r < 0.6:
        rel_word, rel = pick(rng, [("on", "on"), ("on top of", "on"), ("next to", "next_to"), ("near", "near"),
                                   ("under", "under"), ("beside", "next_to"), ("behind", "behind")])
        a_segs, a = G.simple_np(rng, "ANC", structure=False)
        segs = segs + [(rel_word, "REL")] + a_segs
        t = dict(t, relation={"type": rel, "anchor": a})
    return Clause(_words(pick(rng, FIND)) + segs, "find", {"intent": "find", "target": t})


def find_person(rng: random.Random) -> Clause:
    who = pick(rng, PEOPLE)
    segs: list[Seg] = [(pick(rng, ["the", "a", "the", "a"]), None), (who, "TGT")]
    t: dict = {"category": who}
    r = rng.random()
    if r < 0.6:
        pose, rel = pick(rng, POSES)
        a_segs, a = G.simple_np(rng, "ANC", structure=rng.random() < 0.2)
        segs += [(pose, "REL")] + a_segs
        t["relation"] = {"type": rel, "anchor": a}
    if r > 0.4 and rng.random() < 0.7:
        rs, room = _room(rng)
        segs += [(pick(rng, ["in", "in", "inside"]), None)] + rs
        t["room"] = room
    verb = pick(rng, FIND_PERSON)
    intent = "find" if verb in FIND else "navigate"
    return Clause(_words(verb) + segs, intent, {"intent": intent, "target": t})


def _step(rng: random.Random) -> Clause:
    return rng.choices([go_room, go_place, find_thing, find_person], [0.35, 0.3, 0.25, 0.1])[0](rng)


def compound(rng: random.Random) -> Clause:
    """'Go to the kitchen, then find the kettle and navigate to the sink' (2-3 steps)."""
    n = rng.choices([2, 3], [0.75, 0.25])[0]
    steps = [rng.choices([go_room, go_place], [0.55, 0.45])[0](rng)] + [_step(rng) for _ in range(n - 1)]
    segs: list[Seg] = []
    for i, s in enumerate(steps):
        if i:
            segs.append((pick(rng, JOIN).strip(" ") or ",", "SEP"))
        segs += s.segs
    return Clause(segs, "sequence", {"intent": "sequence", "steps": [s.directive for s in steps]})


def tell(rng: random.Random) -> Clause:
    """'Tell me how many cups there are on the table', 'tell me the colour of the sofa', ..."""
    lead = _words(pick(rng, TELL))
    r = rng.random()
    if r < 0.3:  # count
        name = G.object_name(rng) if rng.random() < 0.8 else pick(rng, PEOPLE)
        tp: list[Seg] = [(V.plural(name), "TGT")]
        t: dict = {"category": G.category_of(name, True)}
        if rng.random() < 0.5:
            rs, room = _room(rng)
            where: list[Seg] = [(pick(rng, ["in", "in", "inside"]), None)] + rs
            t["room"] = room
        else:
            rel_word, rel = pick(rng, [("on", "on"), ("on top of", "on"), ("in", "in"), ("under", "under"),
                                       ("next to", "next_to"), ("near", "near")])
            a_segs, a = G.simple_np(rng, "ANC", structure=False)
            where = [(rel_word, "REL")] + a_segs
            t["relation"] = {"type": rel, "anchor": a}
        f = pick(rng, ["how many {TP} there are {W}", "how many {TP} are {W}", "the number of {TP} {W}",
                       "how many {TP} you see {W}", "how many {TP} are there {W}"])
        return Clause(lead + G.frame(f, {"TP": tp, "W": where}), "count", {"intent": "locate", "question": "count", "target": t})
    if r < 0.5:  # placement
        rel_word, rel = pick(rng, [("on", "on"), ("on top of", "on"), ("in", "in"), ("inside", "in"),
                                   ("under", "under"), ("next to", "next_to"), ("beside", "next_to"), ("behind", "behind")])
        a_segs, a = G.simple_np(rng, "ANC", structure=rng.random() < 0.15)
        f = pick(rng, ["what is {W}", "which objects are {W}", "what objects are {W}", "what you see {W}",
                       "what there is {W}", "which things are {W}", "what's {W}", "what can be found {W}"])
        return Clause(lead + G.frame(f, {"W": [(rel_word, "REL")] + a_segs}), "placement",
                      {"intent": "locate", "question": "placement",
                       "target": {"category": None, "relation": {"type": rel, "anchor": a}}})
    segs, t = _np(rng)
    if r < 0.65:  # property
        prop, f = pick(rng, [("colour", "the {P} of {T}"), ("colour", "what {P} {T} is"), ("material", "what {T} is {P}"),
                             ("size", "{P} {T} is"), ("colour", "which {P} {T} has")])
        word = {"colour": pick(rng, ["colour", "color"]), "material": pick(rng, ["made of", "made from"]),
                "size": pick(rng, ["how big", "how large", "how tall"])}[prop]
        return Clause(lead + G.frame(f, {"P": [(word, "PROP")], "T": segs}), "property",
                      {"intent": "locate", "question": "property", "property": prop, "target": t})
    if r < 0.8:  # where
        f = pick(rng, ["where {T} is", "where i can find {T}", "where you saw {T}", "the location of {T}"])
        return Clause(lead + G.frame(f, {"T": segs}), "where", {"intent": "locate", "question": "where", "target": t})
    if r < 0.9:  # exists
        ti, ti_d = _np(rng, indefinite=True)
        rs, room = _room(rng)
        f = pick(rng, ["if there is {T} in {R}", "whether there is {T} in {R}", "if you can see {T} in {R}"])
        return Clause(lead + G.frame(f, {"T": ti, "R": rs}), "exists",
                      {"intent": "locate", "question": "exists", "target": dict(ti_d, room=room)})
    kind = pick(rng, ["describe", "state", "capabilities"])
    f = {"describe": ["what you see", "what is around you", "what objects you see", "what is in front of you"],
         "state": ["where you are", "what you are doing", "your status", "what your current task is"],
         "capabilities": ["what you can do", "your capabilities", "what you are able to do", "your skills"]}[kind]
    d = {"intent": "chat", "topic": "capabilities"} if kind == "capabilities" else {"intent": kind}
    return Clause(lead + _words(pick(rng, f)), kind, d)


def unsupported(rng: random.Random) -> Clause:
    while True:  # only frames whose action words the decoder reads as the labelled kind
        f, kind = pick(rng, UNSUPPORTED)
        act = next((k for k in sorted(V.UNSUPPORTED, key=len, reverse=True) if f.startswith(k + " ")), "")
        if act and V.UNSUPPORTED[act] == kind:
            break
    t_segs, _ = _np(rng)
    l_segs, _ = _np(rng, "ANC")
    l2_segs, _ = _np(rng, "ANC2")
    rs, _ = _room(rng)
    fill = {"T": [(w, None) for w, _ in t_segs], "L": [(w, None) for w, _ in l_segs],
            "L2": [(w, None) for w, _ in l2_segs], "R": [(w, None) for w, _ in rs], "P": [(pick(rng, PEOPLE), None)]}
    return Clause(_mark_act(G.frame(f, fill), act), "unsupported", {"intent": "unknown", "unsupported": kind})


def _mark_act(segs: list[Seg], act: str) -> list[Seg]:
    """The action words carry the ACT slot (the decoder reads the kind from them)."""
    first, rest = segs[0][0], segs[1:]
    if first.startswith(act):
        tail = first[len(act):].strip()
        return [(act, "ACT")] + ([(tail, None)] if tail else []) + rest
    return segs


def command(rng: random.Random) -> Clause:
    """One GPSR-style command: a compound, a single step, a 'tell me' report or an unsupported task."""
    c = rng.choices([compound, _step, tell, unsupported], [0.4, 0.2, 0.3, 0.1])[0](rng)
    pre, post = pick(rng, PRE), pick(rng, POST)
    return Clause(_words(pre) + c.segs + _words(post), c.intent, c.directive)
