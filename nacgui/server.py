"""Serving the page: the socket it binds, the uvicorn server in its thread, login throttling and upload
refusal (nacgui.security), the exposure warning, and the registry that closes every page at exit."""
from __future__ import annotations

import ipaddress
import logging
import os
import socket
import threading
import time
from typing import Any

import gradio as gr

from nacgui.config import GuiConfig, PageConfig
from nacgui.security import (Hardening, HardeningMiddleware, LoginThrottle, ThrottleConfig, ThrottledAuth,
                             parse_credentials)

log = logging.getLogger("nacbot.nacgui")
_LAUNCHED: list["PageServer"] = []


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and 'localhost'; names and other addresses are reachable from outside."""
    if host.strip().lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def exposure_warning(host: str, auth: tuple[str, str] | None) -> str | None:
    """The warning to print when the page is reachable from other machines (None on loopback)."""
    if is_loopback(host):
        return None
    guard = "it is password-protected" if auth else "anyone who can reach it can drive the robot (use --auth)"
    return f"WARNING: the nacbot page is bound to {host}, reachable from other machines; {guard}."


def resolve_auth(cfg: GuiConfig) -> tuple[str, str] | None:
    """The page's credentials: the config's (the CLI fills it from --auth-file), else NACBOT_AUTH=user:pass."""
    if cfg.auth is not None:
        user, pw = cfg.auth
        if not user or not pw:
            raise ValueError("page auth needs a non-empty user and password")
        return (user, pw)
    if os.environ.get("NACBOT_AUTH"):
        return parse_credentials(os.environ["NACBOT_AUTH"], "NACBOT_AUTH")
    return None


async def ping() -> str:
    """A no-op endpoint: launch() calls it once so the first real call (an e-stop) is not the warm-up."""
    return "pong"


def _warm_up(url: str) -> None:
    """One call through the whole HTTP -> Gradio -> handler path (Gradio builds much of it lazily)."""
    import urllib.request
    req = urllib.request.Request(url + "gradio_api/run/ping", data=b'{"data": []}', method="POST",
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            r.read()
    except OSError as e:  # not fatal: only the first call is slower
        log.warning("page warm-up call failed: %s", e)


class PageServer:
    """A running page: its Blocks, uvicorn server and thread, the port it bound, and its hardening."""

    def __init__(self, demo: gr.Blocks, server: Any, thread: threading.Thread, host: str, port: int,
                 hardening: Hardening):
        self.demo, self.server, self.thread, self.host, self.port = demo, server, thread, host, port
        self.hardening = hardening

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/"

    @property
    def local_url(self) -> str:
        """The URL this machine reaches the page at (a wildcard bind is reached on loopback)."""
        host = {"0.0.0.0": "127.0.0.1", "::": "::1", "": "127.0.0.1"}.get(self.host.strip("[]"), self.host.strip("[]"))
        return f"http://{'[' + host + ']' if ':' in host else host}:{self.port}/"

    def close(self) -> None:
        """Stop the server, the queue and the page's node."""
        try:
            self.demo.nac_page.node.destroy()  # type: ignore[attr-defined]
        except Exception:
            log.exception("error destroying the page node")
        try:
            self.demo._queue.close()
        except Exception:
            log.exception("error closing the page queue")
        self.server.should_exit = True
        self.thread.join(timeout=10.0)


def _bind(host: str, port: int) -> socket.socket:
    """Bind the listening socket ourselves: port 0 picks a free port with no race (it stays bound)."""
    info = socket.getaddrinfo(host.strip("[]"), port, type=socket.SOCK_STREAM, proto=socket.IPPROTO_TCP)[0]
    # proto IPPROTO_TCP, so asyncio sets TCP_NODELAY on accepted connections (with proto 0 it does not,
    # and every small reply waits ~40 ms for a delayed ACK)
    sock = socket.socket(info[0], info[1], info[2])
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    try:
        sock.bind(info[4])
    except OSError:
        sock.close()
        raise
    sock.set_inheritable(True)
    return sock


def warm_imports() -> None:
    """Import now what Gradio imports on the first call (matplotlib, anyio's asyncio backend).

    Done on the server's event loop, those imports made the first e-stop press take ~1-2 s.
    """
    import anyio._backends._asyncio  # noqa: F401
    from gradio.utils import MatplotlibBackendMananger
    with MatplotlibBackendMananger():
        pass


def serve(demo: gr.Blocks, cfg: GuiConfig, auth: tuple[str, str] | None, look: dict[str, Any],
          start_timeout_s: float = 60.0) -> PageServer:
    """Serve a built page (``demo.nac_page``) in a background thread behind the hardening middleware.

    ``look`` holds the page's css/head/theme for Gradio; ``cfg.port`` 0 binds any free port.
    """
    import uvicorn
    from fastapi import FastAPI
    from gradio.http_server import Server
    from starlette.middleware import Middleware

    page: PageConfig = demo.nac_page.page  # type: ignore[attr-defined]
    throttle = LoginThrottle(ThrottleConfig(max_failures=page.login_max_failures, lock_s=page.login_lock_s,
                                            max_lock_s=page.login_max_lock_s)) if auth else None
    hardening = Hardening(throttle=throttle, uploads=False)
    demo.queue(default_concurrency_limit=None)
    demo._queue.max_thread_count = page.queue_slots     # events run at once (async chats hold no thread)
    outer = FastAPI(middleware=[Middleware(HardeningMiddleware, hardening=hardening)],
                    docs_url=None, redoc_url=None, openapi_url=None)
    sock = _bind(cfg.host, cfg.port)
    port = int(sock.getsockname()[1])
    gr.mount_gradio_app(outer, demo, path="", server_name=cfg.host, server_port=port,
                        auth=ThrottledAuth(auth[0], auth[1], throttle) if auth else None,
                        allowed_paths=[], show_error=False, ssr_mode=False, mcp_server=False,
                        enable_monitoring=False, max_file_size="1mb", footer_links=["api"], run_history=False,
                        **look)
    server = Server(uvicorn.Config(app=outer, host=cfg.host, port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, name="nacgui-server", daemon=True)
    thread.start()
    deadline = time.monotonic() + start_timeout_s
    while not server.started:
        if not thread.is_alive() or time.monotonic() > deadline:
            server.should_exit = True
            sock.close()
            demo.nac_page.node.destroy()  # type: ignore[attr-defined]
            raise RuntimeError(f"the page server did not start on {cfg.host}:{port}")
        time.sleep(0.01)
    running = PageServer(demo, server, thread, cfg.host, port, hardening)
    if auth is None:                  # with a login every call needs a session first; the page's own timers warm it
        _warm_up(running.local_url)
    demo.nac_server = running  # type: ignore[attr-defined]
    _LAUNCHED.append(running)
    return running


def close_all() -> None:
    """Stop every page started by launch() in this process (tests, shutdown)."""
    while _LAUNCHED:
        try:
            _LAUNCHED.pop().close()
        except Exception:
            log.exception("error closing the page")
