"""Turning the GuiNode's latest messages into what the page shows (chat messages, status, images)."""
from __future__ import annotations

import html
import math
import re
import threading
import time
from typing import Any

import gradio as gr
import numpy as np

from nacgui.conversation import Entry
from nacgui.gui_node import GuiNode
from nacgui.images import decode_png_b64
from nacgui.render import MapView, draw_detections, placeholder, render_map, thumbnail
from agent.core.payloads import ACTIVE_STATES as ACTIVE

ACTIVE_STATES = set(ACTIVE)


def source_label(src: Any) -> str:
    """A short human label for one retrieved source (string or dict)."""
    if isinstance(src, dict):
        name = src.get("title") or src.get("source") or src.get("doc") or src.get("id") or "?"
        score = src.get("score")
        return f"{name} ({float(score):.2f})" if isinstance(score, (int, float)) else str(name)
    return str(src)


def reply_text(entry_or_reply: Entry | dict, note: str) -> str:
    """Reply text with its sources and the provenance note (backends that are not real models)."""
    if isinstance(entry_or_reply, Entry):
        text, sources, kind = entry_or_reply.text, entry_or_reply.sources, entry_or_reply.kind
    else:
        text = str(entry_or_reply.get("text", ""))
        sources = entry_or_reply.get("sources") or []
        sources = sources if isinstance(sources, list) else [sources]
        kind = str(entry_or_reply.get("kind", "answer"))
    if note:  # the page's note names the backends once; drop the node's own inline tag
        text = re.sub(r"\s*\(perception: [^)]*\)", "", text)
    parts = [text]
    if sources:
        parts.append("Sources: " + "; ".join(source_label(s) for s in sources))
    if note and kind not in ("progress", "note", "user"):
        parts.append(f"({note})")
    return "\n\n".join(p for p in parts if p)


def entry_image(entry: Entry, width: int) -> np.ndarray | None:
    """The entry's thumbnail, decoded once from base64 when the LLMNode sent one."""
    if entry.image is None and entry.image_b64:
        img = decode_png_b64(entry.image_b64)
        entry.image_b64 = None
        if img is not None:
            entry.image = img
    if entry.image is None:
        return None
    if entry.image.shape[1] > width:
        entry.image = thumbnail(entry.image, width)
    return entry.image


def chat_messages(entries: list[Entry], note: str, thumb_px: int) -> list[dict]:
    """Gradio Chatbot messages (role/content) for the shared conversation."""
    out: list[dict] = []
    for e in entries:
        if e.role == "user":
            out.append({"role": "user", "content": e.text})
            continue
        text = reply_text(e, note)
        if e.kind == "error":
            text = f"Error: {text}"
        out.append({"role": "assistant", "content": text})
        img = entry_image(e, thumb_px)
        if img is not None:
            out.append({"role": "assistant",
                        "content": gr.Image(value=img, show_label=False, buttons=["fullscreen"],
                                            format="jpeg", elem_classes=["nac-thumb"])})
    return out


def _fmt(v: Any, digits: int = 2) -> str:
    return f"{float(v):.{digits}f}" if isinstance(v, (int, float)) and math.isfinite(float(v)) else "–"


def status_html(node: GuiNode) -> str:
    """The task panel: state, progress bar, distance remaining, goal, robot pose, e-stop."""
    st = node.status or {}
    state = str(st.get("state", "idle"))
    silent = node.status_wall is not None and time.time() - node.status_wall > node.page.status_silent_s
    if silent:  # the TEN heartbeats every second: a stale "SEARCHING 1 %" must not stay on the page
        st = {"state": "silent", "message": f"No word from task execution for {time.time() - node.status_wall:.0f} s: "
                                            "the robot is not executing anything (the base stops by itself)."}
        state = "silent"
    prog = st.get("progress")
    pct = min(100.0, max(0.0, float(prog) * 100.0)) if isinstance(prog, (int, float)) and math.isfinite(prog) else None
    dist = st.get("distance_remaining")
    goal = st.get("goal") if isinstance(st.get("goal"), dict) else {}
    pose = node.pose
    esc = html.escape
    rows = [f'<div class="nac-state nac-state-{esc(state)}" id="nac-state">{esc(state.upper())}</div>']
    if node.estopped:
        rows.append('<div class="nac-estop-on" id="nac-estop-on">EMERGENCY STOP ENGAGED</div>')
    rows.append(f'<div class="nac-bar"><div style="width:{pct or 0:.0f}%"></div></div>'
                f'<div>progress: <b id="nac-progress">{"–" if pct is None else f"{pct:.0f}%"}</b>'
                f' · distance remaining: <b id="nac-dist">{_fmt(dist)}</b> m</div>')
    target = goal.get("target_id")
    if target or goal.get("pose"):
        gp = goal.get("pose") or []
        where = f" at ({_fmt(gp[0])}, {_fmt(gp[1])})" if isinstance(gp, list) and len(gp) >= 2 else ""
        rows.append(f'<div>goal: <b>{esc(str(target or "map point"))}</b>{esc(where)}</div>')
    if st.get("message"):
        rows.append(f'<div class="nac-msg">{esc(str(st["message"]))}</div>')
    if pose is not None:
        rows.append(f'<div id="nac-pose" data-x="{pose[0]:.3f}" data-y="{pose[1]:.3f}" data-yaw="{pose[2]:.3f}">'
                    f'robot: x={pose[0]:.2f} m, y={pose[1]:.2f} m, heading {math.degrees(pose[2]):.0f}°</div>')
    else:
        rows.append('<div id="nac-pose">robot: waiting for /odom</div>')
    live = (node.detections or {}).get("perception")
    if live:
        rows.append(f'<div class="nac-live">perception now: {esc(str(live))}</div>')
    return f'<div id="nac-status" data-state="{esc(state)}">{"".join(rows)}</div>'


def badges_html(labels: list[str], title: str) -> str:
    """The page header: title and one badge per backend."""
    b = "".join(f'<span class="nac-badge">{html.escape(x)}</span>' for x in labels)
    return f'<div id="nac-header"><span class="nac-title">{html.escape(title)}</span>{b}</div>'


class MapCache:
    """One rendered map shared by all tabs, re-drawn only when its inputs change (rate-limited)."""

    def __init__(self, node: GuiNode, max_px: int, min_interval_s: float):
        self.node, self.max_px, self.min_interval_s = node, max_px, min_interval_s
        self._lock = threading.Lock()
        self.key: int | None = None
        self.image: np.ndarray | None = None
        self.view: MapView | None = None
        self._t = 0.0

    def get(self) -> tuple[int, np.ndarray, MapView | None]:
        """(key, image, view); the key changes whenever a new image is drawn."""
        with self._lock:
            key = self.node.view_version
            due = time.monotonic() - self._t >= self.min_interval_s
            if self.image is None or (key != self.key and due):
                n = self.node
                st = n.status or {}
                goal = st.get("goal", {}).get("pose") if isinstance(st.get("goal"), dict) else None
                if st.get("state") not in ACTIVE_STATES:
                    goal = goal if st.get("state") in ("succeeded",) else None
                self.image, self.view = render_map(n.map, n.pose, list(n.plan), list(n.objects), goal,
                                                   self.max_px, n.estopped)
                self.key, self._t = key, time.monotonic()
            return self.key, self.image, self.view


def camera_view(node: GuiNode) -> np.ndarray:
    """The live camera: VLM-annotated when fresh, else raw with fresh detections boxed."""
    frame = node.frame()
    if frame is None:
        return placeholder("waiting for /camera/color/image_raw")
    if node.frame_is_annotated():
        return frame
    return draw_detections(frame, node.fresh_detections())
