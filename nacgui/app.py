"""The Gradio page (NACGUI): chat with modes, live camera, live map, task status, e-stop, `chat` API."""
from __future__ import annotations

import ipaddress
import logging
import math
import os
import sys
from typing import Any

import gradio as gr

from agent.config import GuiConfig
from nacgui.config import PageConfig
from nacgui.gui_node import GuiNode, Turn
from nacgui.modes import (CONVERSATION, MODES, MOTION_INTENTS, NAVIGATION, REFUSAL, backend_labels,
                          intent_of, provenance_note, system_backends)
from nacgui.views import MapCache, badges_html, camera_view, chat_messages, reply_text, status_html

log = logging.getLogger("nacbot.nacgui")
_LAUNCHED: list[gr.Blocks] = []

CSS = """
#nac-header {display:flex; gap:.5em; align-items:center; flex-wrap:wrap}
.nac-title {font-size:1.5em; font-weight:700; margin-right:.6em}
.nac-badge {background:#eef; border:1px solid #99c; border-radius:1em; padding:.15em .7em; font-size:.9em}
#estop {min-height:84px; font-size:1.7em !important; font-weight:800; background:#c00 !important; color:#fff !important}
#nac-status {font-size:1.0em; line-height:1.6}
.nac-state {display:inline-block; font-weight:700; padding:.1em .6em; border-radius:.4em; background:#ddd}
.nac-state-succeeded {background:#bfe8c4} .nac-state-failed {background:#f6c1c1}
.nac-state-canceled {background:#f3dfb0} .nac-state-navigating, .nac-state-planning {background:#c7dcf7}
.nac-estop-on {color:#fff; background:#a0f; font-weight:700; padding:.2em .5em; margin:.3em 0}
.nac-bar {height:10px; background:#eee; border-radius:5px; margin:.4em 0; overflow:hidden}
.nac-bar > div {height:100%; background:#3a7be0}
.nac-thumb img {max-width:256px}
"""
# Escape anywhere on the page presses the emergency stop.
HEAD = """<script>
document.addEventListener('keydown', (e) => {
  if (e.key === 'Escape') { const b = document.querySelector('#estop'); if (b) b.click(); }
});
</script>"""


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
    """--auth from the config, else NACBOT_AUTH=user:pass from the environment."""
    if cfg.auth is not None:
        user, pw = cfg.auth
    elif os.environ.get("NACBOT_AUTH"):
        raw = os.environ["NACBOT_AUTH"]
        if ":" not in raw:
            raise ValueError("NACBOT_AUTH must be user:password")
        user, pw = raw.split(":", 1)
    else:
        return None
    if not user or not pw:
        raise ValueError("page auth needs a non-empty user and password")
    return (user, pw)


class Page:
    """The handlers behind the page; one per app, shared by all tabs (state lives in the GuiNode)."""

    def __init__(self, node: GuiNode, cfg: GuiConfig, page: PageConfig, llm: str, perception: str):
        self.node, self.cfg, self.page = node, cfg, page
        self.llm, self.perception = llm, perception
        self.note = provenance_note(llm, perception)
        self.maps = MapCache(node, page.map_px, page.map_min_render_s)

    # ------------------------------------------------------------ conversation
    def submit(self, text: str | None, mode: str) -> Turn | None:
        """Handle one user utterance: refuse, note or publish it; the Turn when it was published."""
        text = (text or "").strip()
        if not text:
            return None
        if len(text) > self.page.max_message_chars:
            self.node.note(text[:80] + "…", f"That message is too long (over {self.page.max_message_chars} characters).", "error")
            return None
        if mode not in MODES:
            self.node.note(text, f"Unknown mode {mode!r}; choose one of: {', '.join(MODES)}.", "error")
            return None
        intent = intent_of(text)
        if mode == CONVERSATION and intent in MOTION_INTENTS:
            self.node.note(text, REFUSAL, "answer")
            return None
        return self.node.send(text, snapshot=(intent == "describe"))

    def chat_update(self, seen: int) -> list[Any]:
        """Outputs for [chatbot, seen, *choice buttons]; all skipped when nothing changed."""
        version, entries, choices = self.node.conversation()
        if version == seen:
            return [gr.skip()] * (2 + self.page.max_choices)
        msgs = chat_messages(entries, self.note, self.page.thumb_px)
        buttons = [gr.update(value=choices[i], visible=True) if i < len(choices) else gr.update(visible=False)
                   for i in range(self.page.max_choices)]
        return [msgs, version, *buttons]

    def on_user(self, text: str | None, mode: str, seen: int) -> list[Any]:
        self.submit(text, mode)
        return ["", *self.chat_update(-1)]

    def api_chat(self, message: str, mode: str = NAVIGATION) -> str:
        """Send one message and block until the robot's final reply; returns its text."""
        if not isinstance(message, str) or not message.strip():
            return "Please type a message."
        before = self.node.conversation()[0]
        turn = self.submit(message, mode)
        if turn is None:   # refused or rejected by the page: the page's own note is the reply
            _, entries, _ = self.node.conversation()
            last = entries[-1] if entries and self.node.version > before else None
            return reply_text(last, self.note) if last is not None else "Please type a message."
        final = self.node.wait_final(turn, self.cfg.reply_timeout)
        if final is None:
            return f"Timed out after {self.cfg.reply_timeout:.0f} s waiting for the robot's reply."
        return reply_text(final, self.note)

    # ------------------------------------------------------------ live view
    def view_update(self, cam_seen: float, map_seen: int) -> list[Any]:
        """Outputs for [camera, map, status, cam_seen, map_seen]; unchanged images are skipped."""
        cam = self.node.annotated if self.node.frame_is_annotated() else self.node.camera
        cam_key = cam[1] if cam is not None else 0.0
        cam_out = camera_view(self.node) if cam_key != cam_seen or cam is None else gr.skip()
        key, img, _ = self.maps.get()
        map_out = img if key != map_seen else gr.skip()
        return [cam_out, map_out, status_html(self.node), cam_key, key]

    def on_map_click(self, mode: str, evt: gr.SelectData) -> list[Any]:
        """A click on the map sends a /goal_pose there, heading away from the robot (RViz 2D Goal Pose)."""
        _, _, view = self.maps.get()
        idx = getattr(evt, "index", None)
        if view is None:
            self.node.note(None, "No map yet: I can't place a goal.", "error")
        elif not (isinstance(idx, (list, tuple)) and len(idx) == 2):
            self.node.note(None, "I couldn't read where you clicked on the map.", "error")
        elif mode == CONVERSATION:
            self.node.note("(map click)", REFUSAL, "answer")
        else:
            x, y = view.to_map(float(idx[0]), float(idx[1]))
            pose = self.node.pose
            yaw = math.atan2(y - pose[1], x - pose[0]) if pose is not None else 0.0
            self.node.send_goal(x, y, yaw)
            self.node.note(f"(map click) go to x={x:.2f} m, y={y:.2f} m",
                           f"Goal sent: x={x:.2f} m, y={y:.2f} m, heading {math.degrees(yaw):.0f}°.", "note")
        return self.chat_update(-1)

    def on_estop(self) -> str:
        self.node.estop(True)
        self.node.note(None, "EMERGENCY STOP pressed: halting now.", "note")
        return status_html(self.node)

    def on_release(self) -> str:
        self.node.estop(False)
        self.node.note(None, "Emergency stop released.", "note")
        return status_html(self.node)


def build_app(system: Any, cfg: GuiConfig) -> gr.Blocks:
    """Build the page on `system.bus` (already started); the GuiNode is at `app.nac_page.node`."""
    page = PageConfig.from_extra(cfg.extra)
    llm, perception = system_backends(system)
    node = GuiNode(system.bus, page)
    p = Page(node, cfg, page, llm, perception)
    cache = (int(page.cache_clean_s), int(page.cache_max_age_s))   # live images would fill gradio's cache
    with gr.Blocks(title=page.title, analytics_enabled=False, delete_cache=cache) as demo:
        gr.HTML(badges_html(backend_labels(llm, perception), page.title))
        seen = gr.State(-1)
        cam_seen = gr.State(-1.0)
        map_seen = gr.State(-1)
        with gr.Row():
            with gr.Column(scale=3):
                mode = gr.Radio(list(MODES), value=NAVIGATION, label="Mode", elem_id="mode",
                                info="Navigation: I may move. Conversation: I only answer.")
                chatbot = gr.Chatbot(label="Conversation", elem_id="chat", height=480, feedback_options=None,
                                     buttons=["copy"], placeholder="Ask me what I see, or tell me where to go.")
                with gr.Row(elem_id="choices"):
                    choice_btns = [gr.Button(visible=False, size="sm", elem_classes=["nac-choice"])
                                   for _ in range(page.max_choices)]
                with gr.Row():
                    msg = gr.Textbox(show_label=False, placeholder="e.g. what do you see / go to the red box",
                                     elem_id="msg", scale=6, max_lines=3, submit_btn=False)
                    send = gr.Button("Send", variant="primary", elem_id="send", scale=1)
            with gr.Column(scale=2):
                estop = gr.Button("EMERGENCY STOP", variant="stop", elem_id="estop")
                release = gr.Button("release e-stop", size="sm", elem_id="release")
                status = gr.HTML(status_html(node), elem_id="status-box")
                camera = gr.Image(label="Camera", interactive=False, elem_id="camera", format=page.camera_format,
                                  buttons=["fullscreen"])
                live_map = gr.Image(label="Map (click to send a goal)", interactive=False, elem_id="map",
                                    format="png", buttons=["fullscreen"])
        chat_outs = [chatbot, seen, *choice_btns]
        fast = dict(concurrency_limit=None, show_progress="hidden", trigger_mode="multiple")
        for ev in (msg.submit, send.click):
            ev(p.on_user, [msg, mode, seen], [msg, *chat_outs], api_visibility="private", **fast)
        for b in choice_btns:
            b.click(p.on_user, [b, mode, seen], [msg, *chat_outs], api_visibility="private", **fast)
        estop.click(p.on_estop, None, status, queue=False, api_name="estop", show_progress="hidden")
        release.click(p.on_release, None, status, queue=False, api_name="release_estop", show_progress="hidden")
        live_map.select(p.on_map_click, [mode], chat_outs, api_visibility="private", **fast)
        chat_timer = gr.Timer(page.chat_refresh_s)
        chat_timer.tick(p.chat_update, [seen], chat_outs, api_visibility="private", **fast)
        view_timer = gr.Timer(page.refresh_s)
        view_timer.tick(p.view_update, [cam_seen, map_seen], [camera, live_map, status, cam_seen, map_seen],
                        api_visibility="private", **fast)
        demo.load(p.chat_update, [seen], chat_outs, api_visibility="private", **fast)
        gr.api(p.api_chat, api_name="chat", concurrency_limit=None)
    demo.nac_page = p  # type: ignore[attr-defined]
    return demo


def launch(system: Any, cfg: GuiConfig) -> None:
    """Start the page server in a background thread (non-blocking); warns when not on loopback."""
    auth = resolve_auth(cfg)
    msg = exposure_warning(cfg.host, auth)
    if msg:
        print(msg, file=sys.stderr, flush=True)
        log.warning(msg)
    demo = build_app(system, cfg)
    demo.queue(default_concurrency_limit=None)
    demo.launch(server_name=cfg.host, server_port=cfg.port, share=False, allowed_paths=[], auth=auth,
                prevent_thread_lock=True, inbrowser=False, quiet=True, show_error=False, ssr_mode=False,
                mcp_server=False, enable_monitoring=False, max_file_size="1mb", css=CSS, head=HEAD,
                theme=gr.themes.Soft(font=["system-ui", "sans-serif"], font_mono=["monospace"]))
    _LAUNCHED.append(demo)


def close_all() -> None:
    """Stop every page started by launch() in this process (tests, shutdown)."""
    while _LAUNCHED:
        demo = _LAUNCHED.pop()
        try:
            demo.nac_page.node.destroy()  # type: ignore[attr-defined]
            demo.close()
        except Exception:
            log.exception("error closing the page")
