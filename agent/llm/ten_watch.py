"""What the LLMNode knows of the TEN's health: when it was last heard, whether it beats, why it is lost.

The node refuses motion while the TEN is lost and accepts it again once a status arrives; silence is
measured in bus time (the node keeps no timer of its own).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass


@dataclass
class TenWatch:
    """The TEN's liveness as the LLMNode sees it on /ten/status."""
    log: logging.Logger
    silence_s: float  # s of bus time without /ten/status after which the TEN counts as gone
    heard: float | None = None  # s bus time of the last /ten/status
    heartbeat: bool = False  # the TEN stamps its status (a heartbeat: silence when idle means lost)
    lost: str | None = None  # why motion is refused until the TEN is heard again

    def on_status(self, st: dict, now: float) -> None:
        """A /ten/status arrived: the TEN is alive (again)."""
        self.heard = now
        self.heartbeat = self.heartbeat or "stamp" in st or "heartbeat" in st
        if self.lost is not None:
            self.log.info("TEN heard again; motion requests are accepted again")
            self.lost = None

    def check_idle(self, now: float) -> None:
        """With a TEN that sends heartbeats, silence at a motion request means it is gone."""
        if self.heartbeat and self.heard is not None and self.lost is None:
            quiet = now - self.heard
            if quiet > self.silence_s:
                self.lost = f"no status from it for {quiet:.1f} s"
                self.log.warning("TEN silent for %.1f s: refusing motion", quiet)

    def silent_since(self, sent_at: float, now: float) -> str | None:
        """Why the TEN counts as lost for a step sent at ``sent_at`` (no status since), or None."""
        heard = max(self.heard if self.heard is not None else -1e18, sent_at)
        return f"no status from it for {now - heard:.1f} s" if now - heard > self.silence_s else None

    def lose(self, task_id: str, why: str) -> None:
        """The TEN went silent during ``task_id``: refuse motion until it is heard again."""
        self.log.warning("TEN lost during %s: %s", task_id, why)
        self.lost = why
