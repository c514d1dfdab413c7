"""The page's handlers and server: modes, `chat` API, map clicks, e-stop, auth, no file exposure."""
from __future__ import annotations

import math
import socket
import time
import urllib.error
import urllib.request

import gradio as gr
import numpy as np
import pytest

from agent.bus import LATCHED_QOS, InProcBus
from agent.config import GuiConfig, SystemConfig
from agent.launcher import System
from agent.msgs import Bool, OccupancyGrid, Odometry, PoseStamped, String, json_msg
from agent.node import Node
from nacgui.app import build_app, close_all, exposure_warning, is_loopback, launch, resolve_auth


class ScriptedReplies(Node):
    """Answers /nac/user_text with documented /nac/reply messages and records all publications."""

    def __init__(self, bus):
        super().__init__("scripted", bus)
        self.texts: list[str] = []
        self.estops: list[bool] = []
        self.goals: list[PoseStamped] = []
        self.pub = self.create_publisher(String, "/nac/reply")
        self.create_subscription(String, "/nac/user_text", self._on_text)
        self.create_subscription(Bool, "/estop", lambda m: self.estops.append(m.data))
        self.create_subscription(PoseStamped, "/goal_pose", self.goals.append)

    def _on_text(self, msg: String) -> None:
        self.texts.append(msg.data)
        n = len(self.texts)
        self.pub.publish(json_msg({"text": "working on it", "kind": "ack", "task_id": n, "final": False}))
        self.pub.publish(json_msg({"text": f"you said: {msg.data}", "kind": "answer", "task_id": n,
                                   "final": True, "sources": ["faq.md"]}))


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


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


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


def test_conversation_mode_refuses_motion_navigation_mode_sends(page):
    p, scripted, bus = page
    assert p.submit("go to the red box", "Conversation") is None
    _, entries, _ = p.node.conversation()
    assert "switch to navigation mode to let me move" in entries[-1].text
    assert "hello" in p.api_chat("hello", "Conversation")   # non-motion still answered
    assert scripted.texts == ["hello"]
    turn = p.submit("go to the red box", "Navigation")
    assert p.node.wait_final(turn, 10.0) is not None
    assert scripted.texts == ["hello", "go to the red box"]
    assert "Unknown mode" in p.api_chat("hi", "Sleep")


def test_api_chat_reply_names_backends_and_sources(page):
    p, _, _ = page
    out = p.api_chat("what is your name")
    assert out.startswith("you said: what is your name")
    assert "Sources: faq.md" in out and "perception: simulator ground truth" in out
    assert p.api_chat("   ") == "Please type a message."
    assert "too long" in p.api_chat("x" * 5000)


def test_tabs_share_the_conversation_and_skip_when_unchanged(page):
    p, _, _ = page
    p.api_chat("first")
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


def test_server_with_auth_serves_no_files_and_chat_api(monkeypatch):
    from gradio_client import Client
    monkeypatch.delenv("NACBOT_AUTH", raising=False)
    bus = InProcBus(realtime_factor=None)
    scripted = ScriptedReplies(bus)
    bus.start()
    port = free_port()
    try:
        launch(make_system(bus), GuiConfig(port=port, auth=("ann", "pw")))
        base = f"http://127.0.0.1:{port}"
        code, _ = _status(base + "/config")
        assert code == 401                                  # password required
        for path in ("/etc/passwd", "/work/main/pyproject.toml"):
            code, body = _status(f"{base}/gradio_api/file={path}")
            assert code in (401, 403, 404) and b"root:" not in body and b"[project]" not in body
        client = Client(base + "/", auth=("ann", "pw"), verbose=False)
        out = client.predict("ping", api_name="/chat")
        assert out.startswith("you said: ping") and "simulator ground truth" in out
        client.predict(api_name="/estop")
        assert until(lambda: scripted.estops) and scripted.estops == [True]
    finally:
        close_all()
        scripted.destroy()
        bus.shutdown()
