"""Web hardening for the page: throttled logins, credentials from a file or the environment, no uploads.

- `LoginThrottle`: after `max_failures` wrong logins for one key (a user name, or a client address)
  the key is locked for `lock_s`, doubling with each further failure up to `max_lock_s`; while locked
  every attempt is refused, even with the right password (so guessing gains nothing).
- `ThrottledAuth`: the callable handed to Gradio's `auth=` (user name key).
- `HardeningMiddleware`: an ASGI middleware in front of Gradio that answers 429 (with Retry-After)
  to logins from a locked client address, and 403 to every upload (no component of the page takes
  files, so accepting them only gives strangers disk space on the robot).
- `load_auth`: `--auth-file PATH` (one `user:password` line), else `NACBOT_AUTH`, else `--auth`.
"""
from __future__ import annotations

import hmac
import json
import logging
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Awaitable, Callable

log = logging.getLogger("nacbot.nacgui")


@dataclass
class ThrottleConfig:
    """How hard wrong logins are punished."""
    max_failures: int = 5         # wrong logins per key before it is locked
    lock_s: float = 30.0          # s: first lock-out; doubles with each further failure
    max_lock_s: float = 900.0     # s: longest lock-out
    forget_s: float = 3600.0      # s: a key with no failure for this long starts afresh
    max_keys: int = 10000         # keys remembered (oldest dropped: bounded memory under a flood)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        if self.max_failures < 1:
            raise ValueError(f"max_failures must be >= 1, got {self.max_failures}")
        if not (0.0 < self.lock_s <= self.max_lock_s):
            raise ValueError(f"need 0 < lock_s <= max_lock_s, got {self.lock_s}, {self.max_lock_s}")
        if self.forget_s <= 0 or self.max_keys < 1:
            raise ValueError("forget_s and max_keys must be positive")


@dataclass
class _Record:
    failures: int = 0
    locked_until: float = 0.0
    last: float = 0.0


class LoginThrottle:
    """Counts wrong logins per key and locks a key out with exponential back-off; thread-safe."""

    def __init__(self, cfg: ThrottleConfig | None = None, clock: Callable[[], float] = time.monotonic):
        self.cfg = cfg or ThrottleConfig()
        self.clock = clock
        self._lock = threading.Lock()
        self._keys: dict[str, _Record] = {}
        self.refused = 0          # attempts refused because the key was locked
        self.failed = 0           # wrong passwords seen

    def retry_after(self, key: str) -> float:
        """Seconds until `key` may try again (0.0: it may try now)."""
        with self._lock:
            r = self._keys.get(key)
            return max(0.0, r.locked_until - self.clock()) if r is not None else 0.0

    def allow(self, key: str) -> bool:
        """True when `key` may attempt a login now; counts a refusal otherwise."""
        if self.retry_after(key) > 0.0:
            with self._lock:
                self.refused += 1
            return False
        return True

    def failure(self, key: str) -> float:
        """Record a wrong login for `key`; returns the lock-out it now has (s, 0.0 if none)."""
        now = self.clock()
        with self._lock:
            self.failed += 1
            r = self._keys.pop(key, None) or _Record()
            if now - r.last > self.cfg.forget_s:
                r = _Record()
            r.failures += 1
            r.last = now
            lock = 0.0
            if r.failures >= self.cfg.max_failures:
                lock = min(self.cfg.max_lock_s, self.cfg.lock_s * 2.0 ** (r.failures - self.cfg.max_failures))
                r.locked_until = now + lock
            self._keys[key] = r                       # re-inserted: dict order = least recent first
            while len(self._keys) > self.cfg.max_keys:
                self._keys.pop(next(iter(self._keys)))
        if lock:
            log.warning("login locked for %.0f s after %d wrong attempts (%s)", lock, r.failures, key)
        return lock

    def success(self, key: str) -> None:
        """A right login clears the key's record."""
        with self._lock:
            self._keys.pop(key, None)


class ThrottledAuth:
    """Gradio `auth=` callable: checks (user, password) in constant time, throttled per user name."""

    def __init__(self, user: str, password: str, throttle: LoginThrottle):
        if not user or not password:
            raise ValueError("page auth needs a non-empty user and password")
        self._user, self._pw = user.encode(), password.encode()
        self.throttle = throttle

    def __call__(self, username: str, password: str) -> bool:
        key = f"user:{username}"
        if not self.throttle.allow(key):
            return False                 # locked: refused even when right
        ok = hmac.compare_digest(str(username).encode(), self._user) & hmac.compare_digest(
            str(password).encode(), self._pw)
        if ok:
            self.throttle.success(key)
        else:
            self.throttle.failure(key)
        return bool(ok)


ASGIApp = Callable[[dict, Callable[[], Awaitable[dict]], Callable[[dict], Awaitable[None]]], Awaitable[None]]


@dataclass
class Hardening:
    """What the middleware enforces (shared with the app that built it)."""
    throttle: LoginThrottle | None = None     # None: no auth, so no logins to throttle
    uploads: bool = False                     # False: every upload is refused with 403
    counts: dict = field(default_factory=lambda: {"login_refused": 0, "upload_refused": 0})


class HardeningMiddleware:
    """ASGI middleware: 429 for logins from a locked client address, 403 for uploads."""

    def __init__(self, app: ASGIApp, hardening: Hardening):
        self.app, self.h = app, hardening

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope.get("type") != "http":
            return await self.app(scope, receive, send)
        path = scope.get("path", "").rstrip("/")
        method = scope.get("method", "GET")
        if not self.h.uploads and path.endswith("/upload") and method != "GET":
            self.h.counts["upload_refused"] += 1
            return await _respond(send, 403, {"detail": "Uploads are disabled on this page."})
        if self.h.throttle is not None and method == "POST" and path.endswith("/login"):
            client = scope.get("client") or ("?", 0)
            key = f"addr:{client[0]}"
            wait = self.h.throttle.retry_after(key)
            if wait > 0.0:
                self.h.throttle.refused += 1
                self.h.counts["login_refused"] += 1
                return await _respond(send, 429, {"detail": f"Too many failed logins; try again in {wait:.0f} s."},
                                      {"retry-after": str(max(1, int(wait + 0.999)))})
            status: dict = {}

            async def watch(message: dict) -> None:
                if message.get("type") == "http.response.start":
                    status["code"] = message.get("status")
                await send(message)

            await self.app(scope, receive, watch)
            if status.get("code") == 200:
                self.h.throttle.success(key)
            elif status.get("code") in (400, 401):
                self.h.throttle.failure(key)
            return
        return await self.app(scope, receive, send)


async def _respond(send: Any, code: int, body: dict, headers: dict | None = None) -> None:
    data = json.dumps(body).encode()
    hdrs = [(b"content-type", b"application/json"), (b"content-length", str(len(data)).encode())]
    hdrs += [(k.encode(), v.encode()) for k, v in (headers or {}).items()]
    await send({"type": "http.response.start", "status": code, "headers": hdrs})
    await send({"type": "http.response.body", "body": data})


def parse_credentials(text: str, where: str) -> tuple[str, str]:
    """`user:password` (the password may contain ':'); ValueError naming `where` otherwise."""
    text = text.strip()
    if ":" not in text:
        raise ValueError(f"{where} must be user:password")
    user, pw = text.split(":", 1)
    if not user or not pw:
        raise ValueError(f"{where}: page auth needs a non-empty user and password")
    return user, pw


def read_auth_file(path: str | os.PathLike) -> tuple[str, str]:
    """The first non-empty, non-comment line of `path` as user:password; warns if others can read it."""
    p = Path(path).expanduser()
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise ValueError(f"cannot read the auth file {str(p)!r}: {e.strerror or e}") from None
    try:
        if p.stat().st_mode & 0o077:
            log.warning("auth file %s is readable by other users (chmod 600 it)", p)
    except OSError:
        pass
    for line in lines:
        if line.strip() and not line.lstrip().startswith("#"):
            return parse_credentials(line, f"auth file {str(p)!r}")
    raise ValueError(f"auth file {str(p)!r} has no user:password line")
