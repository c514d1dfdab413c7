"""`--llm learned`: the nacbot-nlu model behind the rules' input checks, speech-act guard and bounds."""
from __future__ import annotations

import dataclasses
import logging

from agent.llm import schema
from agent.llm.backends import Backend, RulesBackend
from agent.llm.config import LlmConfig
from agent.llm.nlu.compat import compat
from agent.llm.nlu.parser import MODEL_NAME, WEIGHTS, LearnedParser

log = logging.getLogger("nacbot.llm.learned")
MOTION = ("navigate", "find", "move", "route", "sequence")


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

    @property
    def embedder(self):
        """The shared MiniLM for grounding words to categories (None when embeddings are off)."""
        if not self.cfg.use_embeddings:
            return None
        from agent.llm.embed import get_embedder
        return get_embedder(self.cfg.embed_model, self.cfg.embed_torch_threads)

    def parse_with_source(self, text: object) -> tuple[dict, str]:
        base, _ = self.rules.parse_with_source(text)
        if "error" in base or "refused" in base:  # bad input, injection, a non-request: the rules' refusal stands
            return base, "rules"
        raw = base["utterance"]
        try:
            d, _conf = self.parser.parse(raw)
        except Exception as e:  # missing or broken weights: the rules still answer
            log.warning("nacbot-nlu unavailable (%s); using the rules", e)
            self.fallbacks += 1
            return base, "rules"
        d = compat(d)
        d["utterance"] = raw
        if d.get("intent") == "chat":
            d["text"] = raw.strip()
        d = self._safer(d, base)
        d = self.rules.check(d, raw)
        errs = schema.errors(d)
        if errs:
            log.info("nacbot-nlu output rejected for %r: %s", raw, errs)
            self.fallbacks += 1
            return base, "rules"
        return d, self.name

    @staticmethod
    def _safer(d: dict, base: dict) -> dict:
        """Model and rules disagree on motion: stop wins; the rules' exact amount wins over the model's."""
        if d.get("intent") in MOTION and base.get("intent") == "stop":
            return base
        if d.get("intent") == "move" and base.get("intent") == "move":
            m, b = d.get("motion") or {}, base.get("motion") or {}
            if m.get("kind") == b.get("kind") and b.get("amount") is not None:
                d = {**d, "motion": {**m, "amount": b["amount"], "direction": m.get("direction") or b.get("direction")}}
        return d
