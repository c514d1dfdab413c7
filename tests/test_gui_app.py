"""The page's handlers and server: modes, `chat` API, map clicks, e-stop, auth, no file exposure."""
from __future__ import annotations

import asyncio
import json
import math
import os
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

import gradio as gr
import numpy as np
import pytest

from agent.core.bus import LATCHED_QOS, InProcBus
from agent.config import GuiConfig, SystemConfig
from agent.launcher import System
from agent.core.msgs import Bool, OccupancyGrid, Odometry, PoseStamped, String, json_msg
from agent.core.node import Node
from nacgui.app import build_app, close_all, launch
from nacgui.server import exposure_warning, is_loopback, resolve_auth
from nacgui.security import LoginThrottle, ThrottleConfig, ThrottledAuth, read_auth_file

os.environ.setdefault("GRADIO_ANALYTICS_ENABLED", "False")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class ScriptedReplies(Node):
    """Answers /nac/user_text envelopes with documented /nac/reply messages (in_reply_to = the id).

    `hold=True` keeps the requests unanswered until `release()` (a robot that is busy thinking).
    """

    def __init__(self, bus, hold: bool = False):
        super().__init__("scripted", bus)
        self.texts: list[str] = []
        self.envs: list[dict] = []
        self.estops: list[bool] = []
        self.goals: list[PoseStamped] = []
        self.hold, self.held = hold, []
        self.choices: list[dict] = []                # offered on a clarify reply to "go to the chair"
        self.pub = self.create_publisher(String, "/nac/reply")
        self.create_subscription(String, "/nac/user_text", self._on_text)
        self.create_subscription(Bool, "/estop", lambda m: self.estops.append(m.data))
        self.create_subscription(PoseStamped, "/goal_pose", self.goals.append)

    def _on_text(self, msg: String) -> None:
        env = json.loads(msg.data)
        self.envs.append(env)
        self.texts.append(env["text"])
        if self.hold:
            self.held.append(env)
        else:
            self.answer(env)

    def answer(self, env: dict) -> None:
        n, rid = len(self.texts), env["id"]
        self.pub.publish(json_msg({"text": "working on it", "kind": "ack", "task_id": n, "final": False,
                                   "in_reply_to": rid}))
        if env.get("choice"):
            text, kind, extra = f"you chose {env['choice']}", "answer", {}
        elif env["text"] == "go to the chair" and self.choices:
            text, kind, extra = "Which chair?", "clarify", {"choices": self.choices}
        else:
            mode = f" ({env['mode']} mode)" if env.get("mode") else ""
            text, kind, extra = f"you said: {env['text']}{mode}", "answer", {"sources": ["faq.md"]}
        self.pub.publish(json_msg({"text": text, "kind": kind, "task_id": n, "final": True, "in_reply_to": rid,
                                   **extra}))

    def release(self, reverse: bool = True) -> None:
        """Answer the held requests (last asked first by default); safe from any thread."""
        held, self.held = self.held, []
        for env in (reversed(held) if reverse else held):
            self.answer(env)


def make_system(bus) -> System:
    system = System(SystemConfig(llm="rules", perception="oracle"))
    system.bus = bus
    return system


def until(pred, wall_s: float = 5.0) -> bool:
    """Wait (wall clock) for the bus thread to deliver; returns the predicate's value."""
    end = time.monotonic() + wall_s
    while not pred() and time.monotonic() < end:
        time.sleep(0.01)
    return bool(pred())


def chat(p, message: str, mode: str = "Navigation") -> str:
    """The `chat` API handler (a coroutine: it awaits the reply on an event loop, holding no thread)."""
    return asyncio.run(p.api_chat(message, mode))


def client(url: str, **kw):
    from gradio_client import Client
    return Client(url, verbose=False, analytics_enabled=False, **kw)


@pytest.fixture()
def page():
    bus = InProcBus(realtime_factor=None)
    scripted = ScriptedReplies(bus)
    bus.start()
    demo = build_app(make_system(bus), GuiConfig())
    yield demo.nac_page, scripted, bus
    demo.nac_page.node.destroy()
    scripted.destroy()
    bus.shutdown()


def test_mode_travels_in_the_envelope_and_the_page_parses_no_language(page):
    p, scripted, bus = page
    assert "(conversation mode)" in chat(p, "go to the red box", "Conversation")
    assert chat(p, "go to the red box").startswith("you said: go to the red box")
    assert "mode" not in scripted.envs[-1]
    assert scripted.envs[0]["mode"] == "conversation" and scripted.envs[0]["text"] == "go to the red box"
    assert "Unknown mode" in chat(p, "hi", "Sleep") and len(scripted.envs) == 2     # refused by the page
    # the LLMNode enforces the mode; the page does not import the language stack to guess motion
    out = subprocess.run([sys.executable, "-c", "import sys, nacgui.app, nacgui.modes; "
                          "print(sorted(m for m in sys.modules if m.startswith('agent.llm')))"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "[]"


def test_api_chat_reply_names_backends_and_sources(page):
    p, _, _ = page
    out = chat(p, "what is your name")
    assert out.startswith("you said: what is your name")
    assert "Sources: faq.md" in out and "perception: simulator ground truth" in out
    assert chat(p, "   ") == "Please type a message."
    assert "too long" in chat(p, "x" * 5000)


def test_choice_buttons_send_the_choice_id_not_the_label(page):
    p, scripted, bus = page
    scripted.choices = [{"id": "chair_1", "text": "the chair by the window"},
                        {"id": "chair_7", "text": "go to the red box"}]      # a label that reads like a command
    p.on_user("go to the chair", "Navigation", -1)
    assert until(lambda: p.node.open_choices())
    outs = p.chat_update(-1)
    shown = outs[2]
    assert shown == [["chair_1", "the chair by the window"], ["chair_7", "go to the red box"]]
    assert outs[3]["value"] == "the chair by the window" and outs[4]["value"] == "go to the red box"
    p.on_choice(1, shown, "Navigation")
    assert until(lambda: len(scripted.envs) == 2)
    env = scripted.envs[1]
    assert env["choice"] == "chair_7" and env["text"] == "go to the red box" and env["id"] != scripted.envs[0]["id"]
    assert until(lambda: p.node.conversation()[1][-1].text == "you chose chair_7")
    p.on_choice(5, shown, "Navigation")                       # no such button: nothing is sent
    assert "no longer open" in p.node.conversation()[1][-1].text and len(scripted.envs) == 2


def test_tabs_share_the_conversation_and_skip_when_unchanged(page):
    p, _, _ = page
    chat(p, "first")
    tab1 = p.chat_update(-1)
    tab2 = p.chat_update(-1)
    assert tab1[0] == tab2[0] and tab1[1] == tab2[1]
    texts = [m["content"] for m in tab1[0]]
    assert texts[0] == "first" and any("you said: first" in t for t in texts)
    again = p.chat_update(tab1[1])
    assert all(isinstance(x, type(gr.skip())) for x in again)


def test_map_click_sends_goal_and_estop(page):
    p, scripted, bus = page
    g = OccupancyGrid()
    g.info.width, g.info.height, g.info.resolution = 40, 20, 0.1
    g.info.origin.position.x, g.info.origin.position.y = -1.0, -2.0
    g.data = np.zeros(800, np.int8)
    bus.publish("/map", g, LATCHED_QOS)
    od = Odometry()
    bus.publish("/odom", od)
    assert until(lambda: p.node.map is not None and p.node.pose is not None)
    _, _, view = p.maps.get()
    u, v = view.to_px(2.0, -1.0)
    p.on_map_click("Navigation", gr.SelectData(None, {"index": [u, v], "value": None}))
    assert until(lambda: scripted.goals)
    goal = scripted.goals[0]
    assert (goal.pose.position.x, goal.pose.position.y) == pytest.approx((2.0, -1.0), abs=0.02)
    assert goal.pose.orientation.yaw() == pytest.approx(math.atan2(-1.0, 2.0), abs=0.02)
    p.on_map_click("Conversation", gr.SelectData(None, {"index": [u, v], "value": None}))
    assert "switch to navigation mode" in p.node.conversation()[1][-1].text
    html = p.on_estop()
    assert "EMERGENCY STOP ENGAGED" in html
    assert until(lambda: scripted.estops)
    assert scripted.estops == [True] and len(scripted.goals) == 1


def test_loopback_auth_and_warning(monkeypatch):
    assert is_loopback("127.0.0.1") and is_loopback("localhost") and is_loopback("::1")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.5") and not is_loopback("robot.lan")
    assert exposure_warning("127.0.0.1", None) is None
    assert "use --auth" in exposure_warning("0.0.0.0", None)
    assert "password-protected" in exposure_warning("0.0.0.0", ("u", "p"))
    monkeypatch.delenv("NACBOT_AUTH", raising=False)
    assert resolve_auth(GuiConfig()) is None
    monkeypatch.setenv("NACBOT_AUTH", "ann:s3cret:x")
    assert resolve_auth(GuiConfig()) == ("ann", "s3cret:x")
    assert resolve_auth(GuiConfig(auth=("bob", "pw"))) == ("bob", "pw")
    monkeypatch.setenv("NACBOT_AUTH", "nocolon")
    with pytest.raises(ValueError, match="user:password"):
        resolve_auth(GuiConfig())


def _status(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


@pytest.fixture()
def served(monkeypatch):
    """A real page server on a port it binds itself (port 0), over a bus with scripted replies."""
    monkeypatch.delenv("NACBOT_AUTH", raising=False)
    made = []

    def make(hold: bool = False, **gui):
        bus = InProcBus(realtime_factor=None)
        scripted = ScriptedReplies(bus, hold=hold)
        bus.start()
        server = launch(make_system(bus), GuiConfig(port=0, **gui))
        made.append((bus, scripted))
        return server, scripted, bus

    yield make
    close_all()
    for bus, scripted in made:
        scripted.release()
        scripted.destroy()
        bus.shutdown()


def _post(url: str, data: bytes, headers: dict | None = None) -> tuple[int, dict, bytes]:
    req = urllib.request.Request(url, data=data, method="POST", headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


def _login(base: str, user: str, pw: str) -> tuple[int, dict, bytes]:
    form = urllib.parse.urlencode({"username": user, "password": pw}).encode()
    return _post(base + "login", form, {"Content-Type": "application/x-www-form-urlencoded"})


def _upload(base: str) -> int:
    body = (b"--XX\r\nContent-Disposition: form-data; name=\"files\"; filename=\"a.txt\"\r\n"
            b"Content-Type: text/plain\r\n\r\nhello\r\n--XX--\r\n")
    return _post(base + "gradio_api/upload", body, {"Content-Type": "multipart/form-data; boundary=XX"})[0]


def test_server_with_auth_serves_no_files_and_chat_api(served):
    server, scripted, bus = served(auth=("ann", "pw"))
    assert server.port > 0 and server.url == f"http://127.0.0.1:{server.port}/"
    base = server.url
    code, _ = _status(base + "config")
    assert code == 401                                  # password required
    for path in ("/etc/passwd", "/work/main/pyproject.toml"):
        code, body = _status(f"{base}gradio_api/file={path}")
        assert code in (401, 403, 404) and b"root:" not in body and b"[project]" not in body
    assert _upload(base) == 403                         # refused before the login check
    c = client(base, auth=("ann", "pw"))
    out = c.predict("ping", api_name="/chat")
    assert out.startswith("you said: ping") and "simulator ground truth" in out
    c.predict(api_name="/estop")
    assert until(lambda: scripted.estops) and scripted.estops == [True]


def test_uploads_refused_without_auth_and_ports_are_the_servers_own(served):
    s1, _, _ = served()
    s2, _, _ = served()
    assert s1.port != s2.port and 0 not in (s1.port, s2.port)
    assert _status(s1.url + "config")[0] == 200          # no auth: the page is open...
    assert _upload(s1.url) == 403 and _upload(s2.url) == 403   # ...but takes no files
    assert s1.hardening.counts["upload_refused"] == 1


def test_logins_are_throttled_per_client_with_retry_after(served):
    server, _, _ = served(auth=("ann", "right"), extra={"login_max_failures": 3, "login_lock_s": 60.0})
    base = server.url
    assert _login(base, "ann", "right")[0] == 200
    for _ in range(3):
        assert _login(base, "ann", "guess")[0] == 400
    code, headers, body = _login(base, "ann", "right")  # locked: even the right password is refused
    assert code == 429 and int(headers["retry-after"]) > 0 and b"Too many failed logins" in body
    assert _login(base, "bob", "other")[0] == 429        # the lock is on this client, whatever the name
    assert server.hardening.counts["login_refused"] == 2


def test_login_throttle_backs_off_exponentially_per_user():
    now = [0.0]
    th = LoginThrottle(ThrottleConfig(max_failures=5, lock_s=10.0, max_lock_s=35.0), clock=lambda: now[0])
    auth = ThrottledAuth("ann", "s3cret", th)
    assert [auth("ann", "x") for _ in range(4)] == [False] * 4 and th.retry_after("user:ann") == 0.0
    assert auth("ann", "x") is False and th.retry_after("user:ann") == 10.0      # 5th failure: locked 10 s
    assert auth("ann", "s3cret") is False                                        # refused while locked
    now[0] = 10.5
    assert auth("ann", "x") is False and th.retry_after("user:ann") == 20.0      # 6th: 20 s
    now[0] = 31.0
    assert auth("ann", "x") is False and th.retry_after("user:ann") == 35.0      # capped at max_lock_s
    assert auth("bob", "s3cret") is False and th.retry_after("user:bob") == 0.0  # other names unaffected
    now[0] = 70.0
    assert auth("ann", "s3cret") is True and th.retry_after("user:ann") == 0.0   # a right login clears it
    assert th.refused == 1 and th.failed == 8
    with pytest.raises(ValueError):
        ThrottleConfig(max_failures=0)


def test_auth_from_file_env_or_argv(tmp_path, monkeypatch, capsys):
    from agent.cli import build_parser, page_auth
    f = tmp_path / "auth"
    f.write_text("# the page's login\n\nann:pa:ss\n")
    f.chmod(0o600)
    assert read_auth_file(f) == ("ann", "pa:ss")
    monkeypatch.delenv("NACBOT_AUTH", raising=False)
    args = build_parser().parse_args(["run", "--auth-file", str(f)])
    assert page_auth(args) == ("ann", "pa:ss")
    monkeypatch.setenv("NACBOT_AUTH", "env:pw")
    assert page_auth(build_parser().parse_args(["run"])) == ("env", "pw")
    assert page_auth(args) == ("ann", "pa:ss")                  # the file wins over the environment
    legacy = build_parser().parse_args(["run", "--auth", "bob:pw"])
    assert page_auth(legacy) == ("bob", "pw")
    assert "visible in the process list" in capsys.readouterr().err
    (tmp_path / "bad").write_text("no colon here\n")
    for bad in (tmp_path / "bad", tmp_path / "missing"):
        with pytest.raises(ValueError, match="auth file"):
            read_auth_file(bad)


def test_two_sessions_interleaved_each_get_their_own_answers(served):
    """Two API clients (two sessions) ask in turn; the robot answers in reverse order: no swaps."""
    server, scripted, bus = served(hold=True)
    a, b = client(server.url), client(server.url)
    jobs = []
    for i in range(4):
        jobs.append(("a", i, a.submit(f"ann asks {i}", "Navigation", api_name="/chat")))
        jobs.append(("b", i, b.submit(f"bob asks {i}", "Navigation", api_name="/chat")))
    assert until(lambda: len(scripted.held) == 8, wall_s=60)
    scripted.release(reverse=True)
    for who, i, job in jobs:
        name = "ann" if who == "a" else "bob"
        assert job.result(timeout=60).startswith(f"you said: {name} asks {i}")
    node = server.demo.nac_page.node
    sessions = {e.session for e in node.conversation()[1] if e.role == "user"}
    assert sessions == {a.session_hash, b.session_hash}
    assert len({e["id"] for e in scripted.envs}) == 8 and node.open_turns() == 0


async def _until(pred, wall_s: float = 60.0) -> bool:
    """Wait on the event loop (other tasks keep running) for the predicate; returns its value."""
    end = time.monotonic() + wall_s
    while not pred() and time.monotonic() < end:
        await asyncio.sleep(0.01)
    return bool(pred())


def test_estop_is_served_while_60_chats_wait_for_the_robot(served):
    """With 60 chats outstanding (the robot has not answered any), the e-stop calls complete and /estop
    is published, the button's direct POST and the queued call alike; only then are the chats answered,
    each with its own answer."""
    import httpx
    from nacgui.loadtest import _call, _estop_direct
    server, scripted, bus = served(hold=True)
    base = server.url

    async def scenario() -> None:
        async with httpx.AsyncClient(timeout=120, limits=httpx.Limits(max_connections=200)) as http:
            chats = [asyncio.create_task(_call(http, base, "chat", [f"question {i}", "Navigation"]))
                     for i in range(60)]
            assert await _until(lambda: len(scripted.held) == 60, 120)       # all 60 wait for the robot
            await _estop_direct(http, base)                                   # the page's button
            assert await _until(lambda: scripted.estops == [True])
            await _call(http, base, "release_estop", [])                     # queued, like gradio_client
            assert await _until(lambda: scripted.estops == [True, False])
            assert not any(c.done() for c in chats) and server.demo.nac_page.node.open_turns() == 60
            scripted.release()
            answers = await asyncio.gather(*chats)
        assert [a[0].split("\n")[0] for a in answers] == [f"you said: question {i}" for i in range(60)]

    asyncio.run(scenario())


def test_server_socket_is_bound_once_with_nodelay():
    """The page binds its listening socket itself: port 0 gets a free port with no pick-then-bind race,
    a taken port fails loudly, and accepted connections get TCP_NODELAY (asyncio sets it only for
    IPPROTO_TCP sockets; without it each small reply waited for a delayed ACK)."""
    import socket as so
    from nacgui.server import _bind
    s = _bind("127.0.0.1", 0)
    try:
        port = s.getsockname()[1]
        assert port > 0 and s.proto == so.IPPROTO_TCP and s.getsockopt(so.IPPROTO_TCP, so.TCP_NODELAY)
        s.listen()
        with pytest.raises(OSError):
            _bind("127.0.0.1", port)
    finally:
        s.close()
