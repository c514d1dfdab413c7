"""Language understanding of the LLMNode: utterance -> DESIGN §3 directive, grounding, dialogue."""
from __future__ import annotations

from agent.llm.config import LlmConfig

_cache: dict[tuple, object] = {}
_cfgs: dict[tuple, LlmConfig] = {}
_DEFAULT = LlmConfig()


def parse(text: str, backend: str = "rules", cfg: LlmConfig | None = None) -> dict:
    """The pure directive of DESIGN §3 for one utterance (always has "intent" and "utterance")."""
    from agent.llm.backends import make_backend
    cfg = cfg or _DEFAULT
    key = (backend, id(cfg))
    b = _cache.get(key)
    if b is None:
        if len(_cache) > 16:
            _cache.clear()
        b = _cache[key] = make_backend(backend, cfg)
        _cfgs[key] = cfg  # keep cfg alive so its id stays unique
    d = b.parse(text)
    d.setdefault("utterance", text if isinstance(text, str) else "")
    return d


__all__ = ["parse", "LlmConfig"]
