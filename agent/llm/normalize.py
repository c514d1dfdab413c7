"""Input cleaning: bad-input checks, contractions, ASR fixes, numbers and fillers."""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

from agent.llm import lexicon as L

_PUNCT_KEEP = re.compile(r"[^a-z0-9\s,.°/\-']")
_NUM_RE = re.compile(r"^\d+(\.\d+)?$")


class InputError(ValueError):
    """The utterance cannot be parsed at all (empty, too long, binary)."""


@dataclass
class Cleaned:
    """Normalised utterance: lower-case tokens with ',' clause marks; fillers removed."""
    text: str
    tokens: list[str]
    raw: str


def check_text(text: object, max_chars: int) -> str:
    """Return the text as str or raise InputError with a user-facing reason."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as e:
            raise InputError("that was not readable text") from e
    if not isinstance(text, str):
        raise InputError(f"expected text, got {type(text).__name__}")
    if len(text) > max_chars:
        raise InputError(f"that message is too long ({len(text)} characters; I read at most {max_chars})")
    cleaned = "".join(ch for ch in text if ch in "\n\t" or unicodedata.category(ch)[0] != "C")
    bad = len(text) - len(cleaned)
    if text and bad / len(text) > 0.2:
        raise InputError("that looked like binary data, not text")
    if not cleaned.strip():
        raise InputError("the message was empty")
    return cleaned


def _expand(text: str) -> str:
    text = unicodedata.normalize("NFKC", text).lower()
    text = text.replace("’", "'").replace("‘", "'").replace("`", "'")
    text = re.sub(r"(\d)\s*°", r"\1 degrees", text)
    text = re.sub(r"(\d)(m|cm|mm|ft|deg)\b", r"\1 \2", text)
    text = re.sub(r"(\d+)\s*-\s*(\d+)", r"\1 \2", text)
    text = re.sub(r"\b(\w+)-(\w+)\b", lambda m: m.group(0) if m.group(0) in ("e-stop", "u-turn") else f"{m.group(1)} {m.group(2)}", text)
    for k, v in L.CONTRACTIONS.items():
        text = re.sub(rf"\b{re.escape(k)}(?=\W|$)", v, text)
    text = re.sub(r"\b(\w+)'s\b", r"\1", text)
    text = re.sub(r"[!?;:]+", " , ", text)
    text = re.sub(r"\.(?!\d)", " , ", text)
    text = _PUNCT_KEEP.sub(" ", text)
    text = text.replace(",", " , ")
    return text


def _asr(tokens: list[str]) -> list[str]:
    out: list[str] = []
    for i, t in enumerate(tokens):
        t = L.ASR_ALWAYS.get(t, t)
        prev = out[-1] if out else ""
        nxt = tokens[i + 1] if i + 1 < len(tokens) else ""
        if not (t in ("two", "too") and (nxt in L.UNITS or nxt in ("more", "forward", "back", "backward"))):
            t = L.ASR_AFTER.get(prev, {}).get(t, t)  # "move two meters" is a number, "go two the door" a slip
        t = L.ASR_BEFORE.get(nxt, {}).get(t, t)
        out.append(t)
    return out


def _numbers(tokens: list[str]) -> list[str]:
    """Number words to digits: 'forty five' -> '45', 'half a meter' -> '0.5 meter'."""
    out: list[str] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t == "half" and i + 1 < len(tokens) and tokens[i + 1] in ("a", "an"):
            out.append("0.5"); i += 2; continue
        if t in ("a", "an", "one") and i + 1 < len(tokens) and tokens[i + 1] == "half":
            if out and _NUM_RE.match(out[-1]) and out[-1] != "0.5":  # 'one and a half'
                out[-1] = str(float(out[-1]) + 0.5)
            else:
                out.append("0.5")
            i += 2; continue
        if t == "and" and out and _NUM_RE.match(out[-1]) and i + 2 < len(tokens) and tokens[i + 1] in ("a", "an") and tokens[i + 2] == "half":
            out[-1] = str(float(out[-1]) + 0.5); i += 3; continue
        if t in L.NUMBER_WORDS and tokens[i + 1:i + 4] == ["and", "a", "half"]:
            out.append(str(L.NUMBER_WORDS[t] + 0.5)); i += 4; continue
        nxt_num = i + 1 < len(tokens) and tokens[i + 1] in L.NUMBER_WORDS
        if t in L.NUMBER_WORDS and (t not in ("one", "few", "couple") or (t == "one" and nxt_num)):
            val = L.NUMBER_WORDS[t]
            j = i + 1
            while j < len(tokens) and tokens[j] in L.NUMBER_WORDS and tokens[j] not in ("few", "couple"):
                w = L.NUMBER_WORDS[tokens[j]]
                if w == 100:
                    val = val * 100
                elif val >= 20 and w < 10 or val >= 100 and w < 100:
                    val += w
                else:
                    break
                j += 1
            if j < len(tokens) and tokens[j] == "and" and j + 1 < len(tokens) and tokens[j + 1] in L.NUMBER_WORDS and val >= 100:
                val += L.NUMBER_WORDS[tokens[j + 1]]; j += 2
            out.append(str(val)); i = j; continue
        if t == "one" and i + 1 < len(tokens) and (tokens[i + 1] in L.UNITS or tokens[i + 1] in L.NUMBER_WORDS):
            out.append("1"); i += 1; continue
        if t in ("a", "an") and i + 1 < len(tokens) and tokens[i + 1] in L.UNITS and L.UNITS[tokens[i + 1]][0] == "m":
            out.append("1"); i += 1; continue
        if t in ("couple", "few") and out and out[-1] in ("a",):
            out[-1] = str(L.NUMBER_WORDS[t]); i += 1
            if i < len(tokens) and tokens[i] == "of":
                i += 1
            continue
        out.append(t); i += 1
    return out


def _drop_fillers(tokens: list[str]) -> list[str]:
    text = " " + " ".join(tokens) + " "
    for ph in L.FILLER_PHRASES:
        if ph == "like":
            text = re.sub(r" like (?=(um|uh|the|a|go|turn|,) )", " ", text)
            continue
        if ph in ("you can", "can you", "could you", "would you", "will you", "you know") and re.search(rf"(what|how|where|who|which|why|when|do|tell me|did|that|if) {ph} ", text):
            continue
        if ph in ("can you", "could you") and re.search(rf" {ph} (see|spot|hear|tell me where) ", text):
            continue
        text = text.replace(f" {ph} ", " ")
    toks = [t for t in text.split() if t not in L.FILLER_WORDS]
    # collapse repeated tokens ("stop stop", "the the") and stray commas
    out: list[str] = []
    for t in toks:
        if out and t == out[-1]:
            continue
        if t == "," and (not out or out[-1] == ","):
            continue
        out.append(t)
    while out and out[-1] == ",":
        out.pop()
    return out


def clean(text: str) -> Cleaned:
    """Normalise an utterance that passed check_text()."""
    toks = _expand(text).split()
    toks = _asr(toks)
    toks = _numbers(toks)
    toks = _drop_fillers(toks)
    return Cleaned(" ".join(toks), toks, text)


def singular(word: str) -> str:
    """Plural noun to singular ('chairs' -> 'chair', 'boxes' -> 'box', 'shelves' -> 'shelf')."""
    if word in L.IRREGULAR_PLURALS:
        return L.IRREGULAR_PLURALS[word]
    if len(word) <= 3 or word in L.NOT_PLURAL or word.endswith(("ss", "us", "is")):
        return word
    if word.endswith("ies"):
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "xes", "zes", "sses")):
        return word[:-2]
    if word.endswith("s"):
        return word[:-1]
    return word
