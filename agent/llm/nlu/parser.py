"""Inference with the committed nacbot-nlu weights: text -> (class, word tags) -> directive."""
from __future__ import annotations

import threading
from pathlib import Path

import torch

from agent.llm.nlu import decode as D
from agent.llm.nlu import np_said
from agent.llm.nlu import vocab as V
from agent.llm.lexicon import DETERMINERS
from agent.llm.nlu.tags import INTENTS, TAGS, words

WEIGHTS = Path(__file__).resolve().parent / "weights"
MODEL_NAME = "nacbot-nlu"


def encode_words(tok, batch: list[list[str]], max_len: int = 64):
    """Sub-word ids plus, per utterance, the index of each word's first sub-word (-1: cut off)."""
    enc = tok(batch, is_split_into_words=True, return_tensors="pt", padding=True, truncation=True,
              max_length=max_len)
    firsts = []
    for b in range(len(batch)):
        ids = enc.word_ids(b)
        pos = [-1] * len(batch[b])
        for i, w in enumerate(ids):
            if w is not None and pos[w] < 0:
                pos[w] = i
        firsts.append(pos)
    return enc, firsts


_SHARED: dict[tuple, tuple] = {}
_SHARED_LOCK = threading.Lock()


def shared_model(model_dir: Path, quantize: bool) -> tuple:
    """(model, tokenizer, meta), loaded once per process and weights file (a bench worker builds an LLMNode
    per episode: ~2 s of loading each time otherwise). Inference only, so sharing across threads is safe."""
    from transformers import AutoTokenizer

    from agent.llm.nlu.model import encoder_path, load
    f = Path(model_dir) / "nlu.safetensors"
    key = (str(f.resolve()), f.stat().st_mtime_ns if f.exists() else 0, quantize)
    with _SHARED_LOCK:
        if key not in _SHARED:
            model, meta = load(model_dir, quantize=quantize)
            _SHARED[key] = (model, AutoTokenizer.from_pretrained(encoder_path()), meta)
        return _SHARED[key]


class LearnedParser:
    """Loads once (thread-safe), then reads utterances on the CPU."""

    def __init__(self, model_dir: str | Path = WEIGHTS, threads: int | None = 1, quantize: bool = False):
        self.model_dir = Path(model_dir)
        self.threads = threads
        self.quantize = quantize
        self._lock = threading.Lock()
        self._model = None
        self._tok = None
        self.meta: dict = {}

    def _load(self):
        with self._lock:
            if self._model is None:
                if self.threads:
                    torch.set_num_threads(self.threads)
                self._model, self._tok, self.meta = shared_model(self.model_dir, self.quantize)
        return self._model, self._tok

    def read(self, ws: list[str]) -> Reading:
        """(class, one tag per word, class probability, step classes) for one utterance's words."""
        return self.read_many([ws])[0]

    def read_many(self, batch: list[list[str]]) -> list[Reading]:
        """`read` for several utterances in one forward pass."""
        model, tok = self._load()
        return read_batch(model, tok, batch)

    def parse_steps(self, texts: list[str]) -> list[dict]:
        """Each text read as one step (another reader's split of a sequence), all in one forward pass."""
        many = [heard(words(t)) for t in texts]
        out = []
        for ws, text, (intent, tags, _, _) in zip(many, texts, self.read_many(many)):
            if intent == "sequence":  # a step cannot be a sequence: read it as its tags say
                intent = "navigate" if any(t.endswith("-TGT") for t in tags) else "unknown"
            out.append(said(D.decode(ws, intent, tags, text.strip(), depth=1), text))
        return out

    def parse(self, text: str) -> tuple[dict, float]:
        """(directive, confidence of its class)."""
        scope = np_said.room_scope(text)
        if scope is not None:  # "search the east wing for the red box": the red box, searched for in the east wing
            d, conf = self.parse(f"find {scope[1]}")
            if scope[0] in np_said.WHOLE:  # "search the house for my phone": anywhere
                return {**d, "utterance": text.strip()}, conf
            t = d.get("target")
            if d.get("intent") in ("find", "navigate") and isinstance(t, dict) and t.get("category") not in (None, "room"):
                t = {k: v for k, v in t.items() if k != "room" and not (k == "relation" and (v or {}).get("type") == "in")}
                return {**d, "intent": "find", "target": {**t, "room": D.room_of(scope[0])}, "utterance": text.strip()}, conf
        ws = heard(words(text))
        r = self.read(ws)
        d = parse_words(ws, r, text.strip(), lambda many: [x[:2] for x in self.read_many(many)])
        return said(d, text), r[2]


def said(d: dict, text: str, reorder: bool = True) -> dict:
    """A decoded directive with the exact repairs of what was said (agent.llm.nlu.np_said): attributes after the
    name, two-word attributes, compound names, rooms said as 'in', turn fractions, 'X after Y' in order."""
    if d.get("intent") == "sequence":
        steps = [said(s, s.get("utterance") or text) for s in d.get("steps") or []]
        if reorder and len(steps) == 2 and np_said.said_after(text):
            steps.reverse()
        return {**d, "steps": steps}
    d = np_said.repaired(d, text)
    if reorder and np_said.said_after(text):
        d = np_said.after_as_steps(d, text)
    m = d.get("motion")
    if d.get("intent") == "move" and isinstance(m, dict):
        amount = (np_said.turn_fraction(text) or np_said.turns_round(text, m.get("amount"))) \
            if m.get("kind") == "rotate" else np_said.and_a_half(text)
        if amount is not None:
            d = {**d, "motion": {**m, "amount": amount}}
    return d


Reading = tuple[str, list[str], float, "list[tuple[str, float]] | None"]
STEP_SURE = 0.9  # probability: a step class read from the sequence's own pass below this is read again alone


def read_batch(model, tok, batch: list[list[str]]) -> list[Reading]:
    """One forward pass: per utterance its class, word tags, class probability and, for a sequence, each
    step's class and probability from the step head (the same pass: no second read)."""
    out: list[Reading] = [("chat", [], 0.0, None)] * len(batch)
    todo = [i for i, ws in enumerate(batch) if ws]
    if not todo:
        return out
    enc, firsts = encode_words(tok, [batch[i] for i in todo])
    with torch.inference_mode():
        il, tl, h = model.read(enc["input_ids"], enc["attention_mask"])
        p = torch.softmax(il, -1)
        best = tl.argmax(-1).tolist()
        lens = enc["attention_mask"].sum(1).tolist()
        read: list[tuple[int, str, list[str], float]] = []
        spans: list[tuple[int, int, int]] = []
        owner: list[int] = []
        for b, i in enumerate(todo):
            k = int(p[b].argmax())
            tags = room_continued(batch[i], anchor_after_relation(batch[i], continued_names(attributes_first(batch[i], repair(
                [TAGS[best[b][j]] if j >= 0 else "O" for j in firsts[b]])))))
            read.append((i, INTENTS[k], tags, float(p[b, k])))
            if INTENTS[k] == "sequence" and getattr(model, "step_head", None) is not None:
                sp = step_spans(batch[i], tags, firsts[b], int(lens[b]))
                if sp:
                    spans += [(b, s, e) for s, e in sp]
                    owner += [b] * len(sp)
        steps: dict[int, list[tuple[str, float]]] = {}
        if spans:
            sp_p = torch.softmax(model.steps(h, spans), -1)
            for row, b in enumerate(owner):
                k = int(sp_p[row].argmax())
                steps.setdefault(b, []).append((INTENTS[k], float(sp_p[row, k])))
    for b, (i, intent, tags, conf) in enumerate(read):
        out[i] = (intent, tags, conf, steps.get(b))
    return out


def step_spans(ws: list[str], tags: list[str], firsts: list[int], n_sub: int) -> list[tuple[int, int]] | None:
    """Sub-word [start, end) of each step of a tagged sequence, in the order to be done (None: cut off)."""
    out = []
    for idx in D.step_indices(ws, tags):
        start = firsts[idx[0]]
        nxt = idx[-1] + 1
        end = firsts[nxt] if nxt < len(firsts) else n_sub - 1  # up to the next word, or the final [SEP]
        if start < 0 or end <= start:
            return None
        out.append((start, end))
    return out or None


def parse_words(ws: list[str], r: Reading, text: str, reread) -> dict:
    """The directive of one reading: a sequence's steps take the step head's classes and the pass's own
    tags when every step is sure (>= STEP_SURE), else each step is read again alone (`reread`)."""
    intent, tags, _, steps = r

    def step_reads(pieces: list[list[str]]) -> list[tuple[str, list[str]]]:
        if steps and len(steps) == len(pieces) and all(c >= STEP_SURE for _, c in steps):
            cut = D.split_steps(ws, tags)
            if [w for w, _ in cut] == pieces:
                got = [(k, t) for (k, _), (_, t) in zip(steps, cut)]
                # a goal step whose words the sequence pass left without a thing ("the door|O in the
                # kitchen") is read again alone, all such steps in one pass
                lost = [i for i, (k, t) in enumerate(got) if k in ("navigate", "find")
                        and not any(x.endswith("-TGT") for x in t)]
                for i, again in zip(lost, reread([pieces[i] for i in lost]) if lost else []):
                    if any(x.endswith("-TGT") for x in again[1]):
                        got[i] = again
                return got
        return reread(pieces)
    return D.decode(ws, intent, tags, text, parse=step_reads)


_SOUNDS_LIKE_TO = {"too": "to", "two": "to", "bye": "by", "buy": "by"}
_AFTER = {"turn": {"lift": "left", "write": "right"}, "your": {"lift": "left"}, "to": {"lift": "left"},
          "the": {"write": "right", "read": "red"}, "a": {"read": "red"}}


def heard(ws: list[str]) -> list[str]:
    """Speech-recognition slips a word's neighbours make certain, one word for one word ('go two the door',
    'sofa bye the plant', 'turn lift', 'the read box'): the rules' ASR context pairs, without the ones
    that clash with a real reading ('move two metres', 'take the lift')."""
    out: list[str] = []
    for i, w in enumerate(ws):
        nxt = ws[i + 1] if i + 1 < len(ws) else ""
        if w in _SOUNDS_LIKE_TO and nxt in DETERMINERS:
            w = _SOUNDS_LIKE_TO[w]
        elif out and w in _AFTER.get(out[-1], {}):
            w = _AFTER[out[-1]][w]
        out.append(w)
    return out


_ATTRIBUTE_WORDS = frozenset(V.COLOURS + V.MATERIALS + V.SIZES + V.OTHER_ATTRS)


def attributes_first(ws: list[str], tags: list[str]) -> list[str]:
    """Two targets side by side ("the blue|B-TGT box|B-TGT") are one thing: a first word that is an
    attribute word is its attribute. Only B-TGT B-TGT is touched, never a tagged name ("cardboard box")."""
    out = list(tags)
    for i in range(len(out) - 1):
        if out[i] == "B-TGT" and out[i + 1] == "B-TGT" and ws[i].lower() in _ATTRIBUTE_WORDS:
            out[i] = "I-ATTR" if i and out[i - 1] in ("B-ATTR", "I-ATTR") else "B-ATTR"
    return out


def continued_names(tags: list[str]) -> list[str]:
    """'the bin|TGT beside the kitchen|B-ANC sink|B-TGT': a name tag right after an anchor's name, once the thing
    is named already, continues the anchor's name ('kitchen sink'), never a second thing."""
    out = list(tags)
    for i in range(1, len(out)):
        if out[i] == "B-TGT" and out[i - 1][2:] in ("ANC", "ANC2") and "B-TGT" in out[:i - 1]:
            out[i] = "I-" + out[i - 1][2:]
    return out


_DETS = frozenset({"the", "a", "an", "that", "this", "my", "your", "our", "his", "her", "their"})


def room_continued(ws: list[str], tags: list[str]) -> list[str]:
    """'the upstairs|ROOM lounge|TGT': a name that is a room word right after a room span continues the room
    ('upstairs lounge'), never a thing in it."""
    out = list(tags)
    for i in range(1, len(out)):
        if out[i] == "B-TGT" and out[i - 1] in ("B-ROOM", "I-ROOM") and (i + 1 == len(out) or out[i + 1] != "I-TGT") \
                and D.is_room_name(ws[i]):
            out[i] = "I-ROOM"
    return out


def anchor_after_relation(ws: list[str], tags: list[str]) -> list[str]:
    """'the lamp|TGT by|REL the armchair|TGT': a name right after a relation phrase (determiners and attributes
    between), once the thing is named in the same step, is the relation's anchor, never a second thing
    ('between' keeps its own two anchors)."""
    out = list(tags)
    start = 0  # the current step: since the last step boundary
    for i, t in enumerate(out):
        if t.endswith("-SEP"):
            start = i + 1
            continue
        if t != "B-TGT" or "B-TGT" not in out[start:i]:
            continue
        j = i - 1
        while j > start and (out[j] in ("B-ATTR", "I-ATTR") or (out[j] == "O" and ws[j] in _DETS)):
            j -= 1
        if out[j] not in ("B-REL", "I-REL"):
            continue
        k = j
        while k > start and out[k] == "I-REL":
            k -= 1
        if "between" in ws[k:j + 1]:
            continue
        for m in range(j + 1, i):
            if out[m] in ("B-ATTR", "I-ATTR"):
                out[m] = out[m][:2] + "AATTR"
        out[i] = "B-ANC"
        n = i + 1
        while n < len(out) and out[n] == "I-TGT":
            out[n] = "I-ANC"
            n += 1
    return out


def repair(tags: list[str]) -> list[str]:
    """An I- that does not continue its slot starts one (greedy decoding's only inconsistency)."""
    out = []
    for i, t in enumerate(tags):
        if t.startswith("I-") and (i == 0 or out[-1][2:] != t[2:]):
            t = "B-" + t[2:]
        out.append(t)
    return out
