"""Typed configuration of the LLMNode and its language backends."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class LlmConfig:
    """Settings of agent.llm (parsing, grounding, dialogue) and the LLMNode."""
    backend: str = "rules"  # rules | openai | llamacpp
    # --- input limits
    max_chars: int = 2000  # characters; longer utterances are refused, not truncated into motion
    # --- embeddings (MiniLM, paraphrases and word -> category grounding)
    use_embeddings: bool = True  # False: lexicon only (no model load)
    embed_model: str = ""  # path of a sentence-transformers model; "" = packaged all-MiniLM-L6-v2
    embed_torch_threads: int | None = 1  # torch threads set when the embedder loads (2-core box); None = leave as is
    category_min_sim: float = 0.58  # cosine; below it a word names no known category
    intent_min_sim: float = 0.62  # cosine; paraphrase fallback needs at least this to pick an intent
    # --- grounding
    near_max_m: float = 2.0  # m; "near"/"next to" anchor distance limit
    on_max_dz: float = 0.6  # m; "on": object above anchor top within this
    relation_margin: float = 0.75  # ratio; best candidate must beat the runner-up by this factor in distance
    size_margin: float = 1.25  # ratio; "big"/"small" winner must differ in volume by this factor
    describe_timeout: float = 5.0  # s of bus time to wait for /vlm/describe before saying so
    decompose: bool = True  # False: ablation without sub-task decomposition (a sequence becomes its last goal)
    search_unseen: bool = True  # navigate to a known kind of object not yet seen -> search for it (find)
    # --- motion limits a single `move` may ask for
    max_move_m: float = 5.0  # m
    max_rotate_deg: float = 720.0  # deg
    small_move_m: float = 0.2  # m; "a little", "a bit"
    small_rotate_deg: float = 15.0  # deg; "a bit to the left"
    # --- dialogue
    max_no_progress_turns: int = 2  # route dialogue turns without plan change before acting on what is usable
    clarify_max_choices: int = 4  # choices listed in a clarification question
    # --- OpenAI-compatible server
    openai_base_url: str = "http://127.0.0.1:8000/v1"  # env NACBOT_OPENAI_BASE_URL overrides
    openai_model: str = "gpt-4o-mini"  # env NACBOT_OPENAI_MODEL overrides
    openai_api_key_env: str = "OPENAI_API_KEY"  # name of the env variable holding the key
    openai_timeout_s: float = 20.0  # s
    # --- llama.cpp
    llamacpp_model_path: str = ""  # path to a GGUF file; env NACBOT_LLAMACPP_MODEL overrides
    llamacpp_n_ctx: int = 2048  # tokens
    llm_temperature: float = 0.0  # sampling temperature for LLM backends
    # --- node
    node_name: str = "llm"
    extra_stop_words: list[str] = field(default_factory=list)  # additional words that mean "stop"
