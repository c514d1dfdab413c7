"""What the ROS 2 backend lets in: token-bucket rate limits per topic, own publishes exempt, one verdict and
at most one error reply per DDS sample (several subscriptions of a process see the same sample).

Inbound rate limits (``Ros2Config.max_inbound_hz``) never drop silently: a message refused on a topic of
``Ros2Config.reply_topics`` (``/nac/user_text``) gets an error reply on its reply topic (``/nac/reply``),
with ``in_reply_to`` when the message was an envelope with an id, so a client's count of replies never
shifts. Messages this process published itself (nodes the launcher composed, trusted like function calls)
are not rate-limited: the limit is for what arrives from other processes over DDS.
"""
from __future__ import annotations

import json
import logging
import threading
import time
from collections import OrderedDict, defaultdict
from dataclasses import dataclass, field
from typing import Any, Callable

from agent.core.bus.ros_convert import InputLimits, request_id

log = logging.getLogger("nacbot.bus.ros2")


@dataclass
class Ros2Config:
    """Settings of the ROS 2 backend (defaults fit `nacbot run --bus ros2`)."""
    namespace: str = ""                 # prefix for every topic, e.g. "robot1" -> /robot1/cmd_vel
    node_name: str = "nacbot"           # rclpy node for interfaces no nacbot Node owns
    domain_id: int | None = None        # None = ROS_DOMAIN_ID or 0
    service_timeout: float = 10.0       # s wall, to find a remote service and get its answer
    limits: InputLimits = field(default_factory=InputLimits)
    max_string_len: dict[str, int] = field(default_factory=lambda: {"/nac/user_text": 4000})  # chars
    max_inbound_hz: dict[str, float] = field(default_factory=lambda: {  # Hz, token bucket per topic
        "/nac/user_text": 5.0, "/goal_pose": 5.0, "/llm/directive": 20.0})
    burst: int = 5                      # messages a rate-limited topic may send at once
    # inbound topic -> topic where a refused message (rate limit, too long, bad) gets an error reply
    reply_topics: dict[str, str] = field(default_factory=lambda: {"/nac/user_text": "/nac/reply"})
    exempt_own: bool = True             # this process's own publishers skip the inbound rate limits
    limited_depth: int = 1000           # messages a rate-limited topic's reader queues: the bucket (which
                                        # answers) decides what is dropped, not the DDS history (silent)

    def __post_init__(self) -> None:
        bad = {k: v for k, v in self.max_inbound_hz.items() if not (isinstance(v, (int, float)) and v > 0)}
        if bad or not (isinstance(self.burst, int) and self.burst >= 1):
            raise ValueError(f"Ros2Config: rates must be > 0 Hz and burst >= 1 (got {bad or self.burst})")


class _Bucket:
    """Token bucket: ``rate`` messages per second, ``burst`` at once.

    Fed the time each message *arrived* (the middleware's receive stamp, system clock), so a
    burst is measured as it came in, not as slowly as the executor gets to it.
    """

    def __init__(self, rate: float, burst: int):
        self.rate, self.burst = rate, float(burst)
        self.tokens, self.t = float(burst), time.time()

    def take(self, now: float | None = None) -> bool:
        now = time.time() if now is None else now
        self.tokens = min(self.burst, self.tokens + max(0.0, now - self.t) * self.rate)
        self.t = max(self.t, now)
        if self.tokens >= 1.0:
            self.tokens -= 1.0
            return True
        return False


def message_key(ros_msg: Any, info: Any) -> tuple | None:
    """Identity of one DDS sample (the same for every subscription of this process that gets it)."""
    if not isinstance(info, dict):
        return None
    data = getattr(ros_msg, "data", None)
    return (info.get("source_timestamp"), info.get("publication_sequence_number"),
            hash(data) if isinstance(data, (str, bytes)) else None)


def arrival(info: Any) -> float | None:
    """When the middleware received the sample (s, system clock), if it says."""
    rx = info.get("received_timestamp") if isinstance(info, dict) else None
    return rx * 1e-9 if isinstance(rx, int) and rx > 0 else None


class InboundGuard:
    """The admission state of one bus: buckets, own publishes in flight, verdicts, refusals, counts.

    ``reply(topic, json_text)`` publishes an error reply (the bus's publish on a String)."""

    def __init__(self, cfg: Ros2Config, reply: Callable[[str, str], None]):
        self.cfg = cfg
        self._reply = reply
        self._lock = threading.RLock()
        self._buckets: dict[str, _Bucket] = {}
        self._last_warn: dict[str, float] = {}
        self.rejected: dict[str, int] = defaultdict(int)  # topic -> inbound messages dropped (tests, logs)
        # rate-limited topic -> payload -> own publishes not yet seen coming back in (bounded)
        self._own_sent: dict[str, OrderedDict[str, int]] = {}
        self._decided: OrderedDict[tuple, bool] = OrderedDict()  # message -> admitted (one verdict per message)
        self._replied: OrderedDict[tuple, None] = OrderedDict()  # refused messages already answered

    def watch_own(self, full: str) -> None:
        """Track this process's publishes on ``full`` (a rate-limited topic) so they come back in exempt."""
        with self._lock:
            self._own_sent.setdefault(full, OrderedDict())

    def note_own(self, full: str, msg: Any) -> None:
        """A publish of this process on ``full``: exempt from the limit when it comes back."""
        with self._lock:
            own = self._own_sent.get(full)
            if own is not None and isinstance(getattr(msg, "data", None), str):
                own[msg.data] = own.get(msg.data, 0) + 1
                own.move_to_end(msg.data)
                while len(own) > 1024:
                    own.popitem(last=False)

    def verdict(self, full: str, base: str, ros_msg: Any, key: tuple | None, arrived: float | None) -> bool:
        """Admit or drop one inbound message: own publishes pass, others take a bucket token.

        Decided once per message, so several subscriptions of this process (the LLMNode, a
        recorder) agree and a dropped message gets one error reply, not one per subscription.
        """
        with self._lock:
            if key is not None and key in self._decided:
                return self._decided[key]
            own = self._own_sent.get(full)
            data = getattr(ros_msg, "data", None)
            if own is not None and isinstance(data, str) and own.get(data):
                own[data] -= 1
                if not own[data]:
                    del own[data]
                ok = True
            else:
                ok = self._admit(base, arrived)
            if key is not None:
                self._decided[key] = ok
                while len(self._decided) > 4 * self.cfg.limited_depth:  # a lagging subscription still finds it
                    self._decided.popitem(last=False)
        if not ok:
            rate = self.cfg.max_inbound_hz.get(base, 0.0)
            self.refused(base, ros_msg, f"Sorry, too many requests; this one was dropped "
                                        f"(at most {rate:g} per second).")
        return ok

    def first_refusal(self, key: tuple | None) -> bool:
        """False when another subscription of this process already refused this very message."""
        if key is None:
            return True
        with self._lock:
            if key in self._replied:
                return False
            self._replied[key] = None
            while len(self._replied) > 4 * self.cfg.limited_depth:
                self._replied.popitem(last=False)
        return True

    def refused(self, base: str, ros_msg: Any, text: str) -> None:
        """The error reply for a refused inbound message, on its topic's reply topic (if it has one)."""
        reply_topic = self.cfg.reply_topics.get(base)
        if reply_topic is None:
            return
        d: dict[str, Any] = {"text": text, "kind": "error", "final": True, "task_id": None}
        rid = request_id(getattr(ros_msg, "data", None))
        if rid is not None:
            d["in_reply_to"] = rid
        try:
            self._reply(reply_topic, json.dumps(d))
        except Exception:  # replying must never break the executor
            log.exception("could not send the error reply on %s", reply_topic)

    def _admit(self, base: str, arrived: float | None = None) -> bool:
        rate = self.cfg.max_inbound_hz.get(base)
        if rate is None:
            return True
        b = self._buckets.setdefault(base, _Bucket(rate, self.cfg.burst))
        if b.take(arrived):
            return True
        self.reject(base, f"more than {rate:g} messages/s")
        return False

    def reject(self, base: str, reason: str) -> None:
        """Count a dropped inbound message on ``base``; logged at most once a second per topic."""
        self.rejected[base] += 1
        now = time.monotonic()
        if now - self._last_warn.get(base, 0.0) > 1.0:
            self._last_warn[base] = now
            log.warning("rejected message on %s: %s (%d rejected so far)", base, reason, self.rejected[base])
