""""What do you see": one sentence composed only from objects verified in the current view."""
from __future__ import annotations

from collections import OrderedDict
from typing import Sequence

from vlmnode import relations as rel

NUMBERS = ["no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]


def plural(word: str) -> str:
    """English plural of a category noun."""
    if word.endswith(("s", "x", "z", "ch", "sh")):
        return word + "es"
    if word.endswith("y") and len(word) > 1 and word[-2] not in "aeiou":
        return word[:-1] + "ies"
    if word.endswith("f") and word not in ("roof", "chef"):
        return word[:-1] + "ves"
    return word + "s"


def _article(phrase: str) -> str:
    return ("an " if phrase[:1].lower() in "aeiou" else "a ") + phrase


def _noun_phrase(objs: Sequence[dict]) -> str:
    """'a red box', 'two chairs', 'two blue chairs' (attributes shared by all members)."""
    label = objs[0]["label"]
    shared = [a for a in (objs[0].get("attributes") or []) if all(a in (o.get("attributes") or []) for o in objs)]
    shared = _order_attrs(shared)[:2]
    words = " ".join(shared + [label if len(objs) == 1 else plural(label)])
    if len(objs) == 1:
        return _article(words)
    n = len(objs)
    return f"{NUMBERS[n] if n < len(NUMBERS) else n} {words}"


_MATERIALS = {"wooden", "metal", "plastic", "glass", "fabric", "leather", "stone"}


def _order_attrs(attrs: list[str]) -> list[str]:
    """Adjective order: colour before material ('a brown wooden table')."""
    return sorted(attrs, key=lambda a: a in _MATERIALS)


def _groups(objs: Sequence[dict]) -> "OrderedDict[str, list[dict]]":
    g: OrderedDict[str, list[dict]] = OrderedDict()
    for o in objs:
        g.setdefault(o["label"], []).append(o)
    return g


def describe(objects: Sequence[dict], robot: Sequence[float] | None = None, n_uncertain: int = 0) -> str:
    """A sentence naming verified objects with counts, attributes and relations.

    `objects` are the verified detections of the current view (dicts with id, label, attributes,
    position, size[, yaw]); nothing else is ever named. `n_uncertain` counts regions seen but not verified.
    """
    objs = [o for o in objects if not o.get("uncertain")]
    if robot is not None:
        objs = rel.order_left_to_right(objs, robot)
    if not objs:
        tail = (f" There {'is' if n_uncertain == 1 else 'are'} {NUMBERS[min(n_uncertain, 10)]} "
                f"thing{'s' if n_uncertain != 1 else ''} I cannot identify with confidence.") if n_uncertain else ""
        return "I don't see any object I can identify right now." + tail
    on_map = {o["id"]: [s for s in objs if s is not o and _safe(rel.on, s, o)] for o in objs}
    supporters = [o for o in objs if on_map[o["id"]] and not any(_safe(rel.on, o, s) for s in objs if s is not o)]
    used: set[str] = set()
    phrases: list[str] = []
    anchors: list[dict] = []
    for sup in supporters:
        things = on_map[sup["id"]]
        inner = " and ".join(_noun_phrase(g) for g in _groups(things).values())
        phrases.append(f"{_noun_phrase([sup])} with {inner} on it")
        used.add(sup["id"])
        used.update(t["id"] for t in things)
        anchors.append(sup)
    rest = [o for o in objs if o["id"] not in used]
    for label, group in _groups(rest).items():
        np_ = _noun_phrase(group)
        anchor = next((a for a in anchors if all(_safe(rel.near, o, a) for o in group)), None)
        if anchor is not None and anchor is anchors[-1] and phrases:
            np_ += " beside it"
        elif anchor is not None:
            np_ += f" near the {anchor['label']}"
        phrases.append(np_)
    text = "I see " + (phrases[0] if len(phrases) == 1 else ", ".join(phrases[:-1]) + " and " + phrases[-1]) + "."
    if n_uncertain:
        text += (f" There {'is' if n_uncertain == 1 else 'are'} also {NUMBERS[min(n_uncertain, 10)]} "
                 f"thing{'s' if n_uncertain != 1 else ''} I cannot identify with confidence.")
    return text


def _safe(fn, *args) -> bool:
    try:
        return bool(fn(*args))
    except ValueError:
        return False


def mentioned(text: str, categories: Sequence[str]) -> list[str]:
    """Categories named in a text (singular or plural, whole words) — for CHAIR-i and recall."""
    import re
    words = set(re.findall(r"[a-z]+", text.lower()))
    return [c for c in categories if c.lower() in words or plural(c.lower()) in words]
