"""Top-level configuration: one typed dataclass composing every package's config."""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path


def default_state_dir() -> str:
    """Where `nacbot run` keeps its memory by default: $XDG_STATE_HOME/nacbot, else ~/.local/state/nacbot
    (the XDG base-directory spec's home for state that should survive restarts)."""
    base = os.environ.get("XDG_STATE_HOME", "").strip()
    if not base or not os.path.isabs(base):  # the spec: a relative value is invalid and ignored
        base = str(Path.home() / ".local" / "state")
    return str(Path(base) / "nacbot")


@dataclass
class SystemConfig:
    """What `nacbot run` / `nacbot chat` start; package configs use their defaults."""
    scene: str = "demo"                    # scene name or gen:SEED
    start: tuple[float, float, float] | None = None  # x m, y m, yaw rad; None = scene default
    bus: str = "inproc"                    # inproc | ros2
    namespace: str = ""                    # ROS namespace for several robots
    llm: str = "learned"                   # learned | rules | openai | llamacpp
    perception: str = "oracle"             # oracle | learned | models
    realtime_factor: float | None = 1.0    # sim s per wall s; None = as fast as possible
    memory_dir: str | None = None          # persistent object memory, RAG store, task journal; None = temporary
    controller: str | None = None          # TEN local planner override (teb | pure_pursuit)
    ten_overrides: dict = field(default_factory=dict)  # TenConfig field -> value (ablations)
    vlm_overrides: dict = field(default_factory=dict)  # VlmConfig field -> value (ablations)
    llm_overrides: dict = field(default_factory=dict)  # LlmConfig field -> value (ablations)


@dataclass
class GuiConfig:
    """The Gradio page."""
    host: str = "127.0.0.1"
    port: int = 7860
    auth: tuple[str, str] | None = None    # (user, password)
    reply_timeout: float = 300.0           # s wall to wait for a final reply
    extra: dict = field(default_factory=dict)
