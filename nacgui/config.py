"""Page settings: the server (GuiConfig: host, port, login) and the page itself (PageConfig: refresh
rates, sizes, limits). agent.config.NacbotConfig holds both as its ``gui`` and ``page`` sections."""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any


@dataclass
class GuiConfig:
    """The Gradio page's server (its look and limits: PageConfig, through ``extra``)."""
    host: str = "127.0.0.1"
    port: int = 7860                       # TCP port; 0 = any free port
    auth: tuple[str, str] | None = None    # (user, password)
    reply_timeout: float = 300.0           # s wall to wait for a final reply
    extra: dict = field(default_factory=dict)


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
    max_open_turns: int = 1000          # requests awaiting their reply at once (the oldest gives up beyond)
    turn_expiry_s: float = 3600.0       # s wall: a request with no final reply by then gives up
    cache_clean_s: float = 60.0         # s between sweeps of gradio's file cache (live images land there)
    cache_max_age_s: float = 600.0      # s: cached images older than this are deleted
    max_chats_in_flight: int = 200      # `chat` API calls awaiting the robot at once (more wait in their own queue)
    queue_slots: int = 264              # events the server runs at once; the rest above the chats stay free for e-stop
    status_silent_s: float = 5.0        # s wall without /ten/status (it heartbeats every 1 s of bus time): shown as silent
    login_max_failures: int = 5         # wrong logins (per user name and per client address) before a lock-out
    login_lock_s: float = 30.0          # s: first lock-out; doubles with each further wrong login
    login_max_lock_s: float = 900.0     # s: longest lock-out
    title: str = "nacbot"

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Reject settings that would break the page or its hardening."""
        for name in ("refresh_s", "chat_refresh_s", "annotated_fresh_s", "map_min_render_s", "cache_clean_s",
                     "cache_max_age_s", "login_lock_s", "login_max_lock_s", "turn_expiry_s", "status_silent_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"page setting {name} must be > 0 s, got {getattr(self, name)}")
        for name in ("map_px", "thumb_px", "max_entries", "max_message_chars", "login_max_failures",
                     "max_chats_in_flight", "max_open_turns"):
            if getattr(self, name) < 1:
                raise ValueError(f"page setting {name} must be >= 1, got {getattr(self, name)}")
        if self.queue_slots < self.max_chats_in_flight + 16:
            raise ValueError(f"queue_slots ({self.queue_slots}) must leave >= 16 slots above max_chats_in_flight "
                             f"({self.max_chats_in_flight}) so chats never take the e-stop's slot")
        if self.max_choices < 0 or self.login_lock_s > self.login_max_lock_s:
            raise ValueError("need max_choices >= 0 and login_lock_s <= login_max_lock_s")

    @staticmethod
    def from_extra(extra: dict[str, Any] | None) -> "PageConfig":
        """Build from GuiConfig.extra; unknown keys raise with the list of known ones."""
        cfg = PageConfig()
        known = {f.name: f for f in fields(PageConfig)}
        for key, value in (extra or {}).items():
            if key not in known:
                raise ValueError(f"unknown page setting {key!r}; known: {', '.join(sorted(known))}")
            setattr(cfg, key, type(getattr(cfg, key))(value))
        cfg.validate()
        return cfg
