"""Page settings beyond agent.config.GuiConfig (host/port/auth): refresh rates, sizes, limits."""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any


@dataclass
class PageConfig:
    """How the page looks and refreshes; override any field through GuiConfig.extra."""
    refresh_s: float = 0.5              # s wall between live-view refreshes of each tab
    chat_refresh_s: float = 0.25        # s wall between checks for new conversation entries
    annotated_fresh_s: float = 2.0      # s wall: /vlm/annotated newer than this is preferred over raw
    camera_format: str = "jpeg"         # image format sent to the browser for the camera view
    map_px: int = 520                   # px, longest side of the rendered map
    map_min_render_s: float = 0.25      # s wall: re-render the map at most this often (shared by tabs)
    thumb_px: int = 256                 # px, width of thumbnails attached to answers
    max_entries: int = 300              # conversation entries kept (oldest dropped)
    max_choices: int = 6                # clarification choice buttons
    max_message_chars: int = 2000       # longer user messages are refused
    cache_clean_s: float = 60.0         # s between sweeps of gradio's file cache (live images land there)
    cache_max_age_s: float = 600.0      # s: cached images older than this are deleted
    title: str = "nacbot"

    @staticmethod
    def from_extra(extra: dict[str, Any] | None) -> "PageConfig":
        """Build from GuiConfig.extra; unknown keys raise with the list of known ones."""
        cfg = PageConfig()
        known = {f.name: f for f in fields(PageConfig)}
        for key, value in (extra or {}).items():
            if key not in known:
                raise ValueError(f"unknown page setting {key!r}; known: {', '.join(sorted(known))}")
            setattr(cfg, key, type(getattr(cfg, key))(value))
        return cfg
