"""The Gradio page (NACGUI): chat with modes, live camera, live map, task status, e-stop, `chat` API.

Every request carries its own id (the /nac/user_text envelope) and the browser session that sent it;
an answer goes back to the call whose id its `in_reply_to` names. Chat handlers never hold a worker
thread while the robot thinks (the page's submit returns at once and the timer streams the answer;
the `chat` API awaits on the event loop), and the e-stop handler runs on the event loop itself, so
it is served at once however many chats are in flight. The server binds its own socket (port 0 =
any free port, reported back), sits behind a middleware that throttles logins and refuses uploads.
"""
from __future__ import annotations

import logging
import math
import sys
from typing import Any

import gradio as gr

from nacgui.config import GuiConfig, PageConfig
from nacgui.conversation import Turn
from nacgui.gui_node import GuiNode
from nacgui.modes import (CONVERSATION, MODES, NAVIGATION, REFUSAL, backend_labels, envelope_mode,
                          provenance_note, system_backends)
from nacgui.server import PageServer, close_all, exposure_warning, ping, resolve_auth, serve, warm_imports
from nacgui.views import MapCache, badges_html, camera_view, chat_messages, reply_text, status_html

__all__ = ["Page", "PageServer", "build_app", "close_all", "launch"]  # close_all: the page's exit (page_load, tests)
log = logging.getLogger("nacbot.nacgui")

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


def _session(request: gr.Request | None) -> str | None:
    """The browser session (Gradio's session hash; an API client has its own) that sent a request."""
    return getattr(request, "session_hash", None) if request is not None else None


class Page:
    """The handlers behind the page; one per app, shared by all tabs (state lives in the GuiNode)."""

    def __init__(self, node: GuiNode, cfg: GuiConfig, page: PageConfig, llm: str, perception: str):
        self.node, self.cfg, self.page = node, cfg, page
        self.llm, self.perception = llm, perception
        self.note = provenance_note(llm, perception)
        self.maps = MapCache(node, page.map_px, page.map_min_render_s)

    # ------------------------------------------------------------ conversation
    def check(self, text: str, mode: str) -> str | None:
        """Why the page refuses this message itself (None: it goes to the robot)."""
        if len(text) > self.page.max_message_chars:
            return f"That message is too long (over {self.page.max_message_chars} characters)."
        if mode not in MODES:
            return f"Unknown mode {mode!r}; choose one of: {', '.join(MODES)}."
        return None

    def submit(self, text: str | None, mode: str, session: str | None = None,
               choice: str | None = None) -> Turn | None:
        """Publish one user utterance (mode and choice in its envelope); None when the page refused it.

        The page does not parse language: Conversation mode travels as `"mode": "conversation"` and
        the LLMNode answers without moving; a choice button sends the choice id.
        """
        text = (text or "").strip() if isinstance(text, str) else ""
        if not text:
            return None
        err = self.check(text, mode)
        if err:
            self.node.note(text[:80] + ("…" if len(text) > 80 else ""), err, "error")
            return None
        return self.node.send(text, session=session, mode=envelope_mode(mode), choice=choice)

    def chat_update(self, seen: int) -> list[Any]:
        """Outputs for [chatbot, seen, shown choices, *choice buttons]; all skipped when nothing changed."""
        version, entries, _ = self.node.conversation()
        if version == seen:
            return [gr.skip()] * (3 + self.page.max_choices)
        choices = self.node.open_choices()[: self.page.max_choices]
        msgs = chat_messages(entries, self.note, self.page.thumb_px)
        buttons = [gr.update(value=choices[i][1], visible=True) if i < len(choices) else gr.update(visible=False)
                   for i in range(self.page.max_choices)]
        return [msgs, version, [list(c) for c in choices], *buttons]

    def on_user(self, text: str | None, mode: str, seen: int, request: gr.Request | None = None) -> list[Any]:
        """Send and return at once (the chat timer streams the answer in): never holds a worker."""
        self.submit(text, mode, session=_session(request))
        return ["", *self.chat_update(-1)]

    def on_choice(self, index: int, shown: list | None, mode: str, request: gr.Request | None = None) -> list[Any]:
        """A clarification button: sends the id of the choice this session was shown, with its label."""
        shown = shown or []
        if 0 <= index < len(shown) and isinstance(shown[index], (list, tuple)) and len(shown[index]) == 2:
            cid, label = shown[index]
            self.submit(str(label), mode, session=_session(request), choice=str(cid))
        else:
            self.node.note(None, "That choice is no longer open; please ask again.", "error")
        return ["", *self.chat_update(-1)]

    async def api_chat(self, message: str, mode: str = NAVIGATION, request: gr.Request | None = None) -> str:
        """Send one message and await this request's own final reply (matched by id); returns its text.

        Awaits on the server's event loop, so in-flight chats hold no worker thread.
        """
        if not isinstance(message, str) or not message.strip():
            return "Please type a message."
        err = self.check(message.strip(), mode)
        if err:
            self.node.note(message.strip()[:80], err, "error")
            return err
        turn = self.submit(message, mode, session=_session(request))
        if turn is None:
            return "Please type a message."
        final = await self.node.wait_final_async(turn, self.cfg.reply_timeout)
        if final is None:
            return f"Timed out after {self.cfg.reply_timeout:.0f} s waiting for the robot's reply."
        return reply_text(final, self.note)

    async def api_chat_json(self, message: str, mode: str = NAVIGATION,
                            request: gr.Request | None = None) -> dict:
        """Like `chat`, but returns the request id and this request's final reply as JSON.

        `{"id", "reply": {"text", "kind", "in_reply_to", "directive"?, ...} | null, "text"}`: the
        directive's `utterance` is what the robot understood, so a client can check the answer is its own.
        """
        if not isinstance(message, str) or not message.strip():
            return {"id": None, "reply": None, "text": "Please type a message."}
        err = self.check(message.strip(), mode)
        if err:
            return {"id": None, "reply": None, "text": err}
        turn = self.submit(message, mode, session=_session(request))
        if turn is None:
            return {"id": None, "reply": None, "text": "Please type a message."}
        final = await self.node.wait_final_async(turn, self.cfg.reply_timeout)
        if final is None:
            return {"id": turn.id, "reply": None,
                    "text": f"Timed out after {self.cfg.reply_timeout:.0f} s waiting for the robot's reply."}
        reply = {k: v for k, v in final.items() if k != "image"}
        return {"id": turn.id, "reply": reply, "text": reply_text(final, self.note)}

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
        shown = gr.State([])            # the (id, label) choices this session's buttons show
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
        chat_outs = [chatbot, seen, shown, *choice_btns]
        fast = dict(concurrency_limit=None, show_progress="hidden", trigger_mode="multiple")
        for ev in (msg.submit, send.click):
            ev(p.on_user, [msg, mode, seen], [msg, *chat_outs], api_visibility="private", **fast)
        for i, b in enumerate(choice_btns):
            b.click(_choice_handler(p, i), [shown, mode], [msg, *chat_outs], api_visibility="private", **fast)

        async def estop_now() -> str:   # on the event loop: never queued behind chats or waiting for a thread
            return p.on_estop()

        async def release_now() -> str:
            return p.on_release()

        estop.click(estop_now, None, status, queue=False, api_name="estop", show_progress="hidden")
        release.click(release_now, None, status, queue=False, api_name="release_estop", show_progress="hidden")
        live_map.select(p.on_map_click, [mode], chat_outs, api_visibility="private", **fast)
        chat_timer = gr.Timer(page.chat_refresh_s)
        chat_timer.tick(p.chat_update, [seen], chat_outs, api_visibility="private", **fast)
        view_timer = gr.Timer(page.refresh_s)
        view_timer.tick(p.view_update, [cam_seen, map_seen], [camera, live_map, status, cam_seen, map_seen],
                        api_visibility="private", **fast)
        demo.load(p.chat_update, [seen], chat_outs, api_visibility="private", **fast)
        # chats await the robot in a concurrency group of their own, bounded below the server's slots,
        # so however many are in flight a queued e-stop (gradio_client) still finds a free slot
        chats = dict(concurrency_limit=page.max_chats_in_flight, concurrency_id="chat")
        gr.api(p.api_chat, api_name="chat", **chats)
        gr.api(p.api_chat_json, api_name="chat_json", **chats)
        gr.api(ping, api_name="ping", api_visibility="undocumented", queue=False)
    demo.nac_page = p  # type: ignore[attr-defined]
    return demo


def _choice_handler(p: Page, index: int) -> Any:
    def on_choice(shown: list | None, mode: str, request: gr.Request) -> list[Any]:
        return p.on_choice(index, shown, mode, request)
    return on_choice


def launch(system: Any, cfg: GuiConfig, start_timeout_s: float = 60.0) -> PageServer:
    """Start the page server in a background thread (non-blocking); warns when not on loopback.

    `cfg.port` 0 binds any free port; the returned PageServer's `port`/`url` say which.
    """
    warm_imports()
    auth = resolve_auth(cfg)
    msg = exposure_warning(cfg.host, auth)
    if msg:
        print(msg, file=sys.stderr, flush=True)
        log.warning(msg)
    demo = build_app(system, cfg)
    look = dict(css=CSS, head=HEAD, theme=gr.themes.Soft(font=["system-ui", "sans-serif"], font_mono=["monospace"]))
    return serve(demo, cfg, auth, look, start_timeout_s)
