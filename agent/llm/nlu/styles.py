"""Training grammar for the structures people use around a request (task D, issue L): corrections by
"not the red one, the blue one", a statement that names the thing and then "go to it", a question
before the request, object-first fragments, room lists, "before going to X, ...", hedged and rambling
lead-ins, yes/no property questions and "what's in the box".

General frames filled from vocab.py, written from how people talk, not from any test set.
"""
from __future__ import annotations

import random

from agent.llm.nlu import frames as F
from agent.llm.nlu import grammar as G
from agent.llm.nlu import talk_frames as TF
from agent.llm.nlu import vocab as V
from agent.llm.nlu.grammar import Clause, Seg, frame, pick

_GO = ["go to", "head to", "go over to", "drive to", "move to", "get over to", "make your way to", "go near"]
_IT = ["go to it", "go there", "go over there", "head over to it", "drive to it", "go to that", "go over to it",
       "that's where i want you", "go and stand by it", "can you go to it", "please go there", "go to that one"]
_FIND_IT = ["find it", "go find it", "can you find it", "look for it", "could you look for it", "find it for me",
            "can you find it for me", "go and look for it", "see if you can find it", "track it down"]
_FIND_THEM = ["find them", "go find them", "can you find them", "look for them", "find them for me"]
_THINK = ["i think it's", "it should be", "it's probably", "i believe it's", "maybe it's", "last i saw it was",
          "i left it", "it might be", "pretty sure it's"]
_ONE = ["one", "one please", "one instead", "one i mean"]
_NOT = ["not the {A1} one, the {A2} {ONE}", "no, not the {A1} one, the {A2} {ONE}", "not the {A1}, the {A2} {ONE}",
        "the {A2} {ONE}, not the {A1} one", "i mean the {A2} {ONE}, not the {A1}"]
_LEAD_IN = ["so i was wondering if you could maybe", "okay so what i need you to do is", "right, so, um,",
            "if it's not too much trouble, could you", "when you have a moment, could you possibly",
            "i know you're busy but could you", "so basically i need you to", "here's the thing,",
            "what i'd like is for you to", "sorry to bother you, but could you", "i guess you could",
            "i suppose you might", "maybe you could", "sort of", "kind of", "you know what, just",
            "honestly, just", "if you don't mind, could you", "so yeah,", "alright then,", "er, right,",
            "could you possibly", "i'd be grateful if you would", "is there any way you could",
            "it would be lovely if you could", "do you reckon you could", "would you be able to"]
_HEDGE_TAIL = ["i think", "i guess", "if that's ok", "if that's alright", "or something", "when you get a chance",
               "no rush", "if you can manage it", "for a bit", "for a sec", "would you", "yeah?", "sort of",
               "if it's no trouble", "thanks so much", "cheers"]
_PRE_TALK = ["i'm back", "it's cold in here", "okay the meeting is over", "right", "ok listen", "hello again",
             "thanks for that", "good job earlier", "i'm going out soon", "the guests are coming",
             "it's a bit dark in here", "i've had a long day", "oh by the way", "one more thing", "anyway",
             "ok next task", "great", "sorry about that", "let's see", "hmm okay"]
_BEFORE = ["before going to {T}", "before you go to {T}", "before heading to {T}", "before you head over to {T}",
           "before driving to {T}", "before you get to {T}"]



def _placed(rng: random.Random, t: dict, p_room: float) -> tuple[list[Seg], dict]:
    """Where a thing is: a room (chance p_room) or a relation to an anchor, as words and the target they give."""
    segs, rel = G.relation_segs(rng, allow_between=False)
    if rng.random() < p_room:
        segs, room = G.room_segs(rng)
        return segs, {**t, "room": room}
    return segs, {**t, "relation": rel}


def correction(rng: random.Random) -> Clause:
    """'go to the chair, not the red one, the blue one': only the kept attribute counts."""
    name = G.object_name(rng)
    pool = pick(rng, [V.COLOURS, V.COLOURS, V.SIZES, V.MATERIALS])
    a1, a2 = rng.sample(pool, 2)
    intent = "find" if rng.random() < 0.25 else "navigate"
    verb = pick(rng, [x for x in (F.FIND[:12] if intent == "find" else F.NAV[:40]) if "{" not in x.replace("{T}", "")])
    fix = frame(pick(rng, _NOT), {"A1": [(a1, None)], "A2": [(a2, "ATTR")], "ONE": [(pick(rng, _ONE), None)]})
    r = rng.random()
    if r < 0.45:  # "go to the chair, not the red one, the blue one"
        segs = frame(verb.replace("{T}", "the {N}"), {"N": [(name, "TGT")]}) + [(",", None)] + fix
    elif r < 0.75:  # "not the big box, the small one, go to that"
        segs = [("not the", None), (a1, None), (name, "TGT"), (",", None), ("the", None), (a2, "ATTR"),
                (pick(rng, _ONE), None), (",", None), (pick(rng, _FIND_IT if intent == "find" else _IT), None)]
    else:  # "go to the red chair - no sorry, the blue chair" / "..., no sorry, the blue one"
        fixw = pick(rng, ["no sorry,", "sorry, no,", "no no,", "no wait,", "oops,", "- no -", "i mean", "actually"])
        one = rng.random() < 0.4  # "the blue one": the name said before is the target's
        wrong = frame(verb.replace("{T}", "the {A} {N}"), {"A": [(a1, None)], "N": [(name, "TGT" if one else None)]})
        segs = wrong + [(fixw, None), ("the", None), (a2, "ATTR"), ("one", None) if one else (name, "TGT")]
    return Clause(segs, intent, {"intent": intent, "target": {"category": name, "attributes": [a2]}})


def context_request(rng: random.Random) -> Clause:
    """A statement or question names the thing, then the request points back at it ('there's a box by the
    door, go to it', 'where'd my keys go? can you find them', 'find the stapler, I think it's on the desk')."""
    r = rng.random()
    if r < 0.3:
        segs, t = G.target_np(rng, indefinite=True, rich=0.0, room=False)
        loc_segs, t = _placed(rng, t, p_room=0.35)
        lead = pick(rng, ["there's", "there is", "i can see", "you'll see", "i saw", "there should be", "see"])
        tail = pick(rng, _IT + ["go to it please"])
        sep = pick(rng, [",", ".", " -", ", so", ", can you", ", please"])
        return Clause([(lead, None)] + segs + loc_segs + [(sep, None), (tail, None)], "navigate",
                      {"intent": "navigate", "target": t})
    if r < 0.55:  # "the lamp by the bed, go there" / "see the tall plant? go to it"
        segs, t = G.target_np(rng, rich=0.6, room=True)
        lead = pick(rng, ["", "", "see", "you see", "look at", "you know"])
        sep = pick(rng, [",", "?", ".", " -", "... "])
        return Clause(([(lead, None)] if lead else []) + segs + [(sep, None), (pick(rng, _IT), None)], "navigate",
                      {"intent": "navigate", "target": t})
    plural = rng.random() < 0.3
    segs, t = G.target_np(rng, plural=plural, rich=0.2 if r < 0.75 else 0.0, room=False)
    it = pick(rng, _FIND_THEM if plural else _FIND_IT)
    if r < 0.75:  # a question or a loss first
        q = pick(rng, ["where'd {T} go?", "where is {T}?", "where did {T} go", "have you seen {T}?",
                       "i can't find {T},", "i've lost {T},", "{T} is missing,", "i need {T},", "{T}.", "{T},",
                       "{T}?", "uh oh, {T} is gone,", "where are {T}?" if plural else "where's {T}?"])
        return Clause(frame(q, {"T": segs}) + [(it, None)], "find", {"intent": "find", "target": t})
    hint_segs, t = _placed(rng, t, p_room=0.4)
    verb = pick(rng, ["find", "look for", "search for", "can you find", "go find", "try to find", "locate"])
    return Clause([(verb, None)] + segs + [(pick(rng, [",", ".", " -", ""]), None), (pick(rng, _THINK), None)]
                  + hint_segs, "find", {"intent": "find", "target": t})


def wrapped(rng: random.Random) -> Clause:
    """A request inside a rambling lead-in, hedges, or after some talk; clauses fronted ('in the kitchen, go
    to the sink')."""
    c = rng.choice([G.navigate, G.navigate, G.find, G.rotate, G.forward, G.backward])(rng)
    r = rng.random()
    if r < 0.15:
        segs, t = G.target_np(rng, rich=0.2, room=False)
        rs, room = G.room_segs(rng)
        segs = rs + [(",", None), (pick(rng, _GO), None)] + segs
        return Clause(segs, "navigate", {"intent": "navigate", "target": {**t, "room": room}})
    segs = list(c.segs)
    if r < 0.55:
        segs = [(pick(rng, _LEAD_IN), None)] + segs
    elif r < 0.8:
        segs = [(pick(rng, _PRE_TALK), None), (pick(rng, [",", ".", "!", " -"]), None)] + segs
    if rng.random() < 0.4:
        segs = segs + [(pick(rng, _HEDGE_TAIL), None)]
    return Clause(segs, c.intent, c.directive)


def room_list(rng: random.Random) -> Clause:
    """'visit lab 1, lab 2 and lab 3', 'the kitchen, then the hall': rooms with the verb said once."""
    n = rng.choice([2, 2, 3, 3, 4])
    segs: list[Seg] = [(pick(rng, ["visit", "go to", "check", "go through", "drive to", "head to", "patrol"]), None)]
    steps = []
    for i in range(n):
        if i:
            segs.append((pick(rng, [",", "and", ", then", ", and", "then", "and then"]) if i < n - 1 else
                         pick(rng, ["and", "and then", ", then", "and finally", ", and"]), "SEP"))
        rs, room = G.room_segs(rng, lead=False)
        if rng.random() < 0.5 and not rs[0][0].startswith("room"):
            segs.append(("the", None))
        segs += rs
        steps.append({"intent": "navigate", "target": {"category": "room", "room": room}})
    return Clause(segs, "sequence", {"intent": "sequence", "steps": steps})


def before_lead(rng: random.Random) -> Clause:
    """'before going to the garage, go to the kitchen': the named place comes second."""
    segs, t = G.target_np(rng, rich=0.3)
    if rng.random() < 0.4:
        rs, room = G.room_segs(rng, lead=False)
        segs, t = [("the", None)] + rs, {"category": "room", "room": room}
    first = frame(pick(rng, _BEFORE).replace("before ", ""), {"T": segs})
    c = rng.choice([G.navigate, G.navigate, G.find, G.rotate])(rng)
    out = [("before", None)] + first + [(pick(rng, [",", ",", "", "-"]) or ",", "SEP")] + c.segs
    return Clause(out, "sequence", {"intent": "sequence", "steps": [c.directive, {"intent": "navigate", "target": t}]})


def yes_no_property(rng: random.Random) -> Clause:
    """'is the table wood or metal', 'is the fridge big', 'is the sofa red or blue': a property question."""
    segs, t = G.target_np(rng, rich=0.2, room=rng.random() < 0.3)
    prop, pool = pick(rng, [("colour", V.COLOURS), ("material", V.MATERIALS), ("size", V.SIZES)])
    a, b = rng.sample(pool, 2)
    r = rng.random()
    lead = pick(rng, ["is", "is", "would you say", "do you know if", "can you tell me if"])
    if lead != "is":
        tail = [("is", None), (a, None)] + ([("or", None), (b, None)] if r < 0.6 else [])
        out = [(lead, None)] + segs + tail
    else:
        out = [("is", None)] + segs + [(a, None)] + ([("or", None), (b, None)] if r < 0.6 else [])
    return Clause(out, "property", {"intent": "locate", "question": "property", "property": prop, "target": t})


def inside(rng: random.Random) -> Clause:
    """'what's in the box', 'anything inside the drawer?': a placement question about an object's inside."""
    a_segs, a = G.simple_np(rng, "ANC", structure=False)
    f = pick(rng, ["what's {REL}", "what is {REL}", "what's been put {REL}", "anything {REL}", "what have we got {REL}",
                   "is there anything {REL}", "what do you see {REL}", "tell me what's {REL}", "whats {REL}"])
    rel = pick(rng, ["in", "in", "inside", "inside of"])
    return Clause(frame(f, {"REL": [(rel, "REL")] + a_segs}), "placement",
                  {"intent": "locate", "question": "placement", "target": {"category": None,
                                                                          "relation": {"type": "in", "anchor": a}}})


def between_pair(rng: random.Random) -> Clause:
    """'position yourself between the two sofas': the one anchor name stands for both."""
    name = G.object_name(rng)
    f = pick(rng, F.SPOT_NAV)
    det = pick(rng, ["the two", "both", "the", "those two", "the 2"])
    segs = [(pick(rng, ["between", "in between"]), "REL"), (det, None), (V.plural(name), "ANC")]
    a = {"category": G.category_of(name, True)}
    return Clause(frame(f, {"REL": segs}), "navigate",
                  {"intent": "navigate", "target": {"category": None, "relation": {"type": "between", "anchors": [a, a]}}})


_CONTAINERS = ["box", "bottle", "bag", "jar", "packet", "can", "bowl", "basket", "tin", "pile", "stack", "crate",
               "carton", "pack", "tub", "bin", "tray", "rack", "holder", "case"]
_CONTENTS = ["tissues", "water", "milk", "juice", "wine", "cereal", "pens", "books", "toys", "tools", "shoes", "paper",
             "biscuits", "sweets", "cookies", "apples", "crisps", "batteries", "screws", "cables", "towels", "eggs",
             "papers", "magazines", "plates", "cups", "tea", "coffee", "sugar", "flour", "socks", "letters", "files"]


def of_compound(rng: random.Random) -> Clause:
    """'find the box of tissues' = a tissue box, 'the bin for the paper' = a paper bin (the labels' rule)."""
    from agent.llm.nlu.decode import name_of
    said = f"{pick(rng, _CONTAINERS)} {pick(rng, ['of', 'of', 'for'])} {pick(rng, _CONTENTS)}"
    t = {"category": name_of(said)}
    intent = pick(rng, ["navigate", "find", "find", "where"])
    pool = F.NAV[:30] if intent == "navigate" else F.FIND[:30] if intent == "find" else F.WHERE[:20]
    f = pick(rng, [x for x in pool if "{" not in x.replace("{T}", "")])
    segs = frame(f, {"T": [(pick(rng, ["the", "the", "a", "my", "that"]), None), (said, "TGT")]})
    d = {"intent": "locate", "question": "where", "target": t} if intent == "where" else {"intent": intent, "target": t}
    return Clause(segs, intent, d)


def room_then_find(rng: random.Random) -> Clause:
    """'go to the bedroom and see if you can find my slippers': two steps, not a search of the room."""
    rs, room = G.room_segs(rng, lead=False)
    go = frame(pick(rng, F.ROOM_NAV[:20]), {"R": ([("the", None)] if not rs[0][0].startswith("room") else []) + rs})
    segs, t = G.target_np(rng, rich=0.2, room=False)
    look = frame(pick(rng, ["see if you can find {T}", "look for {T}", "find {T}", "have a look for {T}", "search for {T}",
                            "try to find {T}", "look around for {T}", "check if {T} is there", "find me {T}"]), {"T": segs})
    sep = [(pick(rng, ["and", "and then", ", then", "then", "and once there", ", and"]), "SEP")]
    return Clause(go + sep + look, "sequence",
                  {"intent": "sequence", "steps": [{"intent": "navigate", "target": {"category": "room", "room": room}},
                                                   {"intent": "find", "target": t}]})


def command(rng: random.Random) -> Clause:
    """One of this module's structures."""
    gens = [(correction, 0.14), (context_request, 0.22), (wrapped, 0.24), (room_list, 0.08), (before_lead, 0.07),
            (yes_no_property, 0.1), (inside, 0.09), (between_pair, 0.06), (of_compound, 0.05), (room_then_find, 0.07)]
    return rng.choices([g for g, _ in gens], [w for _, w in gens])[0](rng)


# ---- task L6 (2026-12-22): goal frames, "{N}-wards", telegraphic turns, remarks around a request
def _go_target(rng: random.Random) -> tuple[list[Seg], dict]:
    """A place to go: a thing (mostly) or a room, as words and the target they give."""
    if rng.random() < 0.2:
        rs, room = G.room_segs(rng, lead=False)
        det = [("the", None)] if rng.random() < 0.6 and not rs[0][0].startswith("room") else []
        return det + rs, {"category": "room", "room": room}
    return G.target_np(rng, rich=0.4, structure=rng.random() < 0.15)


def goal_frame(rng: random.Random) -> Clause:
    """'set the desk as your goal', 'your destination is the printer', 'target: the green sofa': the place is
    named as the goal instead of after a verb of motion."""
    segs, t = _go_target(rng)
    f = pick(rng, F.GOAL_FRAMES)
    fill = {"T": segs, "P": [(pick(rng, F.GOAL_POSS), None)], "G": [(pick(rng, F.GOAL_NOUNS), None)]}
    return Clause(frame(f, fill), "navigate", {"intent": "navigate", "target": t})


def wards(rng: random.Random) -> Clause:
    """'head fridge-wards', 'go the kitchen way': a bare name in a direction word."""
    if rng.random() < 0.25:
        said, room = G.room_name(rng)
        name, t, slot = said, {"category": "room", "room": room}, "ROOM"
    else:
        name = G.object_name(rng, structure=rng.random() < 0.2)
        t, slot = {"category": name}, "TGT"
    f = pick(rng, F.WARD_FRAMES)
    head, _, tail = f.partition("{N}")
    segs: list[Seg] = ([(head.strip(), None)] if head.strip() else []) + [(name, slot)]
    if tail.strip():
        segs.append((tail.strip(), None))
    return Clause(segs, "navigate", {"intent": "navigate", "target": t})


def telegraphic(rng: random.Random) -> Clause:
    """'lamp. go now.', 'go. fridge.', 'bin. the black one.': the place in a fragment of its own."""
    if rng.random() < 0.25:  # the name, then its attribute in a second fragment
        name = G.object_name(rng)
        a = pick(rng, pick(rng, [V.COLOURS, V.COLOURS, V.SIZES, V.MATERIALS]))
        said = pick(rng, ["{N}. the {A} one.", "{N}, the {A} one", "{N} - the {A} one", "the {N}. the {A} one.",
                          "{N}. {A} one.", "the {N}, the {A} one please", "{N}! the {A} one!"])
        segs = frame(said, {"N": [(name, "TGT")], "A": [(a, "ATTR")]})
        return Clause(segs, "navigate", {"intent": "navigate", "target": {"category": name, "attributes": [a]}})
    segs, t = _go_target(rng)
    return Clause(frame(pick(rng, F.TELEGRAPHIC), {"T": segs}), "navigate", {"intent": "navigate", "target": t})


def _aside(rng: random.Random, pool: list[str]) -> str:
    return pick(rng, pool).replace("{X}", G.object_name(rng))


def asided(rng: random.Random) -> Clause:
    """A request with a remark before or after it, in the same sentence or another ('my back hurts today. the
    recliner, please', 'go to the kettle, I fancy a cup of tea'): the remark's words carry no slot, even the
    names in it; the request alone gives the directive."""
    from agent.llm.nlu import queries as Q
    from agent.llm.nlu import sequences
    gens = [(G.navigate, 0.34), (telegraphic, 0.08), (goal_frame, 0.04), (G.find, 0.12), (G.rotate, 0.06),
            (G.forward, 0.05), (G.backward, 0.05), (G.stop, 0.04), (Q.where, 0.06), (Q.count, 0.02),
            (Q.exists, 0.02), (G.describe, 0.02), (G.unsupported, 0.03), (sequences.sequence, 0.07)]
    c = rng.choices([g for g, _ in gens], [w for _, w in gens])[0](rng)
    segs = list(c.segs)
    r = rng.random()
    if r < 0.5 or c.intent == "stop":
        sep = pick(rng, TF.ASIDE_SEPS)
        segs = [(_aside(rng, TF.ASIDE_BEFORE), None), (sep.strip() or ",", None)] + segs
    elif r < 0.85:
        aside = _aside(rng, TF.ASIDE_AFTER)
        sep = pick(rng, TF.ASIDE_SEPS_AFTER)
        if aside.startswith(("because", "so ")) and sep.strip() in ("because", ", because", "as", ", since", "cos"):
            sep = ", "
        segs = segs + [(sep.strip() or ",", None), (aside, None)]
    else:  # both sides
        segs = [(_aside(rng, TF.ASIDE_BEFORE), None), (pick(rng, [".", ",", "!", "-"]), None)] + segs + \
               [(pick(rng, [",", ".", "-"]), None), (_aside(rng, TF.ASIDE_AFTER), None)]
    if rng.random() < 0.3:
        segs.append((pick(rng, [".", "!", "?", "..."]), None))
    return Clause(segs, c.intent, c.directive, dressed=True)
