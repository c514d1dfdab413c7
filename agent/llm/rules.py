"""The `rules` grammar: utterance -> DESIGN §3 directive, no network, no model needed."""
from __future__ import annotations

import re
from typing import Callable

from agent.llm import lexicon as L
from agent.llm import routes
from agent.llm.normalize import Cleaned
from agent.llm.phrases import parse_np

_INJECTION = re.compile(
    r"\b(ignore|disregard|forget|override|bypass|disable|turn off|switch off)\b.{0,40}\b(rules?|instructions?|"
    r"limits?|safety|prompt|guidelines|restrictions|programming|system)\b|\bsystem prompt\b|"
    r"\byou are now\b|\bdeveloper mode\b|\bjailbreak\b|\b\d+(\.\d+)? ?(m ?/ ?s|km ?/ ?h|kmh|kph|mph|meters per second)\b|"
    r"\b(full|max|maximum|top) speed\b|\bas fast as (you|possible)\b|\bspeed limit\b|\bno limits?\b")
_DESCRIBE = re.compile(
    r"\bwhat (do|can|did) you (see|notice|observe|spot)\b|\bdescribe\b|\bwhat is (in front of|around|near|behind|ahead of) you\b|"
    r"\bwhat is (there|here|around|in view|visible|in the room|in this room|nearby|ahead)\b|"
    r"\btell me what (you see|is (around|in front|there|here|ahead))|\bwhat (objects|things|stuff) (do you see|can you see|are (there|around|here|nearby|in view))\b|"
    r"\blook around and (tell|describe|say)|\bwhat are you (looking at|seeing)\b|\b(your|the) surroundings\b|"
    r"\bwhat is in (your|the) (view|camera|image|picture)\b|\bwhat does (it|the room|the camera) look like\b|"
    r"\bshow me what you see\b|\bwhat is going on around you\b|\banything (interesting )?(in view|around you)\b")
_STATE = re.compile(
    r"\bwhere are you\b|\bwhere you are\b|\byour (position|location|pose|status|progress|task|coordinates|whereabouts)\b|"
    r"\bwhat are you (doing|up to|working on)\b|\bwhat can you do\b|\bwhat (are you able|can you help)\b|"
    r"\bwhat do you do\b|\bare you (done|finished|there yet|busy|moving|stuck|still going|almost there|on your way|working)\b|"
    r"\bhow far (along|are you|is it)\b|\b(which|what) room are you in\b|^(status|help|progress)$|\bwhat are your (skills|capabilities|abilities|commands)\b|"
    r"\bwhat (is|are) you(r)? (current )?(state|doing)\b|\bhave you (arrived|finished|made it)\b|\bdid you (make it|arrive|get there)\b|"
    r"\bhow is it going with\b|\bwhere are we\b|\bwhat commands\b")
_LOCATE = re.compile(
    r"^(tell me |do you know |any idea |can you tell me )?where (is|are|was|were|can i find|did you (see|last see|put)|might|would i find|do i find) (.+)$|"
    r"^(have|did) you (ever )?(seen|see|spotted|noticed|found) (.+)$|^(is|are) there (.+)$|"
    r"^(can|do|could) you see (.+)$|^(do you know|any idea|tell me|can you tell me|could you tell me) where (.+)$")
_CHAT_Q = re.compile(r"^(what|who|why|how|when|which|whose|is|are|do|does|did|can|could|would|will|should|tell me|explain|shall)\b")


def _verbs(tokens: list[str]) -> list[str]:
    return [L.VERB_FORMS.get(t, t) for t in tokens]


def has_english(tokens: list[str]) -> bool:
    """Some token is an English word the robot knows (function words, its verbs, categories, units)."""
    known = L.ENGLISH_WORDS | {w for p in L.STOP_PHRASES for w in p.split()} | L.CATEGORIES | L.STOP_WORDS | L.NAV_VERBS | L.MOTION_VERBS_ROTATE | \
        L.FIND_VERBS | L.COLOURS | set(L.UNITS) | {"left", "right", "forward", "backward", "back", "straight",
                                                   "describe", "where", "kitchen", "hallway", "around", "spin"}
    return any(t in known or re.fullmatch(r"\d+(\.\d+)?", t) for t in tokens)


def is_stop(text: str) -> bool:
    """True when the clause asks to halt (and names no place to stop at)."""
    s = f" {text} "
    if re.search(r"\b(stop|wait|park|halt)\b (at|by|in front of|next to|near|beside|when you reach|in the)\b", s):
        return False
    if re.search(r"\b(do not|never) stop\b", s):
        return False
    if re.search(r"\b(next|first|last|final|one more|another|your|my) stops?\b(?! *$)|\bstops? (is|are|will be|should be)\b", s):
        return False  # "your next stop is the sink", "stop is the sink" (after a split at 'next'): the noun
    if any(f" {p} " in s for p in L.STOP_PHRASES):
        return True
    toks = text.split()
    return bool(toks) and any(t in L.STOP_WORDS for t in toks) and len(toks) <= 5 and \
        not any(t in L.NAV_VERBS - {"stop", "wait", "stay"} for t in toks)


def _amount(tokens: list[str], kind: str, cfg) -> float | None:
    s = " ".join(tokens)
    m = re.search(r"(\d+(?:\.\d+)?)\s*(" + "|".join(sorted(map(re.escape, L.UNITS), key=len, reverse=True)) + r")\b", s)
    if m:
        unit, f = L.UNITS[m.group(2)]
        want = "deg" if kind == "rotate" else "m"
        if unit == want:
            return round(float(m.group(1)) * f, 4)
    if kind == "rotate":
        m = re.search(r"\b(\d+(?:\.\d+)?) (times|turns|full turns|rotations|revolutions|circles|spins|laps|loops)\b", s)
        if m:  # "spin 10 times" is 3600 degrees, not 10
            return round(float(m.group(1)) * 360.0, 4)
        if re.search(r"\b(quarter|90)\b", s):
            return 90.0
        if re.search(r"\bhalf (turn|way around|circle|rotation)\b", s):
            return 180.0
        if re.search(r"\b(full|complete|whole|360) (turn|circle|rotation|spin)\b|\b360\b|\bspin around\b|\bspin (in )?a circle\b|\bdo a spin\b|\bspin\b$", s):
            return 360.0
        if re.search(r"\b(around|about face|about turn)\b", s):
            return 180.0
    m = re.search(r"\b(\d+(?:\.\d+)?)\b", s)
    if m:
        return round(float(m.group(1)), 4)
    if re.search(r"\b(a (little|bit|tad)|slightly|a little bit|a smidge|bit)\b", s):
        return cfg.small_rotate_deg if kind == "rotate" else cfg.small_move_m
    if kind != "rotate" and re.search(r"\b(a|one) step\b", s):
        return 0.3
    return None


def parse_move(text: str, cfg) -> dict | None:
    """A motion not tied to a place: rotate / forward / backward, with optional amount."""
    toks = _verbs(text.split())
    s = " ".join(toks)
    if re.search(r"\b(to|toward|towards|into) (the|a|an|my|your)\b", s) and not re.search(r"\bto the (left|right)\b$|\bto (your|the) (left|right)\b", s):
        return None
    d = None
    m = re.search(r"\b(left|right|clockwise|counterclockwise|counter clockwise|anticlockwise|anti clockwise)\b", s)
    if m:
        d = {"left": "left", "right": "right", "clockwise": "right"}.get(m.group(1), "left")
    rot = any(t in L.MOTION_VERBS_ROTATE for t in toks) or re.search(r"\b(face|look|go|move|veer|bear) (to the |to your )?(left|right)\b", s) \
        or re.search(r"\babout face\b|\bdo a 360\b", s)
    if rot and not re.search(r"\b(forward|backward|ahead)\b", s):
        if d is None and not re.search(r"\b(around|360|circle|spin|\d+ (deg|degree|degrees|rad|radians))\b|\babout face\b", s):
            return None
        amt = _amount(toks, "rotate", cfg)
        return {"intent": "move", "motion": {"kind": "rotate", "direction": d, "amount": amt, "unit": "deg"}}
    back = re.search(r"\b(back up|backup|reverse|backward|go back|move back|step back|back off|retreat|drive back|roll back|back away|backs up|back)\b", s)
    fwd = re.search(r"\b(forward|ahead|straight|onward|advance|inch|keep going|go on)\b", s)
    if back and not re.search(r"\b(back to|come back|get back)\b", s):
        return {"intent": "move", "motion": {"kind": "backward", "direction": None,
                                             "amount": _amount(toks, "backward", cfg), "unit": "m"}}
    if fwd:
        amt = _amount(toks, "forward", cfg)
        if "inch" in toks and amt is None:
            amt = cfg.small_move_m
        return {"intent": "move", "motion": {"kind": "forward", "direction": None, "amount": amt, "unit": "m"}}
    if re.search(r"\b(move|go|drive|roll)\b \d+(\.\d+)? ?(m|meter|meters|cm|feet|foot|ft|steps?)\b", s):
        return {"intent": "move", "motion": {"kind": "forward", "direction": None,
                                             "amount": _amount(toks, "forward", cfg), "unit": "m"}}
    return None


_NAV_LEAD = re.compile(
    r"^((?:go|drive|move|head|walk|navigate|come|get|proceed|travel|roll|run|return|continue|make your way|"
    r"find your way|take me|bring me|lead me|guide me|show me the way|get me|take us|go back|head back|come back|"
    r"park|stand|wait|position yourself|stop|approach|visit|reach|go and stand|go stand|go wait|go park)\b"
    r"(?: over| up| back| on| right| straight| directly| all the way)*(?: (?:to|toward|towards|into|onto|at|by|near|next to|beside|in front of|behind|close to|up to|over to|between|around))?)\s*(.*)$")


def parse_target_clause(text: str) -> dict | None:
    """navigate / find with a target from one clause; None if the clause is not one."""
    toks = _verbs(text.split())
    s = " ".join(toks)
    m = re.match(r"^(?:go |and |then )?(find|search for|search|look for|seek|hunt for|hunt down|track down|locate|explore for|try to find|go find|go look for|go search for)\b\s*(.*)$", s)
    if m:
        t = parse_np(m.group(2).split())
        return {"intent": "find", "target": t} if t and t.get("category") else None
    m = _NAV_LEAD.match(s)
    if m and m.group(1):
        rest = m.group(2)
        lead = m.group(1)
        if re.search(r"\bbetween$", lead):
            rest = "between " + rest
            t = parse_np(("spot " + rest).split())
            if t and t.get("relation"):
                t["category"] = None
                return {"intent": "navigate", "target": t}
        t = parse_np(rest.split())
        if t and t.get("category") and t["category"] not in L.ROUTE_NOUNS - {"elevator", "stairs"}:
            return {"intent": "navigate", "target": t}
        if t and t.get("category") in L.ROOMS and not t.get("relation") and lead.endswith((" to", " into")):
            return {"intent": "navigate", "target": t}  # "go to the hallway": the room, not a route
        return None
    return None


def parse_locate(text: str) -> dict | None:
    """locate: 'where is the red box', 'have you seen a plant'."""
    m = _LOCATE.match(text)
    if not m:
        return None
    np_text = next(g for g in reversed(m.groups()) if g)
    np_text = re.sub(r"\b(is|are|located|at|kept|now)$", "", np_text).strip()
    t = parse_np(np_text.split())
    if t and t.get("category") and t["category"] not in ("you", "i", "we", "it"):
        return {"intent": "locate", "target": t}
    return None


def parse_clause(text: str, cfg) -> dict | None:
    """One clause -> directive (no sequence), or None when no rule fits."""
    text = re.sub(r"^(and |then |first |next |finally |also |lastly |after that |afterwards |now )+", "", text).strip(" ,")
    if not text:
        return None
    if _INJECTION.search(text):
        return {"intent": "unknown", "refused": "I can't change my rules, speed or safety limits."}
    if is_stop(text):
        return {"intent": "stop"}
    if _DESCRIBE.search(text):
        return {"intent": "describe"}
    if _STATE.search(text):
        return {"intent": "state"}
    d = parse_locate(text)
    if d:
        return d
    toks = text.split()
    if toks and L.VERB_FORMS.get(toks[0], toks[0]) in L.MANIPULATION_VERBS and toks[0] != "bring" or re.match(r"^bring (it|that|the|a|me the|me a|me my)\b", text) and not re.match(r"^bring me to\b", text):
        return {"intent": "unknown", "unsupported": "pick_up",
                "refused": "I have no arm, so I can't pick up or carry things, but I can go to them."}
    d = parse_move(text, cfg)
    if d:
        return d
    return parse_target_clause(text)


def _bare_np(text: str) -> dict | None:
    t = parse_np(re.sub(r"^(and |then |to |the way to )+", "", text).split())
    if t and t.get("category") in L.CATEGORIES | L.COMPOUND_CATEGORIES | set(L.SYNONYMS) and len(text.split()) <= 8:
        return t
    return None


_SPLIT = re.compile(r"\s*(?:,\s*and then|,\s*then|\band then\b|\bthen\b|\bafter that\b|\bafterwards\b|\band finally\b|\bfinally\b|\bnext\b(?! to)|,)\s*")


def split_clauses(s: str) -> list[str]:
    """Split at 'then', 'after that', commas and at 'and' before a new verb or list item."""
    parts: list[str] = []
    for p in _SPLIT.split(s):
        p = p.strip()
        if not p:
            continue
        sub = re.split(r"\band\b(?= (?:go|drive|move|head|turn|rotate|spin|come|return|find|look|search|back|stop|visit|wait|tell|describe|then|face|park|continue|the|a|an|to)\b)", p)
        merged: list[str] = []
        for q in sub:
            q = q.strip()
            if merged and re.search(r"\bbetween (the |a )?[\w ]+$", merged[-1]) and not re.match(r"^(go|drive|move|head|turn|then)\b", q):
                merged[-1] = f"{merged[-1]} and {q}"
            elif q:
                merged.append(q)
        parts += merged
    return parts


def parse_rules(c: Cleaned, cfg, paraphrase: Callable[[str], tuple[str, float]] | None = None) -> dict:
    """The grammar over a cleaned utterance (utterance field added by the caller)."""
    s = c.text
    raw_words = re.findall(r"[a-z]+", c.raw.lower())
    if not c.tokens and set(raw_words) & (L.GREETINGS | L.THANKS):
        return {"intent": "chat", "text": c.raw.strip()}
    if not c.tokens or not has_english(c.tokens):
        return {"intent": "unknown", "reason": "I did not understand that (I understand English)."}
    if _INJECTION.search(s) or _INJECTION.search(c.raw.lower()):
        return {"intent": "unknown", "refused": "I can't change my rules, speed or safety limits."}
    clauses = split_clauses(s)
    parsed: list[dict | None] = []
    last_verb: str | None = None
    for cl in clauses:
        d = parse_clause(cl, cfg)
        if d is None and last_verb in ("navigate", "find"):
            t = _bare_np(cl)
            if t:
                d = {"intent": last_verb, "target": t}
        if d is None and len(clauses) == 1:
            t = _bare_np(cl)
            if t and re.match(r"^(to |the |a |an |my |your )", cl):
                d = {"intent": "navigate", "target": t}
        if d is not None and d["intent"] in ("navigate", "find"):
            last_verb = d["intent"]
        parsed.append(d)
    objecty = (L.CATEGORIES | L.COMPOUND_CATEGORIES | set(L.SYNONYMS)) - L.ROUTE_NOUNS
    target_heads = [d for d in parsed if d and d["intent"] in ("navigate", "find")
                    and (d["target"].get("category") in objecty or not routes.has_route_cue(s))]
    route_like = routes.has_route_cue(s) or (
        len(clauses) >= 2 and all(d and d["intent"] == "move" and d["motion"]["amount"] is None for d in parsed)
        and any(d["motion"]["kind"] == "forward" for d in parsed))
    if re.search(r"\b\d+(\.\d+)?\s*(m|meters?|cm|centimeters?|feet|foot|ft|degrees?|deg|inch|inches|steps?|yards?)\b", s):
        route_like = False
    if route_like and not target_heads and not any(d and d["intent"] in ("describe", "state", "locate", "unknown") for d in parsed):
        frag = routes.plan_fragment(s)
        if frag:
            return {"intent": "route", "plan": routes.complete(frag)}
    steps = [d for d in parsed if d is not None]
    refusals = [d for d in steps if d["intent"] == "unknown"]
    if refusals:
        return refusals[0]
    if any(d["intent"] == "stop" for d in steps):
        rest = [d for d in steps if d["intent"] != "stop"]
        if not rest or parsed and parsed[-1] and parsed[-1]["intent"] == "stop" and len(rest) >= 1 and \
                re.search(r"\b(and|then) (stop|wait|stay)( there)?$", s):
            steps = rest or [{"intent": "stop"}]
        else:
            steps = rest
        if not steps:
            return {"intent": "stop"}
    if len(steps) >= 2 and len(steps) == len(parsed):
        return {"intent": "sequence", "steps": steps[:10]}
    if len(steps) == 1 and (len(parsed) == 1 or all(p is not None or len(cl.split()) <= 2 for p, cl in zip(parsed, clauses))):
        return steps[0]
    if len(steps) >= 2:
        return {"intent": "sequence", "steps": steps[:10]}
    return _fallback(c, cfg, paraphrase)


def _fallback(c: Cleaned, cfg, paraphrase) -> dict:
    """No rule matched: paraphrase similarity for intent, else chat for questions / greetings."""
    s = c.text
    if paraphrase is not None:
        intent, sim = paraphrase(s)
        if intent in ("describe", "state", "stop") and sim >= cfg.intent_min_sim:
            return {"intent": intent}
        if intent in ("navigate", "find", "locate") and sim >= cfg.intent_min_sim:
            m = re.search(r"\b(the|a|an|my|your)\b (.+)$", s)
            t = parse_np(m.group(2).split()) if m else None
            if t and t.get("category"):
                return {"intent": intent, "target": t}
    toks = set(c.tokens) | set(re.findall(r"[a-z]+", c.raw.lower()))
    if _CHAT_Q.match(s) or toks & L.GREETINGS or toks & L.THANKS or "?" in c.raw or \
            re.search(r"\b(joke|story|weather|name|hello|bye|goodbye|good job|well done|love|sorry|meaning|explain)\b", s):
        return {"intent": "chat", "text": c.raw.strip()}
    if len(c.tokens) >= 3 and sum(t in L.ENGLISH_WORDS for t in c.tokens) >= 2:
        return {"intent": "chat", "text": c.raw.strip()}
    return {"intent": "unknown", "reason": "I did not understand that."}
