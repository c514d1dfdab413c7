"""Page speed: how long one tab refresh costs (map render, camera view, conversation build), in ms."""
from __future__ import annotations

import json
import time

import numpy as np

from agent.core.bus import InProcBus
from agent.core.msgs import OccupancyGrid
from nacgui.conversation import Entry
from nacgui.gui_node import GuiNode
from nacgui.render import render_map
from nacgui.views import camera_view, chat_messages, status_html


def _ms(fn, n: int) -> float:
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return round((time.perf_counter() - t) * 1000.0 / n, 2)


def bench_page(n: int = 20, cells: int = 200, entries: int = 100) -> dict:
    """Mean timings (ms) of the per-refresh work for a `cells`² map and `entries` chat lines."""
    g = OccupancyGrid()
    g.info.width = g.info.height = cells
    g.info.resolution = 0.05
    rng = np.random.default_rng(0)
    g.data = rng.choice(np.array([-1, 0, 100], np.int8), cells * cells, p=[0.2, 0.7, 0.1])
    plan = [(0.1 * i, 0.05 * i) for i in range(80)]
    objs = [{"id": f"o{i}", "label": f"thing {i}", "position": [0.4 * i, 0.3 * i, 0]} for i in range(20)]
    bus = InProcBus(realtime_factor=None)
    node = GuiNode(bus)
    node.camera = (np.zeros((480, 640, 3), np.uint8), time.time())
    node.detections = {"_wall": time.time(), "objects": [{"label": "chair", "confidence": 0.9,
                                                          "bbox": [10, 10, 200, 200]}] * 5}
    for i in range(entries):
        node.entries.append(Entry("assistant" if i % 2 else "user", f"message {i}", "answer" if i % 2 else "user"))
    out = {"map_render_ms": _ms(lambda: render_map(g, [1.0, 1.0, 0.3], plan, objs, [3.0, 2.0, 0.0], 520), n),
           "camera_view_ms": _ms(lambda: camera_view(node), n),
           "chat_messages_ms": _ms(lambda: chat_messages(node.entries, "note", 256), n),
           "status_html_ms": _ms(lambda: status_html(node), n),
           "map_cells": cells * cells, "chat_entries": entries}
    node.destroy()
    return out


if __name__ == "__main__":
    print(json.dumps(bench_page()))
