"""Which memory labels and known kinds a spoken object word names: the lexicon and its synonyms first, MiniLM
similarity only for words it does not know.

Split from grounding.py (a target -> an object id) as a mixin of its Grounder, so the words and the places
are one module each; the Grounder's method names are unchanged.
"""
from __future__ import annotations

import logging
from typing import Any

from agent.llm import lexicon as L
from agent.llm import qualifiers
from agent.llm.config import LlmConfig
from agent.llm.objects import attrs_of
from agent.llm.rooms import WALL_WORDS, FloorPlan

log = logging.getLogger("nacbot.llm.grounding")  # the grounder's log, as before the split
KNOWN_KINDS = frozenset(L.CATEGORIES | L.COMPOUND_CATEGORIES | set(L.SYNONYMS))  # words grounding reads as is


class CategoryWords:
    """The Grounder's category half: word -> memory labels or a known kind (needs cfg, embedder, plan and a
    similarity cache, which the Grounder sets)."""

    cfg: LlmConfig
    embedder: Any  # agent.llm.embed's embedder, or None: the lexicon alone
    plan: FloorPlan
    _sim_cache: dict[tuple[str, str], float]

    def labels_for(self, word: str, labels: set[str]) -> list[str]:
        """Memory labels that `word` names ('couch' -> ['sofa'])."""
        if not word:
            return []
        w = word.lower()
        norm = L.SYNONYMS.get(w, w)
        if w in labels and w != norm:
            return [w]  # the word is itself a label here ("desk" with desks known): not its looser synonym
        hits = [lab for lab in labels if lab == w or lab == norm or L.SYNONYMS.get(lab, lab) == norm]
        if hits:
            return hits
        head = w.split()[-1]
        if head != w and (head in labels or L.SYNONYMS.get(head, head) in labels):
            return [lab for lab in labels if lab in (head, L.SYNONYMS.get(head, head))]
        if self.embedder is None or not labels:
            return []
        if w in L.CATEGORIES and w not in L.SYNONYMS:
            # a kind we know by name and have not seen yet ("desk"): search for it rather than take a
            # look-alike ("table"); only its own head noun stands in ("armchair" -> chair)
            labels = {lab for lab in labels if w.endswith(lab)}
            if not labels:
                return []
        todo = sorted(lab for lab in labels if (w, lab) not in self._sim_cache)
        if todo:
            try:
                sims = self.embedder.similarity(w, todo)
            except Exception as e:
                log.warning("embedding similarity unavailable: %s", e)
                return []
            for lab, s in zip(todo, sims):
                self._sim_cache[(w, lab)] = float(s)
        best = max(labels, key=lambda lab: self._sim_cache[(w, lab)])
        return [best] if self._sim_cache[(w, best)] >= self.cfg.category_min_sim else []

    def kind_of(self, word: object) -> str | None:
        """The known category an object word stands for: itself when known; the head noun of an unknown name
        ("wall-mounted phone" -> phone); else the nearest category name or synonym by MiniLM when it is clearly
        that (cfg.category_map_min_sim); None when it is no known kind ("kettle": search for it as said)."""
        if not isinstance(word, str) or not word.strip():
            return None
        w = word.lower().strip()
        if w in KNOWN_KINDS:
            return w
        ws = w.replace("-", " ").split()
        if len(ws) > 1 and ws[-1] in KNOWN_KINDS:
            return ws[-1]
        if self.embedder is None:
            return None
        names = sorted(KNOWN_KINDS - L.UNSEARCHABLE)
        todo = [n for n in names if (w, n) not in self._sim_cache]
        if todo:
            try:
                for n, s in zip(todo, self.embedder.similarity(w, todo)):
                    self._sim_cache[(w, n)] = float(s)
            except Exception as e:  # noqa: BLE001 - no embeddings: the word stays as said
                log.warning("embedding similarity unavailable: %s", e)
                return None
        best = max(names, key=lambda n: self._sim_cache[(w, n)])
        return best if self._sim_cache[(w, best)] >= self.cfg.category_map_min_sim else None

    def known_kinds(self, d: dict) -> dict:
        """A directive whose object words are known kinds (target, anchors, steps): an unknown word the
        grounder maps ("telly" -> tv) is replaced, the word said kept as ``said``; others stay as said."""
        if d.get("intent") == "sequence":
            return {**d, "steps": [self.known_kinds(s) for s in d.get("steps") or []]}
        t = d.get("target")
        if not isinstance(t, dict):
            return d
        t = self._known_np(t)
        rel = t.get("relation")
        if isinstance(rel, dict):
            rel = dict(rel)
            if isinstance(rel.get("anchor"), dict):
                rel["anchor"] = self._known_np(rel["anchor"])
            if isinstance(rel.get("anchors"), list):
                rel["anchors"] = [self._known_np(a) if isinstance(a, dict) else a for a in rel["anchors"]]
            t["relation"] = rel
        return {**d, "target": t}

    def _known_np(self, np: dict) -> dict:
        cat = np.get("category")
        if not isinstance(cat, str) or cat == "room" or cat.lower() in KNOWN_KINDS or \
                (self.plan and self.plan.is_room_word(cat)) or L.is_room(cat) or cat.lower() in WALL_WORDS:
            return dict(np)
        ws = cat.lower().split()
        if any((self.plan.is_room_word(" ".join(ws[:i])) if self.plan else False) or L.is_room(" ".join(ws[:i]))
               for i in range(1, len(ws))):
            return dict(np)  # "the bathroom sink": the sink in the bathroom (grounding splits it), not any sink
        k = self.kind_of(cat)
        return {**np, "category": k, "said": cat} if k and k != cat.lower() else dict(np)

    def _match(self, spec: dict, objects: list[dict]) -> list[dict]:
        labels = {str(o.get("label", "")).lower() for o in objects}
        want = set(self.labels_for(spec.get("category") or "", labels))
        out = [o for o in objects if str(o.get("label", "")).lower() in want]
        for a in spec.get("attributes") or []:
            if a in ("large", "small", "tall", "short") or qualifiers.is_qualifier(a):
                continue
            out = [o for o in out if a in attrs_of(o)]
        return out
