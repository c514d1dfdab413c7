"""How people actually say a clause: politeness, vocatives, fillers, false starts, typos, casing.

Applied to generated clauses (grammar.py) so the tagger learns the content words,
not one clean template per intent.
"""
from __future__ import annotations

import random

from agent.llm.nlu import vocab as V
from agent.llm.nlu.grammar import Seg, pick

_POLITE_PRE = ["please", "could you", "can you", "would you", "would you mind", "i'd like you to", "i need you to",
               "i want you to", "kindly", "would you be so kind as to", "if you could", "do me a favour and",
               "be a dear and", "when you get a chance,", "hey,", "ok so", "alright,", "listen,",
               "excuse me, could you", "i was wondering if you could", "any chance you could", "how about you",
               "why don't you", "you should", "go ahead and", "could you please", "can you please", "will you",
               "would you please", "i would like you to", "i'd love it if you could", "it would be great if you could",
               "please could you", "would it be possible to", "is it possible for you to", "try to", "quickly",
               "now", "right, ", "so", "ok", "okay", "um", "uh", "er", "well", "next,", "now please", "pls", "plz",
               "could you maybe", "can you just", "just", "i'd appreciate it if you'd", "would you kindly",
               "do you think you could", "i wonder if you could", "be so good as to", "would you care to"]
_POLITE_POST = ["please", "thanks", "for me", "if you can", "when you can", "right now", "asap", "now",
                "quickly", "real quick", "would you?", "ok?", "thank you", "pls", "please and thank you",
                "if you don't mind", "will you", "cheers", "thx", "when you're ready", "if possible", "mate",
                "buddy", "ty", "i'd appreciate it", "that would be great", "for a sec", "ok", "okay?", "yeah"]
_Q_PRE = ["hey,", "quick question:", "excuse me,", "um", "so", "robot,", "tell me,", "i was wondering,",
          "can i ask,", "sorry,", "uh", "ok", "hmm,", "say,", "listen,", "by the way,"]
_Q_POST = ["?", "?", "?", "please", "do you know", "by any chance", "??", "?!", "if you know", "right now"]
_FILLERS = ["um", "uh", "er", "erm", "like", "you know", "i mean", "uhh", "hmm", "ah", "so", "well", "kinda"]
IMPERATIVE = {"navigate", "find", "rotate", "forward", "backward", "sequence", "unsupported", "stop", "describe"}
QUESTION = {"where", "count", "property", "placement", "exists", "state", "capabilities"}


def typo(rng: random.Random, w: str) -> str:
    """One keyboard slip in a word of 4+ letters (drop, double, swap, or replace a letter)."""
    if len(w) < 4 or not w.isalpha():
        return w
    i = rng.randrange(1, len(w) - 1)
    op = rng.randrange(4)
    if op == 0:
        return w[:i] + w[i + 1:]
    if op == 1:
        return w[:i] + w[i] + w[i:]
    if op == 2:
        return w[:i - 1] + w[i] + w[i - 1] + w[i + 1:]
    return w[:i] + rng.choice("abcdefghijklmnopqrstuvwxyz") + w[i + 1:]


def nonnative(rng: random.Random, segs: list[Seg]) -> list[Seg]:
    """Articles dropped, prepositions swapped: 'go until kitchen', 'you go at the door'."""
    out: list[Seg] = []
    for text, slot in segs:
        if slot is None:
            ws = text.split()
            ws = [w for w in ws if not (w in ("the", "a", "an") and rng.random() < 0.6)]
            ws = [pick(rng, ["until", "at", "in", "for", "to"]) if w == "to" and rng.random() < 0.25 else w for w in ws]
            text = " ".join(ws)
            if not text:
                continue
        out.append((text, slot))
    return out


_TEXTSPEAK = {"to": ["2", "too", "ta"], "you": ["u", "ya"], "please": ["plz", "pls", "pleese"], "the": ["teh", "da", "th"],
              "are": ["r"], "your": ["ur", "youre"], "going": ["goin"], "for": ["4"], "okay": ["k", "kk"],
              "what's": ["wats", "whats"], "where's": ["wheres"], "can": ["cn"], "thanks": ["thx", "thnx"]}


def textspeak(rng: random.Random, segs: list[Seg]) -> list[Seg]:
    """Typed in a hurry: 'plz go 2 teh door', 'navigat to the whitebord' (only words without a slot change,
    plus one slip in the first long word: most often the verb)."""
    out: list[Seg] = []
    slipped = False
    for text, slot in segs:
        if slot is None:
            ws = []
            for w in text.split():
                if w in _TEXTSPEAK and rng.random() < 0.6:
                    w = pick(rng, _TEXTSPEAK[w])
                elif not slipped and len(w) >= 4 and w.isalpha():
                    w, slipped = (w[:-1] if rng.random() < 0.4 else typo(rng, w)), True
                ws.append(w)
            text = " ".join(ws)
        out.append((text, slot))
    return out


def realise(rng: random.Random, segs: list[Seg], intent: str) -> list[Seg]:
    """Wrap a clause the way a person might say it."""
    segs = list(segs)
    if intent in IMPERATIVE and intent != "stop":
        if rng.random() < 0.45:
            segs.insert(0, (pick(rng, _POLITE_PRE), None))
        if rng.random() < 0.25:
            segs.append((pick(rng, _POLITE_POST), None))
    elif intent in QUESTION:
        if rng.random() < 0.25:
            segs.insert(0, (pick(rng, _Q_PRE), None))
        if rng.random() < 0.5:
            segs.append((pick(rng, _Q_POST), None))
    if rng.random() < 0.12:  # addressed by name
        name = pick(rng, V.ROBOT_NAMES)
        if rng.random() < 0.7:
            segs.insert(0, (name + pick(rng, [",", "", " ,"]), None))
        else:
            segs.append(("," + " " + name, None))
    if rng.random() < 0.1:
        segs = nonnative(rng, segs)
    if rng.random() < 0.06:
        segs = textspeak(rng, segs)
    if rng.random() < 0.12 and len(segs) > 1:  # a filler somewhere
        segs.insert(rng.randrange(1, len(segs)), (pick(rng, _FILLERS), None))
    if rng.random() < 0.04 and segs and segs[0][1] is None:  # a stutter
        w = segs[0][0].split()[0]
        segs.insert(0, (w, None))
    if rng.random() < 0.3:
        segs.append((pick(rng, [".", "!", "?", "...", "!!", " ."]) if intent in QUESTION else pick(rng, [".", "!", "...", "!!"]), None))
    return segs


def false_start(rng: random.Random, wrong: list[Seg], right: list[Seg]) -> list[Seg]:
    """'go to the kitchen, no wait, the bedroom': the abandoned words carry no slot."""
    fix = pick(rng, ["no wait,", "no,", "sorry,", "i mean", "actually,", "uh no,", "scratch that,", "- no -",
                     "- no wait,", "no no,", "wait, no,", "oops, i mean", "or rather", "make that", "um no, sorry,",
                     "- no, i meant", "correction:", "not that, ", "no sorry,", "sorry no,", "no hang on,"])
    return [(t, None) for t, _ in wrong] + [(fix, None)] + right
