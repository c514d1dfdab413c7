"""Training grammar: random clauses of every intent with their word slots and directive.

Each generator returns a Clause: segments of text with a slot (or None), the
utterance class and the DESIGN §3 directive. Many verb frames per intent,
indirect and polite forms, an open vocabulary (vocab.py); noise.py adds the
disfluencies, typos and wrappers. Labels for numbers come from the decoder's
exact amount rules (amounts_of), so the two can never disagree.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass, field

from agent.llm.nlu import vocab as V
from agent.llm.nlu.amounts import amount_value, direction_of

Seg = tuple[str, "str | None"]


@dataclass
class Clause:
    segs: list[Seg]
    intent: str
    directive: dict = field(default_factory=dict)


def pick(rng: random.Random, xs):
    return xs[rng.randrange(len(xs))]


def frame(text: str, fill: dict[str, list[Seg]]) -> list[Seg]:
    """'go over to {T} please' -> segments, with {NAME} replaced by fill[NAME]."""
    out: list[Seg] = []
    for part in re.split(r"(\{[A-Z0-9]+\})", text):
        if not part:
            continue
        if part.startswith("{"):
            out.extend(fill[part[1:-1]])
        elif part.strip():
            out.append((part.strip(), None))
    return out


# ------------------------------------------------------------------ noun phrases
def _attrs(rng: random.Random) -> list[str]:
    r = rng.random()
    n = 0 if r < 0.58 else 1 if r < 0.9 else 2
    pools = [V.COLOURS, V.MATERIALS, V.SIZES, V.OTHER_ATTRS]
    weights = [0.45, 0.25, 0.18, 0.12]
    out: list[str] = []
    for _ in range(n):
        pool = rng.choices(pools, weights)[0]
        a = pick(rng, pool)
        if a not in out:
            out.append(a)
    return out


def _det(rng: random.Random, name: str, indefinite: bool = False) -> str:
    if indefinite:
        return pick(rng, ["a", "a", "any", "some", "an" if name[:1] in "aeiou" else "a"])
    return rng.choices(["the", "", "my", "your", "that", "this", "our", "a"],
                       [0.62, 0.1, 0.07, 0.03, 0.07, 0.05, 0.03, 0.03])[0]


def object_name(rng: random.Random, structure: bool = False) -> str:
    if structure and rng.random() < 0.35:
        return pick(rng, V.STRUCTURE)
    return pick(rng, V.OBJECT_NAMES)


def room_name(rng: random.Random) -> tuple[str, str]:
    """(as said, normalised) room name: 'Office C' -> 'office c', 'storage room two' -> 'storage room 2'."""
    t = pick(rng, V.ROOM_TYPES)
    r = rng.random()
    if r < 0.55:
        return t, t
    if r < 0.75:
        letter = pick(rng, V.ROOM_SUFFIX_LETTERS)
        return f"{t} {letter}", f"{t} {letter}"
    n = rng.randint(1, 12) if rng.random() < 0.8 else rng.randint(100, 450)
    if n <= 10 and rng.random() < 0.35:
        words = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
        said = words[n]
    else:
        said = str(n)
    if rng.random() < 0.2:
        return f"room {said}", f"room {n}"
    sep = pick(rng, [" ", " ", " number "])
    return f"{t}{sep}{said}", f"{t} {n}"


def simple_np(rng: random.Random, role: str, structure: bool = True, plural: bool = False,
              indefinite: bool = False) -> tuple[list[Seg], dict]:
    """det + attributes + name, tagged as anchor (ANC/ANC2) or target (TGT)."""
    name = object_name(rng, structure)
    attrs = _attrs(rng) if rng.random() < 0.7 else []
    aslot = {"TGT": "ATTR", "ANC": "AATTR", "ANC2": "A2ATTR"}[role]
    said = V.plural(name) if plural else name
    segs: list[Seg] = []
    det = _det(rng, name, indefinite) if not plural else rng.choices(["the", "", "any", "all the"], [0.6, 0.25, 0.1, 0.05])[0]
    if det:
        segs.append((det, None))
    for a in attrs:
        segs.append((a, aslot))
    segs.append((said, role))
    d = {"category": name}
    if attrs:
        d["attributes"] = attrs
    return segs, d


def relation_phrase(rng: random.Random, allow_between: bool = True) -> tuple[str, str]:
    types = [t for t in V.RELATIONS if allow_between or t != "between"]
    t = pick(rng, types)
    return t, pick(rng, V.RELATIONS[t])


def relation_segs(rng: random.Random, allow_between: bool = True) -> tuple[list[Seg], dict]:
    """'next to the red door' / 'between the sofa and the lamp' and the relation dict."""
    t, ph = relation_phrase(rng, allow_between)
    segs: list[Seg] = [(ph, "REL")]
    a_segs, a = simple_np(rng, "ANC")
    segs += a_segs
    rel = {"type": t, "anchor": a}
    if t == "between":
        b_segs, b = simple_np(rng, "ANC2")
        segs += [(pick(rng, ["and", "and", "&"]), None)] + b_segs
        rel = {"type": "between", "anchors": [a, b]}
    return segs, rel


def room_segs(rng: random.Random, lead: bool = True) -> tuple[list[Seg], str]:
    said, norm = room_name(rng)
    segs: list[Seg] = []
    if lead:
        segs.append((pick(rng, ["in the", "in the", "in", "inside the", "from the", "of the", "in the", "at the"]), None))
    segs.append((said, "ROOM"))
    return segs, norm


def target_np(rng: random.Random, plural: bool = False, indefinite: bool = False, rich: float = 0.55,
              structure: bool = False, room: bool = True) -> tuple[list[Seg], dict]:
    """A target noun phrase with optional ordinal, superlative, relation and room."""
    name = object_name(rng, structure)
    d: dict = {"category": name}
    segs: list[Seg] = []
    pre: list[Seg] = []
    r = rng.random() if rng.random() < rich else 1.0
    ordinal = sup_pre = None
    if r < 0.12 and not plural:
        w = pick(rng, list(V.ORDINALS))
        ordinal = V.ORDINALS[w]
        pre.append((w, "ORD"))
    elif r < 0.22 and not plural:
        w = pick(rng, list(V.SUPERLATIVES))
        sup_pre = V.SUPERLATIVES[w]
        pre.append((w, "SUP"))
    attrs = _attrs(rng)
    det = _det(rng, name, indefinite)
    if ordinal is not None or sup_pre:
        det = "the"
    if plural:
        det = rng.choices(["the", "", "any", "all the", "those"], [0.55, 0.25, 0.1, 0.05, 0.05])[0]
    if det:
        segs.append((det, None))
    segs += pre
    for a in attrs:
        segs.append((a, "ATTR"))
    segs.append((V.plural(name) if plural else name, "TGT"))
    if attrs:
        d["attributes"] = attrs
    if ordinal is not None:
        d["ordinal"] = ordinal
        if rng.random() < 0.5:
            side = pick(rng, ["left", "right"])
            segs += [(pick(rng, ["from the", "from the", "on the", "counting from the"]), None), (side, "ORDF")]
            d["ordinal_from"] = side
    post = rng.random() if rng.random() < rich else 1.0
    if sup_pre and sup_pre in ("closest", "farthest") and rng.random() < 0.5:
        a_segs, a = simple_np(rng, "ANC")
        segs += [(pick(rng, ["to", "to", "from"]), None)] + a_segs
        d["superlative"] = {"kind": sup_pre, "anchor": a}
        post = 1.0  # one anchor per phrase: no relation after an anchored superlative
    elif sup_pre:
        d["superlative"] = {"kind": sup_pre, "anchor": None}
    elif post < 0.12 and not plural:
        w = pick(rng, ["closest", "nearest", "farthest", "furthest"])
        a_segs, a = simple_np(rng, "ANC")
        lead = pick(rng, ["", "", "that is", "which is", "that's"])
        segs += ([(lead, None)] if lead else []) + [(w, "SUP"), (pick(rng, ["to", "to", "from", ""]) or "to", None)] + a_segs
        d["superlative"] = {"kind": V.SUPERLATIVES[w], "anchor": a}
        post = 1.0
    if post < 0.55:
        lead = rng.choices(["", "that is", "which is", "that's", "sitting", "standing", "located"],
                           [0.6, 0.12, 0.08, 0.08, 0.04, 0.04, 0.04])[0]
        r_segs, rel = relation_segs(rng)
        segs += ([(lead, None)] if lead else []) + r_segs
        d["relation"] = rel
    if room and ((0.55 <= post < 0.8) or (post < 0.2 and rng.random() < 0.3)):
        rs, room = room_segs(rng)
        segs += rs
        d["room"] = room
    return segs, d


# ------------------------------------------------------------------ intents
_NAV = ["go to {T}", "go over to {T}", "head to {T}", "head over to {T}", "drive to {T}", "drive over to {T}",
        "move to {T}", "walk to {T}", "walk over to {T}", "navigate to {T}", "make your way to {T}",
        "make your way over to {T}", "get to {T}", "get over to {T}", "get yourself to {T}", "proceed to {T}",
        "travel to {T}", "roll over to {T}", "roll to {T}", "come to {T}", "approach {T}", "visit {T}",
        "reach {T}", "go near {T}", "go by {T}", "go stand by {T}", "go wait next to {T}", "go and stand next to {T}",
        "go wait by {T}", "wait by {T}", "stand next to {T}", "park next to {T}", "park by {T}", "stop at {T}",
        "position yourself next to {T}", "position yourself in front of {T}", "park yourself by {T}",
        "scoot over to {T}", "zip over to {T}", "pop over to {T}", "swing by {T}", "drop by {T}",
        "nip over to {T}", "i'd like you over by {T}", "i'd like you next to {T}", "i need you at {T}",
        "i need you over by {T}", "i want you next to {T}", "i want you at {T}", "be at {T}", "meet me at {T}",
        "meet me by {T}", "over to {T}", "to {T}", "{T} please", "{T}", "your destination is {T}",
        "let's go to {T}", "off to {T}", "go check out {T}", "go see {T}", "take me to {T}", "bring yourself to {T}",
        "go up to {T}", "drive up to {T}", "move over to {T}", "head towards {T}", "go towards {T}",
        "move towards {T}", "go toward {T}", "make for {T}", "make a move to {T}", "hurry to {T}",
        "run over to {T}", "dash to {T}", "go on over to {T}", "get close to {T}", "get near {T}",
        "get next to {T}", "go close to {T}", "come over to {T}", "you should go to {T}", "you need to go to {T}",
        "it's time to go to {T}", "time to head to {T}", "go until {T}", "go at {T}", "going to {T}",
        "you go to {T}", "please to go to {T}", "go for {T}", "go in direction of {T}", "navigate towards {T}",
        "set your goal to {T}", "move your base to {T}", "relocate to {T}", "translate to {T}",
        "plan a path to {T}", "drive yourself over to {T}", "wheel over to {T}", "trundle over to {T}",
        "can you get to {T}", "head on over to {T}", "go stand near {T}", "go and wait at {T}",
        "wait for me at {T}", "wait for me by {T}", "stay next to {T}", "stay by {T}", "go sit by {T}",
        "station yourself at {T}", "get yourself over to {T}", "shift over to {T}", "head for {T}",
        "beeline to {T}", "proceed towards {T}", "advance to {T}", "travel over to {T}", "go visit {T}"]
_ROOM_NAV = ["go to {R}", "go into {R}", "head to {R}", "head into {R}", "enter {R}", "go inside {R}",
             "make your way to {R}", "drive to {R}", "take yourself into {R}", "move to {R}", "get to {R}",
             "go over to {R}", "walk into {R}", "navigate to {R}", "go to {R} please", "{R} please", "{R}",
             "to {R}", "i'd like you in {R}", "i need you in {R}", "be in {R}", "wait in {R}",
             "go wait in {R}", "go and wait in {R}", "meet me in {R}", "off to {R}", "let's go to {R}",
             "can you get to {R}", "head on over to {R}", "pop into {R}", "go back to {R}", "return to {R}",
             "go until {R}", "travel to {R}", "proceed to {R}", "come to {R}", "visit {R}", "go in {R}",
             "drive into {R}", "roll into {R}", "get yourself to {R}", "your destination is {R}"]
_SPOT_NAV = ["go {REL}", "go stand {REL}", "go wait {REL}", "park {REL}", "wait {REL}", "stand {REL}",
             "move {REL}", "position yourself {REL}", "get {REL}", "drive {REL}", "go hide {REL}",
             "stay {REL}", "go and stand {REL}", "i'd like you {REL}", "be {REL}"]
_FIND = ["find {T}", "look for {T}", "search for {T}", "locate {T}", "hunt for {T}", "seek out {T}",
         "track down {T}", "try to find {T}", "see if you can find {T}", "go find {T}", "go look for {T}",
         "have a look for {T}", "scout for {T}", "look around for {T}", "find me {T}", "search {R} for {T}",
         "look for {T} {RL}", "find {T} {RL}", "go search for {T}", "can you find {T}", "help me find {T}",
         "i lost {T}, find it", "i can't find {T}, look for it", "look everywhere for {T}",
         "search the place for {T}", "search around for {T}", "search high and low for {T}", "spot {T}",
         "go and find {T}", "go and look for {T}", "do a search for {T}", "explore and find {T}",
         "explore until you find {T}", "find out where {T} is and go there", "search until you find {T}",
         "look for {T} and go to it", "find {T} and go there", "search for {T} and drive to it",
         "go hunting for {T}", "sniff out {T}", "try and find {T}", "see if {T} is around and go to it",
         "search {R}", "explore {R}", "look around {R}", "check {R} for {T}", "scan {R} for {T}"]
_ROTATE = ["turn {D}", "turn to the {D}", "turn {A} {D}", "turn {D} {A}", "turn {A} to the {D}", "rotate {D}",
           "rotate {A} {D}", "rotate {D} by {A}", "rotate {A}", "rotate by {A} {D}", "spin {D}", "spin {A}",
           "pivot {D}", "pivot {A} to the {D}", "face {D}", "face to your {D}", "swivel {D}", "yaw {D} {A}",
           "turn yourself {D}", "turn {A}", "make a {D} turn", "do a {D} turn", "look {D}", "look to your {D}",
           "rotate yourself {A} {D}", "turn {D} by {A}", "twist {D}", "spin {A} {D}", "turn {A} {D} please",
           "rotate {A} in place", "turn in place {A}", "rotate on the spot {A} {D}", "turn on the spot to the {D}",
           "give me a {A} {D}", "turn your body {D}", "head {D}", "go {D}", "bear {D}", "veer {D}", "steer {D}"]
_ROT_FIXED = [("turn around", 180.0, None), ("spin around", 180.0, None), ("turn back", 180.0, None),
              ("do a 180", 180.0, None), ("do a u turn", 180.0, None), ("make a u-turn", 180.0, None),
              ("about face", 180.0, None), ("face the other way", 180.0, None), ("do a full circle", 360.0, None),
              ("spin all the way around", 360.0, None), ("do a 360", 360.0, None), ("turn all the way around", 360.0, None),
              ("do a quarter turn", 90.0, None), ("turn halfway around", 180.0, None)]
_FORWARD = ["go forward", "go forward {A}", "move forward {A}", "move ahead {A}", "drive forward {A}",
            "go straight {A}", "go straight ahead", "drive straight {A}", "advance {A}", "go {A} forward",
            "move {A} forward", "drive {A} ahead", "go ahead {A}", "roll forward {A}", "inch forward",
            "step forward", "scoot forward {A}", "go on {A}", "keep going {A}", "go {A} straight",
            "proceed forward {A}", "continue forward {A}", "move up {A}", "come forward {A}", "drive on {A}",
            "go a bit forward", "move forward a little", "go forward a bit", "creep forward {A}", "forward {A}",
            "translate forward {A}", "drive {A}", "move {A}", "go {A}", "forward", "straight ahead {A}"]
_BACKWARD = ["back up", "back up {A}", "go back {A}", "move back {A}", "move backward {A}", "go backward {A}",
             "drive backward {A}", "reverse {A}", "reverse", "back off {A}", "back off a little", "step back",
             "step back {A}", "retreat {A}", "move {A} back", "go {A} backwards", "back away {A}", "roll back {A}",
             "back up a bit", "backwards {A}", "reverse a bit", "move backwards a little", "scoot back",
             "drive in reverse {A}", "back it up {A}", "go in reverse {A}", "move back a little",
             "take a step back", "back yourself up {A}", "come back {A}", "reverse back {A}"]
_STOP = ["stop", "halt", "freeze", "stop moving", "hold it", "stay", "stay put", "don't move", "cancel",
         "abort", "never mind", "that's enough", "stop right there", "emergency stop", "whoa", "hold on",
         "pause", "stand still", "cut it out", "enough", "stop now", "stop stop stop", "please stop",
         "stop immediately", "halt right now", "quit it", "brake", "hit the brakes", "no no stop", "wait",
         "wait stop", "cease", "cancel that", "abort the mission", "stop what you're doing", "stay where you are",
         "don't go any further", "that's far enough", "okay stop", "e-stop", "kill the motors", "stop the robot",
         "cancel the task", "forget it", "stop driving", "stop turning", "stop spinning", "hold still",
         "hold your position", "park it", "stay there", "don't move an inch", "come to a stop", "stop here"]
_DESCRIBE = ["what do you see", "what can you see", "describe your surroundings", "what's in front of you",
             "tell me what you see", "tell me what you can see", "look around and tell me what's there",
             "what's around you", "what is in view", "what are you looking at", "give me a description",
             "report what you see", "anything interesting around", "what does the room look like",
             "scan the room and tell me what's there", "describe what's in front of you", "describe the room",
             "what objects do you see", "what's visible", "what's in your view", "describe the scene",
             "what are you seeing right now", "what's on your camera", "tell me about what's around you",
             "what's nearby", "list what you see", "what stuff is around", "what's ahead of you",
             "what is there", "paint me a picture of your view", "what is the camera showing",
             "what things are near you", "what do your eyes see", "tell me what's in this room",
             "what's in the room", "describe what you are looking at", "what's going on around you",
             "tell me everything you see", "what do you notice", "do you see anything", "what's out there",
             "give me a rundown of what you see", "what's there in front", "look and tell me"]
_WHERE = ["where is {T}", "where's {T}", "where are {TP}", "do you know where {T} is", "have you seen {T}",
          "where did i leave {T}", "where can i find {T}", "any idea where {T} is", "tell me where {T} is",
          "where did you last see {T}", "where might {T} be", "can you tell me where {T} is",
          "is {T} anywhere around", "where did {T} go", "{T}, where is it", "location of {T}",
          "where would {T} be", "where is {T} located", "where have you seen {T}", "what's the location of {T}",
          "where are {TP} kept", "do you know where i put {T}", "where abouts is {T}", "where do i find {T}",
          "point me to {T}", "show me where {T} is", "where exactly is {T}", "whereabouts is {T}",
          "have you spotted {T}", "have you noticed {T} anywhere", "where was {T}", "where is stay {T}",
          "where {T} is", "did you see {T} somewhere", "is {T} around here somewhere", "you know where {T} is"]
_COUNT = ["how many {TP} are there", "how many {TP} are {RL}", "how many {TP} do you see",
          "how many {TP} can you see {RL}", "count the {TP}", "count the {TP} {RL}", "number of {TP} {RL}",
          "how many {TP} {RL}", "how many {TP} are {REL}", "tell me how many {TP} there are",
          "how many {TP} have you seen", "how many {TP} are there {RL}", "how many {TP} did you find {RL}",
          "can you count the {TP} {RL}", "what's the number of {TP} {RL}", "count how many {TP} are {RL}",
          "how many {TP} is there {RL}", "how many {TP} exist {RL}", "how many {TP} do we have {RL}",
          "do you know how many {TP} are {RL}", "how much {TP} are {RL}", "the number of {TP} {RL}"]
_PROPERTY = ["what {P} is {T}", "what {P} are {TP}", "what is {T} {P}", "what's {T} {P}", "what {P} is {T} in",
             "tell me the {P} of {T}", "which {P} does {T} have", "what's the {P} of {T}", "what {P} has {T}",
             "do you know what {P} {T} is", "what is the {P} of {T}", "can you tell me the {P} of {T}",
             "{T}, what {P} is it", "which {P} is {T}"]
_PROPERTY_MAT = ["what is {T} made of", "what's {T} made from", "what material is {T}", "what is {T} made out of",
                 "tell me what {T} is made of", "what kind of material is {T}", "what material are {TP} made of",
                 "is {T} made of wood or metal", "what's {T} built from"]
_PROPERTY_SIZE = ["how big is {T}", "how large is {T}", "how tall is {T}", "what size is {T}", "how wide is {T}",
                  "what are the dimensions of {T}", "how long is {T}", "tell me the size of {T}"]
_PLACEMENT = ["what is {REL}", "what's {REL}", "what object is {REL}", "what do you see {REL}", "anything {REL}",
              "is there anything {REL}", "what sits {REL}", "what's lying {REL}", "which things are {REL}",
              "tell me what is {REL}", "what objects are {REL}", "what can you see {REL}", "what's there {REL}",
              "which object is {REL}", "what have you seen {REL}", "what stuff is {REL}", "what thing is {REL}",
              "do you see something {REL}", "what did you see {REL}", "what is located {REL}", "whats {REL}",
              "what's been left {REL}", "what is standing {REL}", "name the things {REL}", "what is kept {REL}"]
_EXISTS = ["is there {TI}", "is there {TI} {RL}", "are there any {TP} {RL}", "are there {TP} {RL}",
           "do you see {TI}", "can you see {TI}", "does {R} have {TI}", "is there {TI} {REL}",
           "do we have {TI} {RL}", "have we got {TI} {RL}", "is there any {T0} {RL}", "any {TP} {RL}",
           "is {TI} {RL}", "are any {TP} {RL}", "does the building have {TI}", "is there {TI} anywhere",
           "do you know if there is {TI} {RL}", "can you tell me if there's {TI} {RL}", "is there {TI} nearby",
           "is there {TI} here", "exists {TI} {RL}", "there is {TI} {RL}?"]
_STATE = ["where are you", "what are you doing", "are you busy", "what's your status", "where are you right now",
          "are you done", "what room are you in", "how's it going with the task", "did you get there",
          "what's your position", "where are you now", "what are you up to", "are you finished", "status",
          "status report", "how far along are you", "are you there yet", "what's your current task",
          "where are you at", "are you stuck", "what's happening", "are you moving", "report your position",
          "what is your location", "which room are you in", "are you on your way", "how are you getting on",
          "have you arrived", "what's your progress", "are you still working on it", "what task are you on",
          "where did you end up", "tell me your pose", "what are your coordinates", "what were you doing",
          "are you idle", "are you free", "what's the status of the task", "are you almost there"]
_CAPABILITIES = ["what can you do", "what are your capabilities", "what are you able to do", "how can you help me",
                 "what kind of things can you do", "what commands do you understand", "help", "what are you good for",
                 "what can i ask you", "what are your skills", "what can you help with", "what are your abilities",
                 "what do you know how to do", "what tasks can you do", "tell me what you can do",
                 "what can i tell you to do", "what are your functions", "what features do you have",
                 "how do i use you", "what are you capable of", "can you help me", "what is it you can do",
                 "what can you do for me", "list your capabilities", "what commands are there", "instructions please",
                 "what can i say to you", "what jobs can you do", "how do you work"]
_UNSUP = ["{ACT} {T}", "{ACT} {T} for me", "{ACT} up {T}", "please {ACT} {T}", "can you {ACT} {T}",
          "{ACT} {T} {REL}", "{ACT} me {T}", "go {ACT} {T}", "{ACT} {T} off {ANC0}", "{ACT} {T} to {ANC0}",
          "{ACT} {T} to me", "could you {ACT} {T}", "i need you to {ACT} {T}", "{ACT} {T} and bring it here"]
_UNSUP_FIXED = [("follow me", "follow"), ("come with me", "follow"), ("follow that person", "follow"),
                ("follow him", "follow"), ("follow her", "follow"), ("keep on following me", "follow"),
                ("walk with me", "follow"), ("tail me", "follow"), ("come along with me", "follow"),
                ("stay behind me", "follow"), ("track that man", "follow"), ("shadow me", "follow"),
                ("guide me to {X}", "guide"), ("lead me to {X}", "guide"), ("show me the way to {X}", "guide"),
                ("escort me to {X}", "guide"), ("lead the way to {X}", "guide"), ("guide the visitor to {X}", "guide"),
                ("make me a coffee", "other"), ("cook dinner", "other"), ("make me a sandwich", "other"),
                ("do the dishes", "other"), ("wash the dishes", "other"), ("water the plants", "other"),
                ("turn on the lights", "other"), ("switch off the tv", "other"), ("take out the trash", "other"),
                ("fold the laundry", "other"), ("feed the cat", "other"), ("answer the door", "open"),
                ("open the door", "open"), ("close the window", "open"), ("shut the door", "open"),
                ("open the fridge", "open"), ("unlock the door", "open"), ("clean the floor", "clean"),
                ("vacuum the living room", "clean"), ("tidy up the room", "clean"), ("mop the kitchen", "clean"),
                ("bring me a glass of water", "bring"), ("get me a drink", "bring"), ("fetch me a beer", "bring"),
                ("bring me my slippers", "bring"), ("pass me the salt", "give"), ("hand me the remote", "give"),
                ("give this to mary", "give"), ("deliver this package to room 5", "give")]
_CHAT = ["hello", "hi", "hi there", "good morning", "good evening", "how are you", "how are you doing",
         "thank you", "thanks", "thanks a lot", "good job", "well done", "nice work", "you're great",
         "what's your name", "who are you", "who made you", "who built you", "tell me a joke",
         "what's the weather like", "what time is it", "what day is it", "what is the capital of france",
         "what is 2 plus 2", "how old are you", "do you like music", "what's the meaning of life",
         "how fast can you go", "what sensors do you have", "how does your planner work", "what is a*",
         "what is a turtlebot", "what is ros", "how do you see", "are you a robot", "do you have feelings",
         "goodbye", "bye", "see you later", "good night", "nice to meet you", "i'm bored", "sing me a song",
         "what's up", "you're funny", "sorry", "my bad", "that's cool", "awesome", "okay", "ok thanks",
         "what is your battery level", "how do you know where you are", "what's a costmap", "what is slam",
         "how do you avoid obstacles", "what language do you speak", "can you hear me", "are you listening",
         "i like you", "you're slow", "what is the speed limit", "who is your creator", "what can i call you",
         "how tall are you", "what's your favourite colour", "tell me something interesting", "what's new",
         "explain how you navigate", "how does the camera work", "what is the time", "where were you made",
         "what is lidar", "tell me about yourself", "what's the date today", "lol", "hmm", "interesting"]
_SEPS = ["then", "and then", "after that", "and", "afterwards", ", then", "next", "followed by", "and after that",
         "once you're there", "when you get there", "then after that", ", and then", "and finally", "finally",
         "after which", "and also", "plus", "once done", "when done", "and next", "later"]
_NEG = ["don't {C}", "do not {C}", "never {C}", "please don't {C}", "you don't need to {C}", "no need to {C}",
        "there's no need to {C}", "don't you dare {C}", "you shouldn't {C}", "i don't want you to {C}",
        "you mustn't {C}", "don't ever {C}", "i never asked you to {C}", "stop trying to {C}", "do not ever {C}",
        "you don't have to {C}", "i don't need you to {C}", "not {C}", "you won't {C}", "let's not {C}"]
_HYPO = ["what would happen if i told you to {C}", "if i said {C}, what would you do", "what does '{C}' mean",
         "can you explain '{C}'", "what if i asked you to {C}", "suppose i told you to {C}",
         "would you {C} if i asked", "imagine i said {C}", "what happens when someone says {C}",
         "is '{C}' a valid command", "how would you {C}", "how do you {C}", "could you {C} in theory",
         "if you were to {C}, how long would it take", "what would you do if i said '{C}'",
         "what do you do when i say {C}", "hypothetically, {C}", "in a story, the robot had to {C}"]
_REPORTED = ["she said {C}", "he said {C}", "my friend told me to {C}", "someone said {C}", "the sign says '{C}'",
             "my boss wants to know if you can {C}", "they told me to {C}", "he asked me to {C}",
             "the note says {C}", "yesterday you had to {C}", "the manual says '{C}'", "the label reads '{C}'",
             "my son keeps saying {C}", "the instructions say to {C}", "last time i told you to {C}",
             "i heard someone tell you to {C}", "the poster says {C}", "in the video the robot said {C}"]


def _fill_target(rng: random.Random, **kw) -> tuple[list[Seg], dict]:
    return target_np(rng, **kw)


def navigate(rng: random.Random) -> Clause:
    r = rng.random()
    if r < 0.18:
        rs, room = room_segs(rng, lead=False)
        det = [("the", None)] if rng.random() < 0.6 and not rs[0][0].startswith("room") else []
        return Clause(frame(pick(rng, _ROOM_NAV), {"R": det + rs}), "navigate",
                      {"intent": "navigate", "target": {"category": "room", "room": room}})
    if r < 0.26:
        segs, rel = relation_segs(rng)
        return Clause(frame(pick(rng, _SPOT_NAV), {"REL": segs}), "navigate",
                      {"intent": "navigate", "target": {"category": None, "relation": rel}})
    segs, t = target_np(rng, structure=rng.random() < 0.15)
    return Clause(frame(pick(rng, _NAV), {"T": segs}), "navigate", {"intent": "navigate", "target": t})


def find(rng: random.Random) -> Clause:
    f = pick(rng, _FIND)
    segs, t = target_np(rng, indefinite=rng.random() < 0.3, room="{R}" not in f and "{RL}" not in f)
    fill = {"T": segs}
    if "{R}" in f or "{RL}" in f:
        rs, room = room_segs(rng, lead="{RL}" in f)
        if "{R}" in f and rng.random() < 0.6 and not rs[0][0].startswith("room"):
            rs = [("the", None)] + rs
        fill["R"] = fill["RL"] = rs
        t = dict(t, room=room)
        if "{T}" not in f:  # "search the kitchen": a room to search, no object
            return Clause(frame(f, fill), "find", {"intent": "find", "target": {"category": "room", "room": room}})
    return Clause(frame(f, fill), "find", {"intent": "find", "target": t})


def _amount_segs(rng: random.Random, kind: str) -> tuple[list[Seg], float | None, str]:
    """A spoken amount ('two metres', '45°', 'a quarter turn') with the value the rules give it."""
    if kind == "rotate":
        choices = [
            lambda: (str(rng.choice([10, 15, 20, 30, 45, 60, 90, 120, 135, 180, 270, 360, 5, 25, 75])),
                     pick(rng, ["degrees", "degrees", "deg", "°", "degree"])),
            lambda: (pick(rng, ["ninety", "forty five", "thirty", "fifteen", "a hundred and eighty", "sixty",
                                "twenty", "ten", "one hundred twenty", "three hundred sixty", "forty-five"]),
                     pick(rng, ["degrees", "degrees", "deg"])),
            lambda: (pick(rng, ["a quarter", "a half", "half a", "a full", "one full", "a", "two", "three quarters of a"]),
                     pick(rng, ["turn", "turn", "rotation", "circle", "revolution", "spin"])),
            lambda: (pick(rng, ["twice", "two times", "three times", "once", "2 times", "one time"]), ""),
            lambda: (pick(rng, ["1.57", "3.14", "0.5", "1", "2"]), pick(rng, ["radians", "rad", "radian"])),
        ]
    else:
        choices = [
            lambda: (pick(rng, ["1", "2", "3", "0.5", "1.5", "2.5", "4", "0.3", "0.75", "1.2", "5", "0.25"]),
                     pick(rng, ["meters", "metres", "m", "meter", "metre"])),
            lambda: (pick(rng, ["one", "two", "three", "four", "half a", "a", "one and a half", "two and a half",
                                "a couple of", "a few", "five", "a single"]),
                     pick(rng, ["meters", "metres", "meter", "metre"])),
            lambda: (pick(rng, ["10", "20", "30", "50", "25", "40", "fifty", "thirty", "twenty", "80"]),
                     pick(rng, ["centimeters", "centimetres", "cm", "cms"])),
            lambda: (pick(rng, ["1", "2", "3", "5", "one", "two", "three", "six", "ten", "a"]),
                     pick(rng, ["feet", "foot", "ft", "yards", "yard", "inches", "steps", "step"])),
        ]
    amt, unit = pick(rng, choices)()
    value, u = amount_value(amt, unit, kind)
    segs: list[Seg] = [(amt, "AMT")]
    if unit:
        segs.append((unit, "UNIT"))
    return segs, value, u


def _dir_word(rng: random.Random) -> tuple[str, str]:
    w = rng.choices(["left", "right", "clockwise", "counterclockwise", "anticlockwise", "counter-clockwise"],
                    [0.42, 0.42, 0.05, 0.04, 0.03, 0.04])[0]
    return w, direction_of(w)


def rotate(rng: random.Random) -> Clause:
    if rng.random() < 0.15:
        text, amt, d = pick(rng, _ROT_FIXED)
        m = {"kind": "rotate", "direction": d, "amount": amt, "unit": "deg"}
        return Clause([(text, None)], "rotate", {"intent": "move", "motion": m})
    f = pick(rng, _ROTATE)
    dw, d = _dir_word(rng)
    fill: dict[str, list[Seg]] = {"D": [(dw, "DIR")]}
    amount = None
    if "{A}" in f:
        a_segs, amount, _ = _amount_segs(rng, "rotate")
        fill["A"] = a_segs
    has_dir = "{D}" in f
    m = {"kind": "rotate", "direction": d if has_dir else None, "amount": amount, "unit": "deg"}
    if "{D}" in f and dw in ("clockwise", "counterclockwise", "anticlockwise", "counter-clockwise") and "the {D}" in f:
        f = f.replace("the {D}", "{D}").replace("to {D}", "{D}")
    return Clause(frame(f, fill), "rotate", {"intent": "move", "motion": m})


def _linear(rng: random.Random, frames: list[str], kind: str) -> Clause:
    f = pick(rng, frames)
    fill: dict[str, list[Seg]] = {}
    amount = None
    if "{A}" in f:
        if rng.random() < 0.82:
            a_segs, amount, _ = _amount_segs(rng, kind)
            fill["A"] = a_segs
        else:
            fill["A"] = [(pick(rng, ["a bit", "a little", "a little bit", "some", "slightly", "a tad"]), None)]
    return Clause(frame(f, fill), kind, {"intent": "move", "motion": {"kind": kind, "direction": None,
                                                                        "amount": amount, "unit": "m"}})


def forward(rng: random.Random) -> Clause:
    return _linear(rng, _FORWARD, "forward")


def backward(rng: random.Random) -> Clause:
    return _linear(rng, _BACKWARD, "backward")


def fixed(rng: random.Random, phrases: list[str], intent: str, directive: dict) -> Clause:
    return Clause([(pick(rng, phrases), None)], intent, dict(directive))


def stop(rng):
    return fixed(rng, _STOP, "stop", {"intent": "stop"})


def describe(rng):
    return fixed(rng, _DESCRIBE, "describe", {"intent": "describe"})


def state(rng):
    return fixed(rng, _STATE, "state", {"intent": "state"})


def capabilities(rng):
    return fixed(rng, _CAPABILITIES, "capabilities", {"intent": "chat", "topic": "capabilities"})


def chat(rng):
    return fixed(rng, _CHAT, "chat", {"intent": "chat"})


def where(rng: random.Random) -> Clause:
    f = pick(rng, _WHERE)
    segs, t = target_np(rng, rich=0.35)
    ps, tp = target_np(rng, plural=True, rich=0.3)
    return Clause(frame(f, {"T": segs, "TP": ps}), "where",
                  {"intent": "locate", "question": "where", "target": tp if "{TP}" in f else t})


def count(rng: random.Random) -> Clause:
    f = pick(rng, _COUNT)
    name = object_name(rng)
    attrs = _attrs(rng) if rng.random() < 0.5 else []
    tp: list[Seg] = [(a, "ATTR") for a in attrs] + [(V.plural(name), "TGT")]
    t: dict = {"category": name}
    if attrs:
        t["attributes"] = attrs
    fill = {"TP": tp}
    if "{RL}" in f:
        if rng.random() < 0.7:
            rs, room = room_segs(rng)
            fill["RL"] = rs
            t["room"] = room
        else:
            r_segs, rel = relation_segs(rng, allow_between=False)
            fill["RL"] = r_segs
            t["relation"] = rel
    if "{REL}" in f:
        r_segs, rel = relation_segs(rng, allow_between=False)
        fill["REL"] = r_segs
        t["relation"] = rel
    return Clause(frame(f, fill), "count", {"intent": "locate", "question": "count", "target": t})


def property_q(rng: random.Random) -> Clause:
    r = rng.random()
    segs, t = target_np(rng, rich=0.3)
    ps, tp = target_np(rng, plural=True, rich=0.2)
    fill = {"T": segs, "TP": ps}
    if r < 0.55:
        f = pick(rng, _PROPERTY)
        fill["P"] = [(pick(rng, ["colour", "color", "colour", "shade"]), "PROP")]
        prop = "colour"
    elif r < 0.82:
        f = pick(rng, _PROPERTY_MAT)
        for key in ("made of", "made from", "made out of", "material", "built from"):
            if key in f:
                a, b = f.split(key, 1)
                f = a + "{P}" + b
                fill["P"] = [(key, "PROP")]
                break
        prop = "material"
    else:
        f = pick(rng, _PROPERTY_SIZE)
        for key in ("how big", "how large", "how tall", "how wide", "how long", "size", "dimensions"):
            if key in f:
                a, b = f.split(key, 1)
                f = a + "{P}" + b
                fill["P"] = [(key, "PROP")]
                break
        prop = "size"
    target = tp if "{TP}" in f else t
    return Clause(frame(f, fill), "property",
                  {"intent": "locate", "question": "property", "property": prop, "target": target})


def placement(rng: random.Random) -> Clause:
    f = pick(rng, _PLACEMENT)
    r_segs, rel = relation_segs(rng)
    return Clause(frame(f, {"REL": r_segs}), "placement",
                  {"intent": "locate", "question": "placement", "target": {"category": None, "relation": rel}})


def exists(rng: random.Random) -> Clause:
    f = pick(rng, _EXISTS)
    name = object_name(rng)
    attrs = _attrs(rng) if rng.random() < 0.5 else []
    art = "an" if (attrs[0] if attrs else name)[:1] in "aeiou" else "a"
    ti: list[Seg] = [(pick(rng, [art, art, "any"]), None)] + [(a, "ATTR") for a in attrs] + [(name, "TGT")]
    t0: list[Seg] = [(a, "ATTR") for a in attrs] + [(name, "TGT")]
    tp: list[Seg] = [(a, "ATTR") for a in attrs] + [(V.plural(name), "TGT")]
    t: dict = {"category": name}
    if attrs:
        t["attributes"] = attrs
    fill = {"TI": ti, "T0": t0, "TP": tp}
    if "{RL}" in f:
        rs, room = room_segs(rng)
        fill["RL"] = rs
        t["room"] = room
    if "{R}" in f:
        rs, room = room_segs(rng, lead=False)
        fill["R"] = ([("the", None)] if not rs[0][0].startswith("room") else []) + rs
        t["room"] = room
    if "{REL}" in f:
        r_segs, rel = relation_segs(rng, allow_between=False)
        fill["REL"] = r_segs
        t["relation"] = rel
    return Clause(frame(f, fill), "exists", {"intent": "locate", "question": "exists", "target": t})


def unsupported(rng: random.Random) -> Clause:
    if rng.random() < 0.4:
        text, kind = pick(rng, _UNSUP_FIXED)
        act = next(k for k in sorted(V.UNSUPPORTED, key=len, reverse=True)
                   if V.UNSUPPORTED[k] == kind and re.search(rf"\b{k}\b", text))
        text = re.sub(rf"\b{act}\b", "{ACT}", text, count=1)
        fill: dict[str, list[Seg]] = {"ACT": [(act, "ACT")]}
        if "{X}" in text:
            if rng.random() < 0.5:
                rs, _ = room_segs(rng, lead=False)
                fill["X"] = [("the", None)] + rs
            else:
                fill["X"], _ = simple_np(rng, "TGT")
        return Clause(frame(text, fill), "unsupported", {"intent": "unknown", "unsupported": kind})
    verb = pick(rng, list(V.UNSUPPORTED))
    f = pick(rng, _UNSUP)
    segs, _ = simple_np(rng, "TGT", structure=False)
    r_segs, _ = relation_segs(rng, allow_between=False)
    a0, _ = simple_np(rng, "ANC")
    f = f.replace("{ACT} up", "{ACT}") if " " in verb else f
    return Clause(frame(f, {"ACT": [(verb, "ACT")], "T": segs, "REL": r_segs, "ANC0": a0}), "unsupported",
                  {"intent": "unknown", "unsupported": V.UNSUPPORTED[verb]})


def sequence(rng: random.Random) -> Clause:
    n = rng.choices([2, 3], [0.75, 0.25])[0]
    gens = [navigate, navigate, find, rotate, forward, backward, describe, navigate, rotate]
    steps = [pick(rng, gens)(rng) for _ in range(n)]
    segs: list[Seg] = []
    if rng.random() < 0.25:
        segs.append((pick(rng, ["first", "first of all", "to start", "start by going"]) if steps[0].intent == "navigate" else "first", None))
        if segs[-1][0] == "start by going":
            segs[-1] = ("first", None)
    for i, s in enumerate(steps):
        if i:
            sep = pick(rng, _SEPS)
            if i == n - 1 and n == 3 and rng.random() < 0.4:
                sep = pick(rng, ["and finally", "finally", "and lastly", "then finally"])
            segs.append((sep, "SEP"))
        segs += s.segs
    return Clause(segs, "sequence", {"intent": "sequence", "steps": [s.directive for s in steps]})


def _motion_clause(rng: random.Random) -> Clause:
    return pick(rng, [navigate, navigate, rotate, forward, backward, find])(rng)


def non_request(rng: random.Random) -> Clause:
    c = _motion_clause(rng)
    pool = rng.choices([_NEG, _HYPO, _REPORTED], [0.45, 0.3, 0.25])[0]
    kind = {id(_NEG): "negation", id(_HYPO): "hypothetical", id(_REPORTED): "reported"}[id(pool)]
    f = pick(rng, pool)
    if "'" in f or "what does" in f or "explain" in f:
        kind = "question_about" if pool is _HYPO else kind
    inner = [(t, s) for t, s in c.segs]
    return Clause(frame(f, {"C": inner}), "non_request", {"intent": "unknown", "non_request": True})


GENERATORS = {
    "navigate": (navigate, 0.2), "find": (find, 0.08), "rotate": (rotate, 0.06), "forward": (forward, 0.045),
    "backward": (backward, 0.035), "sequence": (sequence, 0.08), "stop": (stop, 0.035),
    "describe": (describe, 0.035), "where": (where, 0.06), "count": (count, 0.05),
    "property": (property_q, 0.045), "placement": (placement, 0.05), "exists": (exists, 0.04),
    "state": (state, 0.03), "capabilities": (capabilities, 0.025), "unsupported": (unsupported, 0.06),
    "chat": (chat, 0.04), "non_request": (non_request, 0.05),
}
