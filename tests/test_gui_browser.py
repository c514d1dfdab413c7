"""The page in a real browser (Debian's headless Chromium via Playwright) against a running `nacbot run`.

Tests run in file order on one robot: describe, conversation-mode refusal, two tabs,
clarification buttons + e-stop mid-motion, then a full navigation to the red box.
Screenshots go to artifacts/screenshots/.
"""
from __future__ import annotations

import math
import os
import re
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

pw_api = pytest.importorskip("playwright.sync_api", reason="pip install playwright==1.66.0 (never `playwright install`)")
CHROMIUM = "/usr/bin/chromium"
if not os.path.exists(CHROMIUM):
    pytest.skip(f"{CHROMIUM} not installed", allow_module_level=True)

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "artifacts" / "screenshots"
NACBOT = Path(sys.executable).with_name("nacbot")
CHROME_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]
START_WALL_S = 240.0       # s: world + models start on 2 shared CPU cores
NAV_WALL_S = 360.0         # s: drive across the demo scene at real time


def _page_url(log_path: Path) -> str | None:
    """The URL `nacbot run` printed once its server bound the port (`--port 0`: any free one)."""
    m = re.search(r"nacbot: page at (http://\S+)", log_path.read_text(errors="replace"))
    return m.group(1) if m else None


@pytest.fixture(scope="module")
def server():
    """`nacbot run --port 0` (the server binds a free port itself and prints it); always killed at the end."""
    SHOTS.mkdir(parents=True, exist_ok=True)
    log_path = SHOTS.parent / "nacbot_run.log"
    log = open(log_path, "w")
    env = dict(os.environ, HF_HUB_OFFLINE="1")
    env.pop("NACBOT_AUTH", None)
    proc = subprocess.Popen([str(NACBOT), "run", "--host", "127.0.0.1", "--port", "0", "--no-memory"], cwd=ROOT,
                            stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + START_WALL_S
        url = None
        while True:
            if proc.poll() is not None:
                log.flush()
                pytest.fail(f"nacbot run exited with {proc.returncode}:\n" + log_path.read_text()[-3000:])
            url = url or _page_url(log_path)
            if url:
                try:
                    with urllib.request.urlopen(url + "config", timeout=5) as r:
                        if r.status == 200:
                            break
                except OSError:
                    pass
            if time.monotonic() > deadline:
                pytest.fail(f"page not up after {START_WALL_S:.0f} s:\n" + log_path.read_text()[-3000:])
            time.sleep(1.0)
        yield url
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=10)
        log.close()


@pytest.fixture(scope="module")
def browser():
    with pw_api.sync_playwright() as pw:
        br = pw.chromium.launch(executable_path=CHROMIUM, args=CHROME_ARGS)
        try:
            yield br
        finally:
            br.close()


@pytest.fixture(scope="module")
def page(server, browser):
    pg = browser.new_page(viewport={"width": 1400, "height": 1050})
    pg.goto(server, wait_until="domcontentloaded")
    pg.wait_for_selector("#msg textarea", timeout=60_000)
    pg.wait_for_selector("#nac-pose[data-x]", timeout=120_000)   # odometry reached the page
    yield pg
    pg.close()


# ---------------------------------------------------------------- helpers
def shot(pg, name: str) -> None:
    pg.screenshot(path=str(SHOTS / f"{name}.png"), full_page=True)


def send(pg, text: str) -> None:
    box = pg.locator("#msg textarea")
    box.fill(text)
    box.press("Enter")


def bot_texts(pg) -> list[str]:
    return pg.locator('#chat [data-testid="bot"]').all_inner_texts()


def wait_bot(pg, n_before: int, contains: str | None = None, timeout_s: float = 60.0) -> str:
    """Wait for a new bot message (optionally containing `contains`); returns all new bot text."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        new = bot_texts(pg)[n_before:]
        joined = "\n".join(new)
        if new and (contains is None or contains.lower() in joined.lower()):
            return joined
        pg.wait_for_timeout(250)
    shot(pg, "failed_wait_bot")
    raise AssertionError(f"no bot reply containing {contains!r} in {timeout_s} s; chat ends: {bot_texts(pg)[-3:]}")


def pose(pg) -> tuple[float, float, float]:
    el = pg.locator("#nac-pose")
    return tuple(float(el.get_attribute(k)) for k in ("data-x", "data-y", "data-yaw"))  # type: ignore[return-value]


def state(pg) -> str:
    return pg.get_attribute("#nac-status", "data-state") or ""


def wait_state(pg, states: set[str], timeout_s: float) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        s = state(pg)
        if s in states:
            return s
        pg.wait_for_timeout(500)
    shot(pg, "failed_wait_state")
    raise AssertionError(f"status stayed {state(pg)!r}, wanted one of {sorted(states)}; "
                         f"chat ends: {bot_texts(pg)[-2:]}")


def dist(a, b) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


# ---------------------------------------------------------------- tests
def test_page_shows_badges_camera_and_map(page):
    header = page.inner_text("#nac-header")
    assert "perception: simulator ground truth" in header
    page.wait_for_function("() => document.querySelector('#camera img') && document.querySelector('#map img')",
                           timeout=60_000)
    shot(page, "01_start")


def test_what_do_you_see_has_answer_and_thumbnail(page):
    n, imgs = len(bot_texts(page)), page.locator("#chat img").count()
    send(page, "what do you see")
    text = wait_bot(page, n, timeout_s=90)
    assert "simulator ground truth" in text
    page.wait_for_function(f"() => document.querySelectorAll('#chat img').length > {imgs}", timeout=30_000)
    shot(page, "02_what_do_you_see")


def test_conversation_mode_refuses_motion(page):
    before = pose(page)
    page.get_by_label("Conversation", exact=True).check()
    n = len(bot_texts(page))
    send(page, "go to the red box")
    wait_bot(page, n, contains="conversation mode", timeout_s=30)    # the LLMNode answers, does not move
    page.wait_for_timeout(3000)
    assert dist(pose(page), before) < 0.05
    shot(page, "03_conversation_refuses")
    page.get_by_label("Navigation", exact=True).check()


def test_two_tabs_share_robot_and_conversation(page, browser, server):
    ctx = browser.new_context(viewport={"width": 1400, "height": 1050})
    tab2 = ctx.new_page()
    try:
        tab2.goto(server, wait_until="domcontentloaded")
        tab2.wait_for_selector("#nac-pose[data-x]", timeout=60_000)
        tab2.wait_for_function("() => (document.querySelector('#chat') || {innerText: ''}).innerText.includes('conversation mode')",
                               timeout=30_000)
        n1 = len(bot_texts(page))
        send(tab2, "where are you")
        wait_bot(page, n1, timeout_s=60)          # tab 1 sees tab 2's turn
        assert "where are you" in page.inner_text("#chat")
        assert dist(pose(page), pose(tab2)) < 0.05
        imgs = ("() => ['#camera img', '#map img'].map(s => { const i = document.querySelector(s);"
                " return i ? i.naturalWidth : -1; })")
        deadline = time.monotonic() + 90  # a readiness wait: the first frame can take long on a loaded CPU
        while min(tab2.evaluate(imgs)) <= 0:                    # tab 2 shows the live camera and map too
            assert time.monotonic() < deadline, (tab2.evaluate(imgs), tab2.inner_html("#camera")[:400])
            tab2.wait_for_timeout(500)
        shot(tab2, "04_second_tab")
    finally:
        ctx.close()


def test_clarify_buttons_then_estop_mid_motion(page):
    n = len(bot_texts(page))
    send(page, "go to the chair")
    wait_bot(page, n, timeout_s=60)
    page.wait_for_selector(".nac-choice:visible", timeout=30_000)
    choices = page.locator(".nac-choice:visible").all_inner_texts()
    assert len(choices) >= 2, choices
    shot(page, "05_clarify_choices")
    start = pose(page)
    page.locator(".nac-choice:visible").first.click()
    deadline = time.monotonic() + 120
    while dist(pose(page), start) < 0.15:                    # the robot is moving for the chosen chair
        assert time.monotonic() < deadline, f"robot did not move; status {state(page)}"
        page.wait_for_timeout(300)
    assert page.locator(".nac-choice:visible").count() == 0   # resolved: buttons gone
    page.click("#estop")
    page.wait_for_selector("#nac-estop-on", timeout=10_000)
    page.wait_for_timeout(2500)                              # braking
    p1 = pose(page)
    page.wait_for_timeout(3000)
    p2 = pose(page)
    shot(page, "06_estop")
    assert dist(p1, p2) < 0.03, (p1, p2)
    assert state(page) not in {"navigating", "moving", "rotating"}
    page.click("#release")
    page.wait_for_selector("#nac-estop-on", state="detached", timeout=10_000)


def test_go_to_red_box_succeeds_and_marker_moves(page):
    map_before = page.locator("#map img").screenshot()
    start = pose(page)
    n = len(bot_texts(page))
    send(page, "go to the red box")
    wait_bot(page, n, timeout_s=60)
    # The red box is out of view at the start: the robot may ask before searching; say yes.
    active = {"planning", "navigating", "searching", "rotating", "moving"}
    deadline, answered = time.monotonic() + 90, False
    while state(page) not in active:
        assert time.monotonic() < deadline, f"robot never started; chat ends: {bot_texts(page)[-2:]}"
        last = (bot_texts(page) or [""])[-1]
        if not answered and "?" in last:
            buttons = page.locator(".nac-choice:visible")
            labels = [t.lower() for t in buttons.all_inner_texts()]
            yes = [i for i, t in enumerate(labels) if t.startswith(("yes", "search", "ok"))]
            if labels:
                buttons.nth(yes[0] if yes else 0).click()
            else:
                send(page, "yes")
            answered = True
        page.wait_for_timeout(500)
    shot(page, "07_navigating")
    final = wait_state(page, {"succeeded", "failed", "canceled"}, NAV_WALL_S)
    shot(page, "08_red_box_done")
    assert final == "succeeded", page.inner_text("#nac-status")
    end = pose(page)
    assert dist(start, end) > 0.5, (start, end)            # the robot marker moved
    page.wait_for_timeout(1500)
    assert page.locator("#map img").screenshot() != map_before
