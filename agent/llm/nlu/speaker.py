"""A second, independently written corpus source: a compositional speaker model.

The first source (grammar.py, frames.py, styles.py, ...) fills hand-written frames. This one composes an
utterance from what a speaker wants (a goal, a search, a turn, a question, an errand of several goals) and
how the speaker says it: a speech act (order, wish, suggestion, permission question, report of a need),
politeness, hedges, discourse markers, an addressee, clause order (the place first, the request after),
ellipsis (no verb, no article) and a tail that is not part of the request. Its word lists are its own.

Labels are the decoder's reading of the gold slots (decode.name_of, relation_type, room_of, amount_value),
so the two sources and the decoder can never disagree on what a correctly tagged phrase means.
"""
from __future__ import annotations

import random

from agent.llm.nlu.amounts import amount_value
from agent.llm.nlu.decode import is_room_name, name_of, relation_type, room_of, spelled
from agent.llm.nlu.grammar import Clause, Seg, pick

# ------------------------------------------------------------------ its own vocabulary
_THINGS = """
armchair beanbag bench bin birdcage blender blind bookcase bowl box bucket cabinet candle carpet chair
chest clock coat rack computer cooker couch crate cupboard curtain cushion desk dishwasher door drawer
dresser easel fan filing cabinet fireplace footstool freezer fridge globe guitar hamper heater ironing board
kettle keyboard ladder lamp laptop locker microwave mirror monitor mop mug nightstand ottoman oven painting
photocopier piano pillow plant printer projector radiator recliner router rug safe scanner screen shelf
shoe rack sideboard sink sofa speaker stool stove suitcase table telephone television toaster towel rail
trash can tv umbrella stand vase wardrobe washing machine water cooler whiteboard window workbench
coffee machine dining table side table coffee table office chair bar stool floor lamp desk lamp bookshelf
bedside table kitchen counter shower toilet bathtub wash basin laundry basket recycling bin fish tank
vending machine fire extinguisher notice board first aid kit charging dock flower pot picture frame
""".split("\n")


def _names(block: list[str]) -> list[str]:
    """Names of a word block: two-word names first (greedy), the rest one word each."""
    twos = {"coat rack", "filing cabinet", "ironing board", "shoe rack", "towel rail", "trash can", "umbrella stand",
            "washing machine", "water cooler", "coffee machine", "dining table", "side table", "coffee table",
            "office chair", "bar stool", "floor lamp", "desk lamp", "bedside table", "kitchen counter",
            "wash basin", "laundry basket", "recycling bin", "fish tank", "vending machine", "fire extinguisher",
            "notice board", "first aid kit", "charging dock", "flower pot", "picture frame"}
    out: list[str] = []
    for line in block:
        ws = line.split()
        i = 0
        while i < len(ws):
            three, two = " ".join(ws[i:i + 3]), " ".join(ws[i:i + 2])
            if three in twos:
                out.append(three)
                i += 3
            elif two in twos:
                out.append(two)
                i += 2
            else:
                out.append(ws[i])
                i += 1
    return sorted(set(out))


THINGS = _names(_THINGS)
_ANCHORS = ["table", "desk", "sofa", "couch", "bed", "door", "window", "shelf", "cabinet", "counter", "fridge",
            "wall", "fireplace", "tv", "plant", "bookcase", "wardrobe", "radiator", "sink", "armchair", "piano",
            "staircase", "printer", "whiteboard", "dresser", "rug", "locker", "bench"]
_COLOURS = [c for c in ["red", "blue", "green", "yellow", "black", "white", "grey", "gray", "brown", "orange",
                        "pink", "purple", "teal", "navy", "beige", "cream", "olive", "maroon", "silver", "golden"]
            if spelled(c) == c]
_FEEL = [m for m in ["wooden", "metal", "plastic", "glass", "leather", "wicker", "marble", "velvet", "steel",
                     "big", "small", "large", "little", "tall", "short", "old", "new", "round", "square"]
         if spelled(m) == m]
_ROOMS = [r for r in ["kitchen", "pantry", "den", "study", "nursery", "utility room", "boot room", "games room",
                      "guest bedroom", "staff room", "break room", "copy room", "server room", "hallway", "landing",
                      "attic", "garage", "lounge", "workshop", "reception", "canteen", "kitchenette", "playroom",
                      "library", "music room", "gym", "bathroom", "living room", "dining room", "office",
                      "bedroom", "conference room", "meeting room", "storeroom", "lab"] if is_room_name(room_of(r))]
_REL_PHRASES = ["next to", "right next to", "beside", "on", "on top of", "under", "underneath", "beneath",
                "behind", "in front of", "to the left of", "to the right of", "near", "close to", "by"]
_GO = ["go to", "head to", "head over to", "make your way to", "get yourself to", "pop over to", "nip over to",
       "scoot over to", "roll over to", "wander over to", "travel to", "proceed to", "navigate to", "approach",
       "swing by", "come over to", "drive up to", "move over to", "get over to", "go and stand by", "go stand at",
       "go wait by", "position yourself at", "park yourself by", "run over to", "zip over to", "trundle over to"]
_SEEK = ["find", "look for", "search for", "hunt for", "track down", "locate", "go find", "go look for",
         "see if you can find", "try to find", "scout around for", "have a look for", "seek out", "spot"]
_VOC = ["robot", "little guy", "buddy", "my friend", "helper", "pal", "you there", "machine", "robo", "mate"]
_MARK = ["so", "right", "okay then", "alright", "now", "well", "anyway", "oh and", "also", "listen", "look",
         "okay so", "right then", "um", "erm", "ah"]
_HEDGE = ["maybe", "perhaps", "just", "sort of", "kind of", "probably", "possibly"]
_POLITE_END = ["please", "thanks a lot", "if that's okay", "cheers", "thank you kindly", "would you", "ta",
               "if you don't mind", "when you get a sec", "no hurry", "much appreciated", "thanks"]
_TAIL = ["i need to check something there", "i left my glasses there", "so i can see you", "the guests are coming",
         "it's for the inspection", "i want to show you something", "it's important", "we're running late",
         "that's all for now", "and wait for me", "i'll be right there", "it's urgent"]


def _np_segs(rng: random.Random, role: str, name: str, attrs: list[str], det: str) -> tuple[list[Seg], dict]:
    slot_a = {"TGT": "ATTR", "ANC": "AATTR"}[role]
    segs: list[Seg] = [(det, None)] if det else []
    segs += [(a, slot_a) for a in attrs] + [(name, role)]
    d: dict = {"category": name_of(name)}
    if attrs:
        d["attributes"] = [" ".join(spelled(w) for w in a.split()) for a in attrs]
    return segs, d


def _attrs(rng: random.Random, p: float) -> list[str]:
    if rng.random() > p:
        return []
    out = [pick(rng, _COLOURS if rng.random() < 0.6 else _FEEL)]
    if rng.random() < 0.15:
        a = pick(rng, _FEEL)
        if a not in out:
            out.insert(0, a)
    return out


def _det(rng: random.Random) -> str:
    return rng.choices(["the", "", "that", "my", "our", "this"], [0.7, 0.1, 0.06, 0.06, 0.04, 0.04])[0]


def room(rng: random.Random) -> str:
    """A room as said: 'pantry', 'office F', 'lab 3', 'meeting room two', 'room 204'."""
    r = rng.random()
    if r < 0.6:
        return pick(rng, _ROOMS)
    if r < 0.8:
        return f"{pick(rng, ['office', 'lab', 'meeting room', 'classroom', 'ward', 'studio'])} {pick(rng, 'abcdefgh')}"
    if r < 0.93:
        return f"{pick(rng, ['office', 'lab', 'bedroom', 'meeting room', 'bathroom'])} " \
               f"{pick(rng, ['1', '2', '3', '4', 'two', 'three', '12'])}"
    return f"room {rng.randint(100, 420)}"


def thing(rng: random.Random, relate: float = 0.3, room_p: float = 0.15) -> tuple[list[Seg], dict]:
    """A thing, maybe placed by an (attributed) anchor or in a room: 'the pink box on the purple desk'; its
    attribute maybe said after it ('the mug, the blue one', 'the lamp that's green')."""
    name = pick(rng, THINGS)
    if rng.random() < 0.08:
        a = pick(rng, _COLOURS)
        segs, d = _np_segs(rng, "TGT", name, [], _det(rng) or "the")
        after = pick(rng, [[(", the", None), (a, "ATTR"), ("one", None)], [("that's", None), (a, "ATTR")],
                           [("which is", None), (a, "ATTR")], [(",", None), ("the", None), (a, "ATTR"), ("one", None)]])
        segs += after
        d["attributes"] = [a]
    else:
        segs, d = _np_segs(rng, "TGT", name, _attrs(rng, 0.4), _det(rng))
    r = rng.random()
    if r < relate:
        ph = pick(rng, _REL_PHRASES)
        a_name = pick(rng, [a for a in _ANCHORS if a != d["category"]])
        a_segs, a = _np_segs(rng, "ANC", a_name, _attrs(rng, 0.45), pick(rng, ["the", "the", "that", "your"]))
        lead = pick(rng, ["", "", "", "that's", "sitting", "which is", "just"])
        segs += ([(lead, None)] if lead else []) + [(ph, "REL")] + a_segs
        d["relation"] = {"type": relation_type(ph), "anchor": a}
    elif r < relate + room_p:
        rm = room(rng)
        segs += [(pick(rng, ["in the", "in the", "inside the", "over in the", "down in the"]), None), (rm, "ROOM")]
        d["room"] = room_of(rm)
    return segs, d


# ------------------------------------------------------------------ speech acts around a verb phrase
def _request(rng: random.Random, vp: list[Seg]) -> list[Seg]:
    """The verb phrase as an order, a wish, a suggestion or a permission question."""
    act = rng.choices(["order", "wish", "suggest", "permission", "need", "plan"], [0.34, 0.18, 0.12, 0.16, 0.1, 0.1])[0]
    pre = {"order": ["", "", "just", "now", "go on,", "quick,"],
           "wish": ["i'd like you to", "i want you to", "i'd love for you to", "i would like it if you'd",
                    "what i'd like is for you to", "i wish you'd"],
           "suggest": ["how about you", "why not", "you could", "you might want to", "it'd be good to",
                       "let's have you", "maybe try to"],
           "permission": ["could i ask you to", "can i get you to", "may i ask you to", "would you be willing to",
                          "any chance you could", "do you think you could", "would it be possible to",
                          "would you kindly"],
           "need": ["i need you to", "you need to", "you're going to", "you've got to", "your next job is to",
                    "i'm going to need you to"],
           "plan": ["the plan is to", "next up:", "your task:", "time to", "it's time for you to", "we need you to"]}[act]
    p = pick(rng, pre)
    segs = ([(p, None)] if p else []) + vp
    if rng.random() < 0.15:
        segs.insert(0 if not p else 1, (pick(rng, _HEDGE), None))
    return segs


def _dress(rng: random.Random, segs: list[Seg], question: bool = False) -> list[Seg]:
    """Discourse marker, addressee, politeness, a tail clause, an end mark: each maybe."""
    segs = list(segs)
    if rng.random() < 0.3:
        segs.insert(0, (pick(rng, _MARK) + pick(rng, [",", "", " ,"]), None))
    if rng.random() < 0.18:
        v = pick(rng, _VOC)
        if rng.random() < 0.5:
            segs.insert(0, (v + pick(rng, [",", "", " -"]), None))
        else:
            segs.append((pick(rng, [", ", " ", ""]) + v + pick(rng, ["", "!", "!!!", "?", "..."]), None))
    if not question and rng.random() < 0.25:
        segs.append((pick(rng, [",", "", ""]) + " " + pick(rng, _POLITE_END), None))
    if not question and rng.random() < 0.07:
        segs.append((pick(rng, [",", ".", " -", ";"]) + " " + pick(rng, _TAIL), None))
    if rng.random() < 0.35:
        segs.append((pick(rng, ["?", "??"] if question else [".", "!", "!!", "...", "!!!"]), None))
    return segs


def go(rng: random.Random) -> Clause:
    """A goal: a thing, a thing by an anchor, a room; said in any order, maybe with no verb."""
    if rng.random() < 0.2:
        rm = room(rng)
        t_segs: list[Seg] = [(pick(rng, ["the", "the", ""]) if not rm.startswith("room") else "", None), (rm, "ROOM")]
        t = {"category": "room", "room": room_of(rm)}
    else:
        t_segs, t = thing(rng)
    d = {"intent": "navigate", "target": t}
    shape = rng.random()
    if shape < 0.62:
        segs = _request(rng, [(pick(rng, _GO), None)] + t_segs)
    elif shape < 0.77:  # the place first, the request after ("the lamp by the door - go there")
        segs = t_segs + [(pick(rng, [",", " -", "...", ":"]) + " " +
                          pick(rng, ["go there", "that's where i want you", "head there", "go over there",
                                     "over there please", "get there", "that's your spot", "go to it"]), None)]
    else:  # ellipsis: no verb ("to the sofa please", "sofa, now")
        segs = [(pick(rng, ["to", "over to", "", "", "off to", "onwards to"]), None)] + t_segs
    return Clause(_dress(rng, segs), "navigate", d)


def seek(rng: random.Random) -> Clause:
    t_segs, t = thing(rng, relate=0.2, room_p=0.25)
    if rng.random() < 0.8:
        segs = _request(rng, [(pick(rng, _SEEK), None)] + t_segs)
    else:  # "the stapler: can you find it?"
        segs = t_segs + [(pick(rng, [",", ":", " -"]) + " " + pick(rng, ["can you find it", "find it please",
                                                                          "see if it's around", "look for it"]), None)]
    return Clause(_dress(rng, segs), "find", {"intent": "find", "target": t})


_TURN_AMTS = [("ninety", "degrees"), ("45", "degrees"), ("180", "degrees"), ("thirty", "degrees"), ("a quarter", "turn"),
              ("half a", "turn"), ("a full", "turn"), ("60", "°"), ("fifteen", "degrees")]
_STEP_AMTS = [("one", "metre"), ("two", "metres"), ("half a", "metre"), ("3", "m"), ("1.5", "meters"),
              ("fifty", "centimetres"), ("a couple of", "metres"), ("two", "feet"), ("four", "metres")]


def turn(rng: random.Random) -> Clause:
    side = pick(rng, ["left", "right"])
    segs: list[Seg] = [(pick(rng, ["turn", "rotate", "swivel", "twist", "spin", "pivot", "face", "turn yourself"]), None)]
    amount = None
    if rng.random() < 0.6:
        amt, unit = pick(rng, _TURN_AMTS)
        amount = amount_value(amt, unit, "rotate")[0]
        segs += [(pick(rng, ["", "about", "roughly"]), None), (amt, "AMT"), (unit, "UNIT"),
                 (pick(rng, ["to the", "to your", "towards the", ""]), None), (side, "DIR")]
    else:
        segs += [(pick(rng, ["to the", "to your", "", "towards the"]), None), (side, "DIR")]
    segs = [(s, k) for s, k in segs if s]
    m = {"kind": "rotate", "direction": side, "amount": amount, "unit": "deg"}
    return Clause(_dress(rng, _request(rng, segs)), "rotate", {"intent": "move", "motion": m})


def step(rng: random.Random) -> Clause:
    kind = "forward" if rng.random() < 0.6 else "backward"
    verb = pick(rng, ["move", "roll", "go", "drive", "inch", "shuffle", "step"])
    way = pick(rng, ["forward", "ahead", "forwards", "straight on"] if kind == "forward"
               else ["back", "backwards", "backward", "in reverse"])
    amount = None
    segs: list[Seg] = [(verb, None)]
    if rng.random() < 0.7:
        amt, unit = pick(rng, _STEP_AMTS)
        amount = amount_value(amt, unit, kind)[0]
        order = rng.random() < 0.5
        a: list[Seg] = [(amt, "AMT"), (unit, "UNIT")]
        segs += (a + [(way, None)]) if order else ([(way, None)] + a)
    else:
        segs.append((way, None))
    m = {"kind": kind, "direction": None, "amount": amount, "unit": "m"}
    return Clause(_dress(rng, _request(rng, segs)), kind, {"intent": "move", "motion": m})


def ask(rng: random.Random) -> Clause:
    """Questions about the world in a speaker's own words."""
    kind = rng.choices(["where", "count", "exists", "property"], [0.35, 0.25, 0.2, 0.2])[0]
    if kind == "count":
        name = pick(rng, THINGS)
        from agent.llm.nlu import vocab as V
        said = V.plural(name)
        segs: list[Seg] = [(pick(rng, ["how many", "any idea how many", "can you count how many", "do you know how many"]),
                            None), (said, "TGT")]
        t: dict = {"category": name_of(said)}
        if rng.random() < 0.5:
            rm = room(rng)
            segs += [(pick(rng, ["are in the", "are there in the", "have you seen in the", "do we have in the"]), None),
                     (rm, "ROOM")]
            t["room"] = room_of(rm)
        else:
            segs.append((pick(rng, ["are there", "have you seen", "do we have", "can you see"]), None))
        return Clause(_dress(rng, segs, True), "count", {"intent": "locate", "question": "count", "target": t})
    t_segs, t = thing(rng, relate=0.3 if kind == "exists" else 0.15, room_p=0.15)
    if kind == "where":
        f = pick(rng, ["any idea where {T} is", "where did {T} end up", "where's {T} got to", "have you seen {T}",
                       "do you know where {T} is", "where can i find {T}", "where is {T} these days"])
    elif kind == "exists":
        t_segs = [(s, k) if s not in ("the", "that", "my", "our", "this") else ("a", None) for s, k in t_segs]
        f = pick(rng, ["is there {T} anywhere", "have we got {T}", "do you know if there's {T}", "is there {T} around"])
    else:
        f = pick(rng, ["what {P} would you say {T} is", "what {P} is {T} again", "tell me the {P} of {T}",
                       "what's {T} made of", "what is {T} made from", "any idea what {T} is made of"])
    prop = "material" if "made" in f else "colour"
    if "made" in f:
        word = "made from" if "made from" in f else "made of"
        f = f.replace(word, "{P}")
    else:
        word = pick(rng, ["colour", "color", "shade"])
    segs = []
    for part in f.replace("{T}", "\0T\0").replace("{P}", "\0P\0").split("\0"):
        if part == "T":
            segs += t_segs
        elif part == "P":
            segs.append((word, "PROP"))
        elif part.strip():
            segs.append((part.strip(), None))
    d = {"intent": "locate", "question": kind, "target": t}
    if kind == "property":
        d["property"] = prop
    return Clause(_dress(rng, segs, True), kind, d)


_THEN = ["and then", "then", "after that", "and after that", "next", "once you're done", "and afterwards",
         "when you've done that", "followed by", "and once you're there", "and from there", "after which"]


def errand(rng: random.Random) -> Clause:
    """Two or three steps joined by discourse markers; a later goal may drop its verb."""
    n = rng.choices([2, 3], [0.7, 0.3])[0]
    segs: list[Seg] = []
    steps: list[dict] = []
    for k in range(n):
        c = pick(rng, [go, go, go, seek, turn, step])(rng)
        body = [(s, t) for s, t in c.segs if not (t is None and s.strip() in ("?", "??", ".", "!", "!!", "...", "!!!"))]
        if k and c.intent == "navigate" and rng.random() < 0.4:
            t_segs, t = thing(rng, relate=0.2, room_p=0.1)
            body = [(pick(rng, ["to", "over to", ""]) or "to", None)] + t_segs
            c = Clause(body, "navigate", {"intent": "navigate", "target": t})
        if k:
            segs.append((pick(rng, _THEN), "SEP"))
        segs += body
        steps.append(c.directive)
    return Clause(segs, "sequence", {"intent": "sequence", "steps": steps})


def halt(rng: random.Random) -> Clause:
    return Clause([(pick(rng, ["stop right there", "freeze", "hold it", "stop moving", "that's far enough, stop",
                               "whoa, stop", "hold up, stop", "okay stop now", "halt please", "stay put"]), None)],
                  "stop", {"intent": "stop"})


SPEAKER = [(go, 0.42), (seek, 0.14), (turn, 0.08), (step, 0.08), (ask, 0.14), (errand, 0.11), (halt, 0.03)]


def utterance(rng: random.Random) -> Clause:
    """One utterance of the speaker model."""
    fn = rng.choices([f for f, _ in SPEAKER], [w for _, w in SPEAKER])[0]
    c = fn(rng)
    c.dressed = True
    return c
