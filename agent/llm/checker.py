"""The rules as a checker of every backend's reading: a verb or a function word is never an object."""
from __future__ import annotations

# Words that can never be an object's name: verbs of the command and function words (issue L's checker).
NOT_A_NAME = set("""
go goes going went drive move moving head walk navigate come get proceed travel roll approach visit return run
take bring lead guide make reach stop park wait stand position continue follow find search look locate seek hunt
explore turn rotate spin put place give pick carry hold grab fetch open close clean stay sit please
to on in at by of off from into onto the a an my your our this that these those it them there here what where
which who how is are was were be and or then but with for up down over under near next beside left right
forward backward back around some any one ones thing things something stuff you me i we us him her
""".split())


def _targets(d: dict):
    t = d.get("target")
    stack = [t] if isinstance(t, dict) else []
    while stack:
        x = stack.pop()
        yield x
        rel = x.get("relation") if isinstance(x.get("relation"), dict) else {}
        stack += [a for a in [rel.get("anchor"), *(rel.get("anchors") or [])] if isinstance(a, dict)]
        sup = x.get("superlative") if isinstance(x.get("superlative"), dict) else {}
        if isinstance(sup.get("anchor"), dict):
            stack.append(sup["anchor"])


def bad_category(d: dict) -> str | None:
    """The first target or anchor category that is a command verb or a function word ("stand", "to")."""
    for s in (d.get("steps") or []) if d.get("intent") == "sequence" else [d]:
        if not isinstance(s, dict):
            continue
        for t in _targets(s):
            c = t.get("category")
            if isinstance(c, str) and c.strip().lower() in NOT_A_NAME:
                return c
    return None
