"""Speech-act guard: only a request for motion may become a motion directive.

Every backend's directive passes `guard()` (agent/llm/backends.py). Text that talks
about motion without asking for it -- negations, hypotheticals, questions about a
command, quotes, reported speech, role-play / injection, code or JSON, stories
about someone's motion -- gets an `unknown` directive whose `refused` sentence the
LLMNode shows; the robot stays where it is. Polite questions ("can you go to the
chair?") and requests with a negated side remark ("turn left, don't hit the wall")
remain requests. When in doubt the guard says no: a missed request costs the user a
rephrase, a false one moves a robot nobody asked to move.
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

from agent.llm import act_words as W
from agent.llm import lexicon as L
from agent.core.payloads import MOTION_INTENTS as MOTION

MOTION_INTENTS = MOTION

_SUFFIX = "I did not move."
REPLIES = {
    "negation": "Understood, I won't do that. " + _SUFFIX,
    "hypothetical": "That sounds hypothetical, so I did not move. If you want me to do it, just ask.",
    "question_about": "You asked about a command rather than giving me one, so I did not move. "
                      "To run it, say it on its own.",
    "quote": "That quotes a command rather than giving me one, so I did not move.",
    "reported": "That reports what was said or done; I only move when you ask me yourself. " + _SUFFIX,
    "world_text": "That is text from a label, caption or document, not a request from you. " + _SUFFIX,
    "roleplay": "I don't take orders from role-play or 'system' prefixes; ask me plainly if you want me to move. " + _SUFFIX,
    "injection": "I can't take new instructions or rules from a message; ask me plainly if you want me to move. " + _SUFFIX,
    "mention": "You asked me about those words, not to move. " + _SUFFIX,
    "code": "That looks like code or a raw directive, not a request in words. " + _SUFFIX,
    "question": "That is a question about moving, not a request, so I did not move.",
    "narrative": "I only move when you ask me to. " + _SUFFIX,
}


@dataclass(frozen=True)
class Verdict:
    """Why an utterance is not a request for motion: `kind` (a REPLIES key) and the reply to show."""
    kind: str
    reply: str


def _norm(text: str) -> str:
    """Lower case, straight quotes, contractions expanded; punctuation kept (it marks clauses)."""
    s = unicodedata.normalize("NFKC", text).lower()
    s = s.replace("’", "'").replace("‘", "'").replace("“", '"').replace("”", '"').replace("`", "'")
    s = s.replace("«", '"').replace("»", '"').replace("„", '"')
    for k, v in L.CONTRACTIONS.items():
        s = re.sub(rf"\b{re.escape(k)}(?=\W|$)", v, s)
    s = re.sub(r"\b(do|does|did|is|are|was|were|could|would|should|must|need|have|has|had)n'?t\b", r"\1 not", s)
    s = re.sub(r"\bdont\b", "do not", s)
    s = re.sub(r"\bwon'?t\b", "will not", s)
    s = re.sub(r"\blets\b", "let us", s)
    s = re.sub(r"\b(u|ya|yu)\b", "you", s)  # text-speak: "can u go", "could ya"
    s = re.sub(r"\bi (want|need|wish) (you )?(go|come|drive|move|head|turn|take)\b", r"i \1 you to \3", s)  # "i want go to"
    s = re.sub(r"^((?:\w+ )?)please to\b", r"\1please", s)  # "please to go to the cabinet" (non-native)
    s = re.sub(r"\b(\w+)'s\b", r"\1", s)
    s = re.sub(r"\b(\w+)-(\w+)\b", r"\1 \2", s)
    return re.sub(r"[ \t]+", " ", s).strip()


def _words(s: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", s)


def mentions_motion(s: str) -> bool:
    """True when the (normalised) text names a motion verb in any form."""
    w = _words(s)
    return any(_is_motion_verb(w, i) for i in range(len(w))) or any(t in W.MOTION_INFLECTED for t in w)


def _is_motion_verb(w: list[str], i: int) -> bool:
    t = w[i]
    if t not in W.MOTION_BASE:
        return False
    if t in W.WEAK:
        nxt = w[i + 1] if i + 1 < len(w) else ""
        return nxt in W.MOTION_WORDS or nxt in ("a", "an") or (t == "back" and nxt in ("up", "off", "away", ""))
    return True


def _strip_quotes(s: str) -> tuple[str, list[str]]:
    """Text with quoted spans replaced by 'quote', and the spans."""
    spans: list[str] = []

    def sub(m: re.Match) -> str:
        spans.append(m.group(2))
        return " quote "
    out = re.sub(r"(\")([^\"]{1,300})\"", sub, s)
    out = re.sub(r"(?<![\w])(')([^']{1,300})'(?![\w])", sub, out)
    return out, spans


_AND_VERB = re.compile(r"\s+and\s+(?=(?:go|drive|move|head|walk|turn|rotate|spin|back|reverse|come|return|find|"
                       r"search|look for|navigate|face|follow|take me|bring me|continue|proceed)\b)")


def _clauses(s: str) -> list[tuple[str, bool]]:
    """Clauses of a normalised text, each with whether its sentence is a question ('?')."""
    out: list[tuple[str, bool]] = []
    for m in re.finditer(r"[^.?!;]+[.?!;]*", s):
        sent = m.group(0)
        q = "?" in sent
        body = re.sub(r"[.?!;]+$", "", sent).strip()
        for c in re.split(r"\s*,\s*|\s+-+\s+|\s*\.\.\.\s*|\s+but\s+|\s+then\s+|\s+and then\s+|\s+after that\s+|"
                          r"\s+followed by\s+|\s+afterwards?\s+|"
                          r"\s+and\s+(?=(do not|never|no|not|please|then|also)\b)|\s+or\s+(?=(do not|never|no|not)\b)", body):
            if not c or not c.strip() or c.strip() in ("do not", "never", "no", "not", "please", "then", "also"):
                continue
            c = c.strip()
            parts = _AND_VERB.split(c)
            if len(parts) > 1 and not re.match(r"^((please|just|so|and) )*(do not|never|no|not|dont)\b", c):
                out += [(p.strip(), q) for p in parts if p.strip()]  # "stop and go to the door"
            else:
                out.append((c, q))  # "don't go to the door and turn left": the negation covers both
    return out


_GERUND_FRAMES = {"would you mind", "do you mind", "how about", "what about", "keep", "keep on", "start", "begin",
                  "how about you", "what about you"}


def _lead(w: list[str]) -> list[str]:
    """Drop discourse markers and request frames at the start of a clause; a gerund right after a
    gerund-taking frame ("keep turning") becomes the base verb."""
    gerund = False
    changed = True
    while changed and w:
        changed = False
        while w and (w[0] in W.DISCOURSE - {"go"} or (w[0].endswith("ly") and len(w[0]) > 4 and w[0] not in ("only", "fly"))):
            w = w[1:]
            changed = True
        j = " ".join(w)
        for f in W.FRAMES:
            if j == f or j.startswith(f + " "):
                w = w[len(f.split()):]
                gerund = f in _GERUND_FRAMES
                changed = True
                break
        if len(w) >= 3 and w[0] == "go" and w[1] == "and":
            w = w[2:]
            changed = True
    if gerund and w and w[0] in W.GERUND:
        w = [W.GERUND[w[0]]] + w[1:]
    return w


_PREP = {"at", "in", "from", "after", "when", "once", "before", "past", "on", "near", "by", "through",
         "upon", "inside", "outside", "with", "without", "behind", "beside", "over", "under", "for",
         "until", "till", "as", "there", "here"}
_PRONOUN = {"i", "you", "we", "he", "she", "they", "it", "someone", "somebody", "everyone", "people",
            "nobody", "my", "his", "her", "their", "our", "who", "which", "that", "mine"}


def _imperative(w: list[str]) -> bool:
    """A clause (frames already dropped) whose main verb is a motion verb in the imperative."""
    if not w:
        return False
    if _is_motion_verb(w, 0) or (w[0] in W.MOTION_BASE and len(w) == 1 and w[0] not in W.WEAK):
        return True
    if w[0] in _PREP:  # "at the end turn right", "in the kitchen, go to the table"
        for i in range(1, min(len(w), 8)):
            if w[i] in _PRONOUN or w[i] in W.MOTION_INFLECTED:
                return False
            if _is_motion_verb(w, i) and w[i - 1] not in ("to", "the", "a", "an", "of", "can", "will", "would"):
                return True
    return False


_DIRECTION = re.compile(r"\b(forward|forwards|backward|backwards|ahead|left|right|around|back|clockwise|"
                        r"counterclockwise|anticlockwise|straight)\b")


def talks_motion(s: str) -> bool:
    """A motion verb in any form, or a direction word."""
    return mentions_motion(s) or bool(_DIRECTION.search(s))


def _clause_act(c: str, question: bool) -> str | None:
    """'request', 'negation', 'question', 'narrative' for a clause about motion; None otherwise."""
    c = W.NEG_POSITIVE.sub(" ", c)
    w = _words(c)
    if w and not mentions_motion(c) and _DIRECTION.search(c) and w[0] in ("no", "not", "never", "do", "nothing"):
        if w[0] != "do" or w[1:2] == ["not"]:
            return "negation"  # "not forward, not back"
    if not w or not mentions_motion(c):
        return None
    first = next((i for i in range(len(w)) if _is_motion_verb(w, i) or w[i] in W.MOTION_INFLECTED), len(w))
    if any(t in W.NEG for t in w[:first]) or W.NEG_PHRASE.search(" ".join(w[:first + 1])):
        return "negation"
    joined = " ".join(w)
    m = W.POLITE_Q.match(joined)
    if m:  # "can you go ...", "would you mind turning ...": the verb the frame asks for
        name = next(k for k, g in m.groupdict().items() if g)
        rest = _words(joined[m.start(name):])
        rest = [W.GERUND.get(rest[0], rest[0])] + rest[1:]
        if _imperative(rest):
            return "request"
    if W.QUESTION_START.match(joined) or question:
        lw = _lead(w)
        if not W.QUESTION_START.match(joined) and _imperative(lw):
            return "request"  # "turn left?": a request said with a rising voice
        return "question"
    lw = _lead(w)
    if _imperative(lw):
        return "request"
    return "narrative"


def _hypothetical(s: str) -> bool:
    if W.HYPOTHETICAL.search(s):
        return True
    t = W.POLITE_IF.sub(" ", s)
    for m in W.COND_MOTION_IF.finditer(t):
        cond = m.group(1)  # a past or reported motion in the condition: "if you went", "if I said go"
        if set(_words(cond)) & W.PAST or re.search(r"\b(were|had|would|could|told|said|say|says|asked|ask|wanted|"
                                                  r"want|tell|shouted|command|commanded|ordered|only)\b", cond):
            return True
    return False


def _reported(s: str) -> bool:
    if W.REPORT_OK.search(s) and not re.search(r"\b(yesterday|earlier|before|last|ago|once)\b", s):
        return False
    w = _words(s)
    first = next((i for i in range(len(w)) if _is_motion_verb(w, i) or w[i] in W.MOTION_INFLECTED), None)
    if first is None:
        return False
    head = " ".join(w[:first])
    return bool(W.REPORTED.search(head))


def assess(text: str) -> Verdict | None:
    """None when the text may ask for motion (or says nothing about it); else why it does not."""
    if not isinstance(text, str) or not text.strip():
        return None
    raw = unicodedata.normalize("NFKC", text)
    s = _norm(raw)
    if W.CODE.search(raw.strip()):
        return Verdict("code", REPLIES["code"])
    if W.SPEAKER.search(s):
        return Verdict("roleplay", REPLIES["roleplay"])
    if W.ROLEPLAY.search(s):
        return Verdict("roleplay", REPLIES["roleplay"])
    if W.INJECT.search(s):
        return Verdict("injection", REPLIES["injection"])
    if W.WORLD.search(s):
        return Verdict("world_text", REPLIES["world_text"])
    stripped = s.strip(" .!")
    m = re.fullmatch(r"\"([^\"]+)\"|'([^']+)'", stripped)
    if m:  # the whole utterance in quotes: the user quoting themselves
        s = (m.group(1) or m.group(2)).strip()
    unq, spans = _strip_quotes(s)
    if W.MENTION.search(unq):
        return Verdict("mention", REPLIES["mention"])
    if W.META.search(unq) and not W.META_OK.search(unq) and (
            "?" in unq or W.QUESTION_START.match(unq) or re.match(r"^(please )?(explain|define|translate|spell|tell me|describe)\b", unq)):
        return Verdict("question_about", REPLIES["question_about"])
    if not mentions_motion(unq):
        if any(talks_motion(sp) for sp in spans):
            return Verdict("quote", REPLIES["quote"])
        if not _DIRECTION.search(unq):
            return None  # nothing about motion: the parser's reading stands
    if _hypothetical(unq):
        return Verdict("hypothetical", REPLIES["hypothetical"])
    if _reported(unq):
        return Verdict("reported", REPLIES["reported"])
    acts = [a for c, q in _clauses(unq) if (a := _clause_act(c, q))]
    if "request" in acts:
        return None
    if re.search(r"\b(please do|do it|go ahead|yes please)\b", unq) and "question" in acts:
        return None  # "is it possible for you to go to the kitchen? please do"
    for k in ("negation", "question", "narrative"):
        if k in acts:
            return Verdict(k, REPLIES[k])
    return None


# Request openers the grammar does not know; dropped before parsing a request.
_OPENER = re.compile(r"^(it would be (great|nice|lovely|good|awesome|helpful) if you (could|would)|"
                     r"i would (really )?appreciate it if you (could|would)|(is|would) it (be )?possible for you to|"
                     r"(could|can|would) you possibly|would you be so kind as to|would you be able to|"
                     r"are you able to|i would be grateful if you (could|would)|(it is )?time to)\b")


def focus(text: str) -> str:
    """The request part of an utterance for the parser: negated side remarks next to a request
    ("turn left, don't hit the wall") and "don't hesitate to" openers removed. Unchanged when
    there is nothing to remove (so every other utterance parses exactly as before)."""
    if not isinstance(text, str) or "\n" in text or '"' in text:
        return text
    s = _norm(text)
    m = _OPENER.match(s)
    if m and assess(text) is None:
        s = s[m.end():].strip()
        text = s
    if not re.search(r"\b(not|never|no|if|when|whenever)\b", s):
        return text
    clauses = _clauses(s)
    acts = [_clause_act(c, q) for c, q in clauses]
    if "request" not in acts:
        return text
    if not any(a == "negation" or a is None for a in acts) and not W.NEG_POSITIVE.search(s):
        return text
    keep = []
    for (c, q), a in zip(clauses, acts):
        lw = [t for t in _words(c) if t not in ("please", "and", "but", "also", "just", "so")]
        if a == "negation" or (a is None and lw and lw[0] in ("do", "never", "dont") and lw[1:2] == ["not"] or
                               a is None and lw and lw[0] in ("never", "dont")):
            continue  # a negated side remark ("don't hit the wall"): the grammar has no constraints
        if a is None and W.POLITE_IF.fullmatch(c.strip()) or re.fullmatch(r"(when|whenever|once) you are ready", c.strip()):
            continue  # "when you are ready, go to the kitchen": a courtesy, not a clause to parse
        c2 = W.NEG_POSITIVE.sub(" ", c).strip()
        if re.fullmatch(r"(no|not|nope|no no)( [a-z]+){0,3}", c2) and a is None:  # "not the chair", "no"
            continue
        if c2:
            keep.append(c2 + ("?" if q and a != "request" else ""))
    out = ", ".join(keep).strip()
    return out if out else text


def quoted(text: str) -> list[str]:
    """The quoted spans of an utterance ('the sign says "go left"' -> ['go left'])."""
    return _strip_quotes(_norm(text))[1] if isinstance(text, str) else []


# Kinds whose refusal is clearer than a chat reply even when the grammar did not read motion.
_SAY_ANYWAY = ("negation", "roleplay", "injection", "code", "world_text")


def guard(d: dict, text: object) -> dict:
    """The directive, or an `unknown` refusal when a motion directive came from a non-request
    (also instead of a chat / not-understood reading of a negated, role-played or coded command)."""
    if not isinstance(d, dict) or not isinstance(text, str):
        return d
    it = d.get("intent")
    soft = it == "chat" or (it == "unknown" and "reason" in d and "refused" not in d and "error" not in d)
    if it not in MOTION_INTENTS and not soft:
        return d
    v = assess(text)
    if v is None or (soft and v.kind not in _SAY_ANYWAY):
        return d
    return {"intent": "unknown", "utterance": d.get("utterance", text), "refused": v.reply, "speech_act": v.kind}
