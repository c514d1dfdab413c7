"""Typed configuration of the LLMNode and its language backends."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class LlmConfig:
    """Settings of agent.llm (parsing, grounding, dialogue) and the LLMNode."""
    backend: str = "learned"  # learned (nacbot-nlu, on-device) | rules | openai | llamacpp
    # --- input limits
    max_chars: int = 2000  # characters; longer utterances are refused, not truncated into motion
    # --- embeddings (MiniLM, paraphrases and word -> category grounding)
    use_embeddings: bool = True  # False: lexicon only (no model load)
    embed_model: str = ""  # path of a sentence-transformers model; "" = packaged all-MiniLM-L6-v2
    embed_torch_threads: int | None = 1  # torch threads set when the embedder loads (2-core box); None = leave as is
    category_min_sim: float = 0.58  # cosine; below it a word names no known category
    # cosine an unknown word needs to stand for a known category it was never said as ("notebook computer" ->
    # laptop 0.79): chosen on tests/test_nlu_open_words.py's own tuning words, whose wrong nearest names reach
    # 0.77 ("printer cartridge" -> printer, "sideboard" -> board) and whose right ones start at 0.79
    category_map_min_sim: float = 0.78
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
    parse_max_move_m: float = 50.0  # m; hard bound in the parser: a larger amount is refused, never sent
    parse_max_rotate_deg: float = 3600.0  # deg (10 turns); hard bound in the parser, as above
    learned_ask_confidence: float = 0.9  # probability; learned backend: the model reads a request where the rules
    # read a non-request: below this the rules' refusal stands, above it the robot asks before it moves
    speech_act_guard: bool = True  # False: ablation only; negated/quoted/reported/hypothetical motion is refused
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
    # --- watching the TEN and perception (issue K)
    ten_silence_s: float = 2.5  # s of bus time without /ten/status while a task runs -> stop it, refuse motion
    perception_silence_s: float = 5.0  # s of bus time without /vlm/detections during a search -> say so

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Reject limits that would let an insane motion through (raises ValueError)."""
        import math
        for name in ("max_move_m", "max_rotate_deg", "parse_max_move_m", "parse_max_rotate_deg",
                     "small_move_m", "small_rotate_deg"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"LlmConfig.{name} must be a positive finite number, got {v!r}")
        if self.parse_max_move_m > 1000.0 or self.parse_max_rotate_deg > 36000.0:
            raise ValueError("LlmConfig.parse_max_move_m / parse_max_rotate_deg are hard bounds; "
                             "at most 1000 m / 36000 degrees")
        if not 0.0 <= self.learned_ask_confidence <= 1.0:
            raise ValueError(f"LlmConfig.learned_ask_confidence must be in [0, 1], got {self.learned_ask_confidence!r}")
        if self.max_chars <= 0:
            raise ValueError(f"LlmConfig.max_chars must be positive, got {self.max_chars!r}")
        for name in ("ten_silence_s", "perception_silence_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0 and v < float("inf")):
                raise ValueError(f"LlmConfig.{name} must be a finite number of seconds > 0, got {v!r}")
