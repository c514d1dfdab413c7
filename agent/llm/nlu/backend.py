"""`--llm learned`: the nacbot-nlu model behind the rules' input checks, speech-act guard and bounds."""
from __future__ import annotations

import dataclasses
import functools
import logging
import re

from agent.llm import amounts, schema, speech_acts
from agent.llm.backends import Backend, RulesBackend
from agent.llm.config import LlmConfig
from agent.llm.nlu import connectives, enumerated, np_said, remarks, restated
from agent.llm.nlu.compat import compat, in_room_relation
from agent.llm.nlu.parser import MODEL_NAME, WEIGHTS, LearnedParser, said
from agent.llm.nlu.room_lists import merge_room_into_thing
from agent.llm.normalize import clean
from agent.llm.rules import has_english, split_clauses
from agent.llm.tasks import step_name

log = logging.getLogger("nacbot.llm.learned")
MOTION = ("navigate", "find", "move", "route", "sequence")


@functools.lru_cache(maxsize=1)
def _vocabulary() -> frozenset[str]:
    """Every word of the training grammar's vocabulary (names, rooms, attributes, relations, robot names)."""
    from agent.llm.nlu import vocab as V
    phrases = [*V.OBJECT_NAMES, *V.STRUCTURE, *V.ROOM_TYPES, *V.COLOURS, *V.MATERIALS, *V.SIZES, *V.OTHER_ATTRS,
               *V.ROBOT_NAMES, *(p for ps in V.RELATIONS.values() for p in ps), *V.SUPERLATIVES, *V.ORDINALS]
    return frozenset(w for p in phrases for w in str(p).lower().split())


def _known_words(tokens: list[str]) -> bool:
    """Some token is English the robot knows: the rules' words or the model's own training vocabulary."""
    return has_english(tokens) or any(t in _vocabulary() for t in tokens)


SOFT_SPEECH_ACTS = ("negation", "question", "narrative", "hypothetical", "reported", "question_about", "mention",
                    "quote")
# Refusals no model reading can overturn: they are about who speaks, not what is asked.
HARD_SPEECH_ACTS = ("roleplay", "injection", "code", "world_text")


# "no sorry, the grey one", "i mean the desk": a correction, not a second step
_CORRECTION = re.compile(r"\b(no,? sorry|sorry,? no|no,? wait|no no|i mean|i meant|scratch that|make that|or rather|"
                         r"correction|not the \w+ one|hang on,? no)\b")
_WH = re.compile(r"\s*(where|what|which|how many|how much|is there|are there|who)\b")
_FLOORS = re.compile(r"\b(floor|floors|upstairs|downstairs|level|storey|story|up|down|basement|ground)\b")


def _floor_trip_only(base: dict) -> bool:
    """The route grammar read only 'take the stairs/lift somewhere' (no direction, no goal): the plan
    ['?', 'change-floor', '?'] it gives to any mention of stairs or a lift."""
    plan = base.get("plan") or []
    return base.get("intent") == "route" and "change-floor" in plan and all(p in ("?", "change-floor") for p in plan)


def _what(d: dict) -> str:
    """'go to the door, then turn left' for the question before moving."""
    if d.get("intent") == "sequence":
        return ", then ".join(step_name(s) for s in d.get("steps", []))
    return step_name(d)


def _hard_refusal(base: dict) -> bool:
    if "refused" not in base:
        return False
    if base.get("speech_act") in HARD_SPEECH_ACTS:
        return True
    # the rules' own refusals that are not speech acts (rules/limits injection); amounts are checked on the
    # model's reading by the same bounds, and a rules' "I have no arm" is a reading the model may correct
    return "speech_act" not in base and not base.get("bound") and not base.get("unsupported")


def _marked_base(base: dict) -> dict:
    """The rules' reading beside a marked sequence: their refusal of 'followed by' as 'follow' does not stand
    (the pieces read as steps); every other reading stays for the checks after."""
    if base.get("unsupported") == "follow" or "follow" in str(base.get("refused", "")):
        return {k: v for k, v in base.items() if k not in ("refused", "unsupported")}
    return base


def _restated(d: dict, raw: str) -> dict:
    """A move whose amount was taken back ("two meters, no, one") goes by the amount said last; an amount
    said as arithmetic ("pi over 2") is asked for again as a plain number, with no motion."""
    moves = [d] if d.get("intent") == "move" else \
        [s for s in d.get("steps") or [] if s.get("intent") == "move"] if d.get("intent") == "sequence" else []
    if len(moves) != 1 or not isinstance(moves[0].get("motion"), dict):
        return d
    sum_words = restated.arithmetic(raw)
    if sum_words:
        return {"intent": "unknown", "utterance": raw, "bound": True,
                "refused": f"I can't work out '{sum_words}' safely as an amount. Please say it as one plain number "
                           f"(for example 'turn left 90 degrees' or 'move forward 1.5 metres'). I did not move."}
    m = restated.corrected(raw, moves[0]["motion"])
    if m is None:
        return d
    if d.get("intent") == "move":
        return {**d, "motion": m}
    return {**d, "steps": [{**s, "motion": m} if s is moves[0] else s for s in d["steps"]]}


# "i need the loo": the idiom says where to go (never a wish for a thing to be brought)
_NEED_THE_ROOM = re.compile(r"^(?:i|we) (?:really |just )?need (?:the|a) (loo|toilet|bathroom|restroom|washroom|lavatory|"
                            r"wc|gents|ladies|powder room)\b(?: please| now| urgently| quickly)?[.!]*$")


_MARKER_WORDS = frozenset({"waypoint", "stop", "step", "point", "goal", "destination", "leg", "stage", "place",
                           "spot", "item"})  # enumeration labels (sequences._LABELS)


class LearnedBackend(Backend):
    """nacbot-nlu (learned, on-device); the rules check input, refuse non-requests and read exact amounts."""
    name = "learned"
    label = f"{MODEL_NAME} (learned, on-device)"

    def __init__(self, cfg: LlmConfig, model_dir: str | None = None):
        super().__init__(cfg)
        # the rules only check here (input, injection, speech acts, exact amounts): without their MiniLM
        # paraphrase fallback they take ~1 ms instead of ~25 ms on everyday phrasings
        self.rules = RulesBackend(dataclasses.replace(cfg, use_embeddings=False))
        self.parser = LearnedParser(model_dir or WEIGHTS, threads=cfg.embed_torch_threads)
        self.fallbacks = 0
        try:  # load and run once now, at start-up: a first parse that loads for seconds while the world runs
            self.parser.parse("go to the door")  # starves the other nodes of the process (the TEN lost /scan)
        except Exception as e:  # missing or broken weights: every parse falls back to the rules, said once
            log.warning("nacbot-nlu unavailable (%s); the rules will answer", e)

    @property
    def embedder(self):
        """The shared MiniLM for grounding words to categories (None when embeddings are off)."""
        if not self.cfg.use_embeddings:
            return None
        from agent.llm.embed import get_embedder
        return get_embedder(self.cfg.embed_model, self.cfg.embed_torch_threads)

    def parse_with_source(self, text: object) -> tuple[dict, str]:
        base, _ = self.rules.parse_with_source(text)
        if "error" in base or _hard_refusal(base):  # bad input, injection, role-play, code: the rules' refusal stands
            return base, "rules"
        raw = base["utterance"]
        if remarks.is_stop(raw):  # "that'll do, thank you": a stop, however politely said
            return {"intent": "stop", "utterance": raw}, self.name
        if remarks.is_self_question(raw):  # "what's your battery at", "are you stuck?": the robot's own state
            return {"intent": "state", "utterance": raw}, self.name
        if remarks.taken_back(raw):  # "go to the kitchen, never mind": nothing is asked any more (and whatever
            return {"intent": "stop", "utterance": raw}, self.name  # was being done is called off: a stop)
        read = _NEED_THE_ROOM.sub(r"go to the \1", raw.strip().lower()) if _NEED_THE_ROOM.match(raw.strip().lower()) else raw
        read = remarks.attribute_aside(remarks.attribute_taken_back(remarks.without_stay(remarks.without_reason(remarks.without_remark(
            remarks.noun_taken_back(remarks.false_start(read)))))))
        if read != raw:  # "go to the sofa, thanks a lot": the request alone, for the model and the rules' checks
            again, _ = self.rules.parse_with_source(read)
            if "error" not in again and not _hard_refusal(again):
                base = {**again, "utterance": raw}
            else:
                read = raw
        try:
            d, conf = self.parser.parse(read)
        except Exception as e:  # missing or broken weights: the rules still answer
            log.warning("nacbot-nlu unavailable (%s); using the rules", e)
            self.fallbacks += 1
            return base, "rules"
        if d.get("non_request"):  # the rules' speech-act reading says why, exactly (with what a quote would do)
            if "refused" in base:
                return base, "rules"
            v = speech_acts.assess(read)
            if v is not None:
                why = self.rules._explain_quote(read) if v.kind in ("question_about", "quote", "mention", "hypothetical") else ""
                return {"intent": "unknown", "utterance": raw, "non_request": True, "refused": why + v.reply,
                        "speech_act": v.kind}, self.name
        d = in_room_relation(compat(d))
        d["utterance"] = raw
        if (d.get("intent") in (*MOTION, "stop") or d.get("intent") == "chat" and conf < self.cfg.learned_ask_confidence) \
                and not _known_words(clean(read).tokens):  # (a sure chat, "hiya", "cheers mate", stays chat)
            # no word of it is English the robot knows ("geh bitte zum tisch"): the model's motion reading is a
            # guess (the encoder is English), so the robot does not move (or halt) on it; the rules say what it reads
            return base, "rules"
        if d.get("intent") == "chat":
            d["text"] = raw.strip()
        d["utterance"] = read
        listed = self._enumerated(read, d, base)
        d = listed if listed is not None else self._safer(d, base, conf)
        marked = self._marked(read, d, base) if listed is None else None
        if marked is not None:  # every piece a sure step: the reading of the markers, not a merged one
            d, conf, base = marked, max(conf, self.cfg.learned_ask_confidence), _marked_base(base)
        d = {**in_room_relation(said(d, read, reorder=False)), "utterance": raw}  # the rules' steps and amounts, repaired alike
        d = merge_room_into_thing(_restated(d, read), read)  # "hallway, wooden door": the door in the hallway
        if "refused" in d:
            return d, self.name
        d = self._vague(d, read)
        checked = self.rules.check(d, read)  # the guard and the bounds on the model's own reading
        if checked.get("speech_act") in SOFT_SPEECH_ACTS and d.get("intent") in MOTION:
            # the guard reads a non-request (a question, a negation, ...), the model a request: the safer
            # reading wins unless the model is sure, and then the robot asks before it moves
            if conf < self.cfg.learned_ask_confidence:
                return checked, self.name
            checked = amounts.bound(d, read, self.cfg.parse_max_move_m, self.cfg.parse_max_rotate_deg)
            if "refused" not in checked:
                checked = {**checked, "ask": f"Just to be sure: do you want me to {_what(checked)}?"}
        errs = schema.errors(checked)
        if errs:
            log.info("nacbot-nlu output rejected for %r: %s", raw, errs)
            self.fallbacks += 1
            return base, "rules"
        if "refused" in base and "refused" not in checked and checked.get("intent") in MOTION:
            # the rules read a non-request (or their own misread amount), the model a request: the safer
            # reading wins unless the model is sure, and then the robot asks before it moves
            if conf < self.cfg.learned_ask_confidence:
                return base, "rules"
            checked = {**checked, "ask": f"Just to be sure: do you want me to {step_name(checked)}?"}
        return checked, self.name

    def _vague(self, d: dict, text: str) -> dict:
        """'move forward a bit': the small default amount (config small_move_m / small_rotate_deg), marked as a
        default ('vague_amount': the words said) so the reply says what was used and the label is no number."""
        m = d.get("motion")
        said_as = np_said.vague_amount(text) if d.get("intent") == "move" and isinstance(m, dict) else None
        if said_as is None:
            return d
        small = self.cfg.small_rotate_deg if m.get("kind") == "rotate" else self.cfg.small_move_m
        if "step" not in said_as or m.get("kind") == "rotate":  # no number was said: any amount read is the 'a'
            m = {**m, "amount": small}
        elif m.get("amount") is None:
            m = {**m, "amount": 0.3}  # "a step": one step of 0.3 m (the rules' "a few steps" stays 3 of them)
        return {**d, "motion": m, "vague_amount": said_as}

    def _enumerated(self, raw: str, d: dict, base: dict) -> dict | None:
        """'Waypoint one: the sofa. Waypoint two: the door': each numbered item one step (read by the model),
        when the reading has fewer steps than the list has items; an item with no verb ("the sofa") is a place
        to go. None when the text enumerates nothing, or the items do not read as steps."""
        pieces = enumerated.split(raw)
        if pieces and (not enumerated.only_labels_say_stop(raw) or
                       (base.get("intent") == "stop" and not re.search(r"\bstops?\b", raw.lower()))):
            return None  # a real "stop" among the items: the halt wins (_safer)
        have = len(d.get("steps") or []) if d.get("intent") == "sequence" else 1
        labels = {(st.get("target") or {}).get("category") for st in d.get("steps") or []} & _MARKER_WORDS
        if not pieces or (len(pieces) <= have and not labels and base.get("intent") != "stop") or \
                d.get("intent") not in (*MOTION, "stop"):
            return None  # (a marker's label read as an item, "leg two" as a leg: the markers, exact, decide)
        try:
            read = self.parser.parse_steps(pieces)
            bare = [i for i, r in enumerate(read) if r.get("intent") not in MOTION]
            if bare:  # "the sofa" alone: the place the item names
                again = self.parser.parse_steps([f"go to {pieces[i]}" for i in bare])
                for i, r in zip(bare, again):
                    read[i] = r
        except Exception as e:  # noqa: BLE001 - the whole reading stands
            log.warning("nacbot-nlu enumerated re-read failed (%s)", e)
            return None
        steps = [in_room_relation(compat({k: v for k, v in r.items() if k != "utterance"})) for r in read
                 if r.get("intent") in MOTION and r.get("intent") not in ("sequence", "route")]
        if len(steps) < 2 or len(steps) < len(pieces) - 1:
            return None
        return {"intent": "sequence", "steps": steps, "utterance": raw}

    def _marked(self, raw: str, d: dict, base: dict) -> dict | None:
        """'the mug on the counter, then the fridge': a sequence marker ends the step (and the anchor phrase)
        before it. When the reading has fewer steps than the markers separate, each piece is read alone (one
        pass); a piece with no verb ("the fridge") takes the step before it's verb (find) or goes there.
        None when the text has no marker, or a piece is not a step the robot can do."""
        if d.get("intent") not in ("navigate", "find", "sequence", "unknown") or base.get("intent") in ("route", "stop"):
            return None
        if d.get("intent") == "unknown" and d.get("unsupported") not in ("follow", "other"):
            return None  # "followed by" is no request to follow anyone; any other refusal stands
        pieces = connectives.split(raw)
        have = len(d.get("steps") or []) if d.get("intent") == "sequence" else 1
        if not pieces or len(pieces) <= have:
            return None
        try:
            read = self.parser.parse_steps(pieces)
            for i, r in enumerate(read):
                if r.get("intent") not in MOTION:  # "the fridge", "to the sink": the place the piece names
                    verb = "find" if i and read[i - 1].get("intent") == "find" else "go"
                    text = pieces[i] if re.match(r"(to|towards|over to)\b", pieces[i]) else f"to {pieces[i]}"
                    read[i] = self.parser.parse_steps([f"{verb} {text}" if verb == "go" else f"find {pieces[i]}"])[0]
        except Exception as e:  # noqa: BLE001 - the whole reading stands
            log.warning("nacbot-nlu marked re-read failed (%s)", e)
            return None
        if any(r.get("intent") not in ("navigate", "find", "move") for r in read):
            return None
        for i in range(1, len(read)):  # "find the box and then the door": a piece with no verb of its own is found too
            if read[i].get("intent") == "navigate" and read[i - 1].get("intent") == "find" and \
                    re.match(r"(the|a|an|my|your|that|this)\b", pieces[i]):
                read[i] = {**read[i], "intent": "find"}
        steps = [in_room_relation(compat({k: v for k, v in r.items() if k != "utterance"})) for r in read]
        return {"intent": "sequence", "steps": steps, "utterance": raw}

    def _rules_split(self, base: dict, d: dict) -> dict:
        """The rules' steps, each read by the model (rooms, open-vocabulary names) where it reads the same kind
        of step; a step the model reads otherwise keeps the rules' reading."""
        clauses = split_clauses(clean(speech_acts.focus(d.get("utterance", ""))).text)
        steps = base["steps"]
        if len(clauses) != len(steps):
            return base
        try:
            mine = [in_room_relation(compat(s)) for s in self.parser.parse_steps(clauses)]
        except Exception as e:  # noqa: BLE001 - the rules' reading stands
            log.warning("nacbot-nlu step re-read failed (%s); keeping the rules' steps", e)
            return base
        same = {"navigate": "target", "find": "target", "move": "motion"}
        out = [m if same.get(m.get("intent")) and same.get(m.get("intent")) == same.get(r.get("intent")) else r
               for m, r in zip(mine, steps)]
        return {**base, "steps": [{k: v for k, v in s.items() if k != "utterance"} for s in out]}

    def _safer(self, d: dict, base: dict, conf: float) -> dict:
        """Model and rules disagree: the rules' stop wins over anything; their exact amount over the model's;
        a low-confidence stop only the model reads is the rules' motion if they read one, else a halt; the route
        grammar decides what is a route (not a bare mention of stairs or a lift); a target the model missed is the
        rules' if they read one; a self-correction ("no sorry, the grey one") is not the rules' second step."""
        if base.get("intent") == "stop" and d.get("intent") != "stop" and not (
                d.get("intent") == "locate" and _WH.match(d.get("utterance", "").lower())):
            return base  # ("where is stay the box": a question the model reads, not the rules' 'stay')
        if d.get("intent") == "stop" and base.get("intent") != "stop" and conf < self.cfg.learned_ask_confidence:
            if base.get("intent") in MOTION:  # the rules are exact on stop words: they read "stop and go to
                return base                   # the door" as a new goal (which pre-empts the old one anyway)
            said = d.get("utterance", "").lower()
            if re.search(r"\b(stop|stopped|stopping|halt|halted|freeze)\b", said) and \
                    not re.search(r"\b(don't|dont|do not|never|not|no need)\b", said):
                return {"intent": "stop", "utterance": d.get("utterance", "")}  # "i'd be grateful if you stopped"
            # not understood, but halted all the same (the LLMNode stops on "halt")
            return {"intent": "unknown", "reason": "I did not understand that.", "halt": True,
                    "utterance": d.get("utterance", "")}
        raw = d.get("utterance", "")
        if _floor_trip_only(base) and d.get("intent") in ("navigate", "find") and not _FLOORS.search(raw.lower()):
            return d  # "go to the stairs", "go wait at the elevator": a place on this floor, not a floor change
        if (d.get("intent") == "route") != (base.get("intent") == "route") and \
                d.get("intent") in MOTION and base.get("intent") in MOTION:
            # the route grammar is exact on hallway directions: it decides what is a route
            return self._rules_split(base, d) if base.get("intent") == "sequence" else base
        if base.get("intent") == "sequence" and d.get("intent") in MOTION and not _CORRECTION.search(raw.lower()) and \
                len(base.get("steps") or []) > (len(d.get("steps") or []) if d.get("intent") == "sequence" else 1):
            return self._rules_split(base, d)  # the rules split at explicit connectives: a step the model merged
        if d.get("intent") == "unknown" and d.get("reason") and base.get("intent") != "unknown":
            return base  # the model's reading is unusable; the rules' passed the same guard and bounds
        if d.get("intent") == "move" and base.get("intent") == "move":
            m, b = d.get("motion") or {}, base.get("motion") or {}
            if m.get("kind") == b.get("kind"):  # the rules' exact amount; their direction where the model has none
                d = {**d, "motion": {**m, "amount": b["amount"] if b.get("amount") is not None else m.get("amount"),
                                     "direction": m.get("direction") or b.get("direction")}}
        return d
