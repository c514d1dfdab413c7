"""Map/camera drawing: orientation, pixel <-> metre transform, markers."""
from __future__ import annotations

import math

import numpy as np
import pytest

from agent.core.msgs import OccupancyGrid
from nacgui.render import (GOAL_RGB, PATH_RGB, ROBOT_RGB, UNKNOWN_RGB, draw_detections, grid_rgb, map_view,
                           placeholder, render_map, thumbnail)


def make_grid(w: int = 40, h: int = 20, res: float = 0.1, ox: float = -1.0, oy: float = -2.0) -> OccupancyGrid:
    g = OccupancyGrid()
    g.info.width, g.info.height, g.info.resolution = w, h, res
    g.info.origin.position.x, g.info.origin.position.y = ox, oy
    g.data = np.zeros(w * h, np.int8)
    return g


def test_grid_colours_and_north_up():
    g = make_grid()
    d = g.data.reshape(20, 40)
    d[0, 0] = 100          # south-west cell (row 0 = smallest y)
    d[19, 39] = -1         # north-east cell
    rgb = grid_rgb(g)
    assert rgb.shape == (20, 40, 3)
    assert rgb[19, 0].tolist() == [0, 0, 0]            # bottom-left of the image: occupied
    assert rgb[0, 39].tolist() == list(UNKNOWN_RGB)     # top-right: unknown
    assert rgb[10, 10].tolist() == [255, 255, 255]


def test_view_round_trip_and_cell_centres():
    g = make_grid()
    v = map_view(g, 400)
    assert v.size == (400, 200)
    for x, y in [(-1.0, -2.0), (0.35, -0.55), (2.9, -0.1)]:
        u, w = v.to_px(x, y)
        assert v.to_map(u, w) == pytest.approx((x, y))
    # cell (row 3, col 5) centre per ARCHITECTURE: origin + (col+0.5, row+0.5)*res
    cx, cy = -1.0 + 5.5 * 0.1, -2.0 + 3.5 * 0.1
    u, w = v.to_px(cx, cy)
    assert (int(u // v.scale), int(20 - w // v.scale) - 1) == (5, 3)


def test_render_draws_robot_path_goal_objects():
    g = make_grid()
    plan = [(-0.5, -1.5), (0.5, -1.0), (1.5, -0.5)]
    img, v = render_map(g, [-0.5, -1.5, 0.0], plan, [{"id": "box_1", "label": "box", "position": [2.5, -0.5, 0]},
                                                      {"id": "bad", "position": "nowhere"}],
                        [1.5, -0.5, math.pi / 2], max_px=400)
    assert img.shape == (200, 400, 3)
    u, w = (int(round(c)) for c in v.to_px(-0.5, -1.5))
    assert img[w, u].tolist() == list(ROBOT_RGB) or img[w + 3, u].tolist() == list(ROBOT_RGB)
    colours = {tuple(c) for c in img.reshape(-1, 3)}
    assert PATH_RGB in colours and GOAL_RGB in colours
    # pose moves -> the robot's pixels move
    img2, _ = render_map(g, [2.0, -1.0, 0.0], plan, [], None, max_px=400)
    red1 = np.argwhere((img == ROBOT_RGB).all(-1)).mean(0)
    red2 = np.argwhere((img2 == ROBOT_RGB).all(-1)).mean(0)
    assert red2[1] - red1[1] == pytest.approx(v.metres_px(2.5), abs=2.0)


def test_no_map_placeholder_and_detections():
    img, view = render_map(None, [1.0, 2.0, 0.0], [], [], None, max_px=300)
    assert view is None and img.shape[1] == 300
    frame = np.zeros((60, 80, 3), np.uint8)
    out = draw_detections(frame, [{"label": "chair", "confidence": 0.91, "bbox": [10, 20, 50, 55]},
                                  {"label": "bad", "bbox": [1, 2]}])
    assert out.shape == frame.shape and out[35, 10].any() and not frame.any()
    assert placeholder("x", (50, 40)).shape == (40, 50, 3)
    t = thumbnail(np.zeros((300, 600, 3), np.uint8), 200)
    assert t.shape == (100, 200, 3)


def test_view_crops_to_known_area_and_clicks_still_map_back():
    g = make_grid(w=400, h=400, res=0.05, ox=-10.0, oy=-10.0)
    d = g.data.reshape(400, 400)
    d[:] = -1
    d[200:260, 220:300] = 0                     # known patch: x 1..5 m, y 0..3 m
    img, v = render_map(g, [2.0, 1.0, 0.0], [], [], None, max_px=500)
    span_x, span_y = v.cols * v.resolution, v.rows * v.resolution
    assert 4.0 <= span_x <= 8.0 and 3.0 <= span_y <= 7.0          # patch + ~1 m margin, not 20 m
    assert v.origin_x <= 1.0 - 0.5 and v.origin_y <= 0.0 - 0.5
    u, w = v.to_px(2.0, 1.0)
    assert v.to_map(u, w) == pytest.approx((2.0, 1.0))
    assert img[int(w), int(u) - 4].tolist() == list(ROBOT_RGB)      # behind the heading line
    full, fv = render_map(g, [2.0, 1.0, 0.0], [], [], None, max_px=500, crop_known=False)
    assert fv.cols == 400 and full.shape[:2] == (500, 500)
