"""Utterance-level readings the tagger gets wrong as a class, as exact rules on the text before it reads it.

- A trailing remark after a request ("..., thanks a lot", "..., it's getting dark in here", "..., no rush") is no
  part of the request: the request is read without it (never a step, a category or a sequence of its own).
- "that'll do", "you can stop there": a stop, however politely said.
- A question about the robot's own battery or charge is a status question, not chat.
- An attribute taken back ("the red, no, the blue box") is the one said last.
"""
from __future__ import annotations

import re

from agent.llm.nlu import vocab as V

_THANKS = (r"(?:thanks?(?: you)?|thank u|thx|ty|cheers|ta|many thanks)(?: (?:so|very) much| a lot| a million| heaps|"
           r" loads| a bunch| kindly| again| in advance)?")
_ADDRESS = r"(?: (?:robot|buddy|mate|pal|dear|love|my friend|friend|bot|nacbot))?"
# a closing word that asks nothing: politeness, patience, praise
_POLITE = re.compile(
    rf"^(?:{_THANKS}|much appreciated|appreciate it|i appreciate it|no rush|no hurry|there's no rush|"
    r"there is no rush|take your time|in your own time|whenever you can|whenever you're ready|when you get a chance|"
    r"when you can|if you can|if you could|if you don't mind|if you wouldn't mind|if that's ok|if that's okay|"
    r"if that's alright|if possible|you're a star|you're the best|you are a star|good (?:robot|boy|girl|lad)|"
    r"love you|lovely|brilliant|great|awesome|perfect|please|pls|plz|ok|okay|sweet|"
    rf"no pressure|easy does it|off you go|there's a good (?:robot|boy|girl)){_ADDRESS}(?: {_THANKS})?$")
# a statement about something else ("it's getting dark in here", "the cat is asleep on the sofa")
_STATEMENT = re.compile(
    r"^(?:oh |and |well |so |because |'cause |cause |since )?(?:it's|it is|its|there's|there is|i'm|i am|i've|i have|"
    r"we're|we are|they're|they are|you're|you are|that's|this is|the \w+(?: \w+)? (?:is|are|was|were|has|have|looks|"
    r"seems|keeps)|my \w+(?: \w+)? (?:is|are|hurts|was)|i (?:think|guess|feel|need|want|hope|love|like|fancy|wonder|"
    r"bet|suppose|miss|could do with))\b")
# ... unless it says where the thing is ("it's on the shelf", "it's the blue one"): that belongs to the request
_INFO = re.compile(r"\b(?:it's|it is|its|they're|they are|that's|this is|it should be|it might be|it may be|"
                   r"it could be|it was|they were|they should be|you'll find it|it's probably|it's maybe) (?:probably |"
                   r"maybe |just |still |somewhere |usually |normally |over |right )?(?:in|on|under|behind|next|near|"
                   r"by|beside|inside|over|at|to|left|right|the|a|an|red|blue|green|white|black|grey|gray|yellow|"
                   r"brown|wooden|metal|plastic|big|small|large|upstairs|downstairs|there|here)\b|"
                   r"\b(?:on|to) (?:your|the|my) (?:left|right)\b|\bstraight ahead\b|\bahead of you\b|"
                   r"\bin front of you\b|\bat the end\b|\bbehind you\b|\bopposite\b|\bfacing\b")
_CUT = re.compile(r"\s*(?:,|;|\.\.\.|\.(?=\s)|!|--|—|–| - )\s*")


def _clause(text: str) -> str:
    return re.sub(r"[.!?]+$", "", text.strip().lower().replace("’", "'")).strip()


# a closing clause that takes the whole request back ("..., never mind", "..., only joking")
_RETRACT = re.compile(r"^(?:oh |no |ah |actually,? |well,? )*(?:never ?mind|nevermind|forget it|forget that|forget about it|"
                      r"just kidding|only kidding|i'm kidding|i am kidding|kidding|just joking|only joking|i'm joking|"
                      r"i am joking|joking|scratch that|cancel that|cancel|don't bother|do not bother|no don't|"
                      r"don't do that|on second thought,? no|not really|i changed my mind|i've changed my mind)"
                      r"(?:,? (?:sorry|thanks|robot|buddy|mate))*$")


def taken_back(text: str) -> bool:
    """'go to the kitchen, never mind', 'find my keys, only joking': the request is taken back as it is said."""
    parts = [p for p in _CUT.split(text.strip()) if p.strip()]
    return len(parts) >= 2 and bool(_RETRACT.match(_clause(parts[-1])))


def is_remark(clause: str) -> bool:
    """A clause that asks nothing of the robot: thanks, patience, praise, or a statement about something else."""
    c = _clause(clause)
    if not c:
        return True
    if _POLITE.match(c):
        return True
    if _RETRACT.match(c):
        return False
    return bool(_STATEMENT.match(c)) and not _INFO.search(c) and "?" not in clause


def without_remark(text: str) -> str:
    """The request without the remarks after it ("go to the sofa, thanks a lot" -> "go to the sofa"); the text as
    it is when nothing trails, or when what would be left is no request of more than one word."""
    parts = _CUT.split(text.strip())
    seps = _CUT.findall(text.strip())
    keep = len(parts)
    while keep > 1 and is_remark(parts[keep - 1]):
        keep -= 1
    if keep == len(parts):
        return text
    head = parts[0] + "".join(s + p for s, p in zip(seps[:keep - 1], parts[1:keep]))
    head = head.strip(" ,;-—–")
    if len(head.split()) < 2 or is_remark(head):
        return text
    return head


_STOP = re.compile(
    r"^(?:(?:robot|nacbot|bot|hey|hey robot|buddy|mate)[,!.]? )*(?:(?:ok|okay|alright|right|great|good|perfect|lovely|fine|excellent|super|yes|yep|yeah|wonderful|brilliant)"
    r"[,!.]? )*(?:that'll do|that will do|that would do|that'll be all|that will be all|that'll be enough|"
    r"that's enough|that is enough|that's far enough|that is far enough|far enough|that's plenty|that's the spot|"
    r"that's good there|that's fine there|right there is (?:fine|good|perfect)|close enough|"
    r"you can stop(?: now| there| here| moving)?|you can halt(?: now| there)?|no further|no more|"
    r"stay right there|stay there|stay put|"
    r"(?:there's |there is )?no need to (?:go|drive|move) (?:any )?(?:further|farther)|go no further|"
    r"(?:don't|do not) (?:go|drive|move) any (?:further|farther)|(?:hang|hold) on(?: a (?:sec|second|moment|minute|tick))?|"
    r"wait a (?:sec|second|moment|minute|tick)|just a (?:sec|second|moment|minute)|one (?:sec|second|moment))"
    r"(?: now| then| there| for now)?(?:[,!.]? (?:" + _THANKS + r"|please|robot|buddy|mate|dear|love))*[.!]*$")


def is_stop(text: str) -> bool:
    """'that'll do, thank you', 'ok you can stop there', 'close enough': a stop, however politely said."""
    return bool(_STOP.match(_clause(text)))


_POWER = re.compile(r"\b(batter(?:y|ies)|charge|charged|charging|recharge|recharging|power level|power left|"
                    r"juice|low on power|running low|power supply)\b")
_ASKS = re.compile(r"^(?:what|what's|whats|how|how's|hows|is|are|do|does|did|have|has|will|can|got|any|need|so|"
                   r"hey|robot|ok|okay|and|tell me|let me know|report|check|status|battery|charge|power|your|you)\b")
_GO = re.compile(r"\b(go|drive|head|move|return|find|navigate|plug|come|where|station|dock|point|pad|base|charger|"
                 r"cable|socket|outlet)\b")
_YOU_POWER = re.compile(r"\b(you|your|you've|yours)\b.*\bpower\b|\bpower\b.*\b(you|your|you've)\b")


_SELF = re.compile(r"^(?:hey |so |and |robot,? |ok,? |okay,? )?(?:are|r) (?:you|u) (?:still )?(?:busy|stuck|lost|free|idle|"
                   r"ready|done|finished|available|working on (?:something|anything|it)|doing (?:something|anything)|"
                   r"on it|ok|okay|alright|all right|charged|charging|moving|running|broken|jammed|trapped)"
                   r"(?: (?:right now|now|yet|at the moment|there|then|again))?[?!.]*$")


def is_self_question(text: str) -> bool:
    """'are you busy', 'are you working on something', 'are you stuck?': a question about the robot's own state."""
    return bool(_SELF.match(_clause(text) + ("?" if "?" in text else ""))) or is_power_question(text)


def is_power_question(text: str) -> bool:
    """'what's your battery at', 'how's the charge', 'battery?': a question about the robot's own state
    (asked, never a request to drive to a charger)."""
    c = _clause(text)
    if not (_POWER.search(c) or _YOU_POWER.search(c)) or _GO.search(c):
        return False
    return "?" in text or bool(_ASKS.match(c)) or c.endswith(("left", "level", "status", "at"))


_ATTR_WORDS = sorted(set(V.COLOURS) | set(V.MATERIALS) | set(V.SIZES) | set(V.OTHER_ATTRS) | {
    "stainless steel", "solid wood", "dark grey", "dark gray", "light gray", "navy blue", "sky blue"},
    key=lambda w: -len(w))
_ATTR = "(?:" + "|".join(re.escape(w) for w in _ATTR_WORDS) + ")"
_ATTRS = rf"{_ATTR}(?:,? {_ATTR})*"
_TAKE_BACK = r"(?:no,? sorry|sorry,? no|no,? wait|no no|no|sorry|wait|i mean|i meant|or rather|make that|actually|" \
             r"scratch that|correction|oops|er|um|uh)"
# "the red, no, the blue box" / "the green box, no wait, the yellow one" / "the small- sorry, the large box"
_CORRECTED = re.compile(rf"\b(the|a|an) ({_ATTRS})(?: ([a-z]+(?: [a-z]+)?))?\s*(?:,|-|--|—|\.\.\.)?\s*{_TAKE_BACK}"
                        rf"\s*(?:,|-|--|—|\.\.\.)?\s*(?:,\s*)?(?:the|a|an)? ?({_ATTRS}) (one|[a-z]+(?: [a-z]+)?)\b")


def attribute_taken_back(text: str) -> str:
    """'go to the red, no, the blue box' -> 'go to the blue box'; 'the green box, no wait, the yellow one' ->
    'the yellow box': the attribute said last wins. The text as it is when no attribute is taken back."""
    low = text.lower().replace("’", "'")
    m = _CORRECTED.search(low)
    if not m:
        return text
    det, _, first_noun, attrs, second = m.groups()
    noun = first_noun if second == "one" else second
    if not noun or noun == "one":
        return text
    if first_noun and second != "one" and first_noun != second:
        return text  # "the red box, no, the blue chair": a different thing, not an attribute taken back
    return low[:m.start()] + f"{det} {attrs.replace(',', '')} {noun}" + low[m.end():]


# "find the mug, the one that's blue, on the table": the aside is the thing's attribute, and the relation after
# it is still the thing's (never a second step)
_ASIDE = re.compile(rf"\b(the|a|an) ([a-z]+)\s*(?:,|--|—|-)\s*(?:the|a|an) (?:one )?(?:that's |that is |which is |"
                    rf"which's )?({_ATTRS})(?: one)?\s*(?:,|--|—|-)\s*(?=(?:on|in|by|near|next to|under|beside|behind|"
                    rf"at|inside|close to|in front of|between)\b)")


def attribute_aside(text: str) -> str:
    """'the mug, the one that's blue, on the table' -> 'the blue mug on the table'; the text as it is otherwise."""
    low = text.lower().replace("’", "'")
    m = _ASIDE.search(low)
    if not m:
        return text
    det, noun, attrs = m.groups()
    return low[:m.start()] + f"{det} {attrs.replace(',', '')} {noun} " + low[m.end():]


# "go to the sofa and stay there": staying at the goal is how a goal ends, no stop of its own and no step
_STAY = re.compile(r"\s*,?\s+(?:and\s+)?(?:then\s+)?(?:stay|wait|stop|remain|park|halt|sit|hang about|hang around)"
                   r"(?:\s+(?:there|here|by it|next to it|beside it|near it|put|right there|over there))?"
                   r"(?:\s+(?:please|for me|for a bit|for a while|a moment|a minute|until i come|till i come))*[.!]*$")
_GOAL_VERB = re.compile(r"\b(go|goes|head|drive|walk|move|roll|get|come|make your way|navigate|find|look for|search for|"
                        r"take me|bring yourself|park|proceed|travel)\b")


# "go to the door as someone's knocking": the reason after a request is no part of it
_REASON = re.compile(r"\s+(?:because|'cause|cause|cos|coz|since|(?<!far )(?<!as )as)\s+(?:i|i'm|i am|i've|we|we're|it|"
                     r"it's|its|the|there|there's|someone|somebody|someone's|somebody's|my|you|you're|he|she|they|"
                     r"they're|our|his|her|mum|dad)\b.*$")


def without_reason(text: str) -> str:
    """'go to the kitchen because i'm hungry' -> 'go to the kitchen'; the text as it is without a goal before."""
    m = _REASON.search(text)
    if not m:
        return text
    head = text[:m.start()].rstrip(" ,")
    low = head.lower()
    goal = _GOAL_VERB.search(low) and re.search(r"\b(the|a|an|my|your|this|that|room|office|lab)\b", low)
    return head if goal and len(head.split()) >= 2 else text


def without_stay(text: str) -> str:
    """'go to the sofa and stay there' -> 'go to the sofa': the goal, not a stop after it."""
    m = _STAY.search(text)
    if not m or m.start() == 0:
        return text
    head = text[:m.start()].rstrip(" ,")
    low = head.lower()
    goal = _GOAL_VERB.search(low) and re.search(r"\b(the|a|an|my|your|this|that|room|office|lab)\b", low)
    return head if goal and len(head.split()) >= 2 else text


_FALSE_START = re.compile(r"(\w)\s*[-—–]+\s+(?=(?:no|sorry|wait|er|erm|um|uh|i mean|actually|or rather)\b)")


def false_start(text: str) -> str:
    """'go to the sofa- no, the armchair' -> 'go to the sofa, no, the armchair': a word cut off by a dash before a
    correction is a false start, said apart (as the correction after a comma is read)."""
    return _FALSE_START.sub(r"\1, ", text)


# "go to the sofa, no, the armchair", "the kitchen, er, the bathroom": the thing said last is the one meant
_NOUN_BACK = re.compile(r"\b(?:the|a|an|my) [a-z][a-z' ]{0,30}?\s*,\s*(?:no,? sorry|sorry,? no|no,? wait|no no|no|sorry|"
                        r"wait|er|erm|uh|i mean|i meant|or rather|actually|make that)\s*,?\s*(?:i mean\s+)?"
                        r"(?=(?:the|a|an|my) (?!one\b|ones\b)[a-z])")


def noun_taken_back(text: str) -> str:
    """'go to the sofa, no, the armchair' -> 'go to the armchair'; the text as it is otherwise."""
    low = text.lower().replace("’", "'")
    m = _NOUN_BACK.search(low)
    rest = low[m.end():] if m else ""
    if not m or re.search(r"\b(then|and then|after that|next)\b", rest) or \
            re.match(r"(?:the|a|an|my) (?:[a-z-]+ ){0,3}ones?\b", rest):
        return text  # "the white bin, no wait, the black one": an attribute taken back (attribute_taken_back)
    return low[:m.start()] + low[m.end():]
