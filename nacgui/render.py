"""Drawing for the page: the live map (grid, path, robot, objects, goal) and camera overlays."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from PIL import Image as PILImage
from PIL import ImageDraw, ImageFont

from agent.core.msgs import OccupancyGrid

UNKNOWN_RGB = (205, 205, 205)
ROBOT_RGB = (220, 30, 30)
PATH_RGB = (30, 90, 230)
GOAL_RGB = (0, 160, 60)
OBJECT_RGB = (240, 140, 0)


def _font(size: int) -> ImageFont.ImageFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def _grid_lut() -> np.ndarray:
    """RGB for occupancy values -1..100 (index value+1): grey unknown, white free, black occupied."""
    lut = np.zeros((102, 3), np.uint8)
    lut[0] = UNKNOWN_RGB
    shade = (255 - np.arange(101) * 2.55).round().astype(np.uint8)
    lut[1:] = shade[:, None]
    return lut


_LUT = _grid_lut()


@dataclass(frozen=True)
class MapView:
    """The transform between map metres and rendered pixels (north up, x to the right)."""
    origin_x: float        # m, map x of the grid's cell (0, 0) corner
    origin_y: float        # m
    resolution: float      # m per cell
    cols: int              # grid width, cells
    rows: int              # grid height, cells
    scale: float           # px per cell

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the rendered image, px."""
        return max(1, round(self.cols * self.scale)), max(1, round(self.rows * self.scale))

    def to_px(self, x: float, y: float) -> tuple[float, float]:
        col = (x - self.origin_x) / self.resolution
        row = (y - self.origin_y) / self.resolution
        return col * self.scale, (self.rows - row) * self.scale

    def to_map(self, u: float, v: float) -> tuple[float, float]:
        """Map (x, y) metres of image pixel (u, v) (u right, v down)."""
        col = u / self.scale
        row = self.rows - v / self.scale
        return self.origin_x + col * self.resolution, self.origin_y + row * self.resolution

    def metres_px(self, m: float) -> float:
        return m / self.resolution * self.scale


def map_view(grid: OccupancyGrid, max_px: int, crop: tuple[int, int, int, int] | None = None) -> MapView:
    """Choose the view so the longest side of the (cropped) grid fills `max_px` pixels.

    `crop` = (col0, row0, cols, rows) in cells; None shows the whole grid.
    """
    info = grid.info
    col0, row0, w, h = crop or (0, 0, int(info.width), int(info.height))
    res = float(info.resolution)
    scale = max_px / max(w, h, 1)
    return MapView(float(info.origin.position.x) + col0 * res, float(info.origin.position.y) + row0 * res,
                   res, w, h, scale)


def grid_rgb(grid: OccupancyGrid, crop: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """(rows, cols, 3) image of the (cropped) grid, row 0 at the top = northmost row."""
    w, h = int(grid.info.width), int(grid.info.height)
    vals = np.asarray(grid.data, dtype=np.int16).reshape(h, w)
    if crop is not None:
        c0, r0, cw, ch = crop
        vals = vals[r0:r0 + ch, c0:c0 + cw]
    return _LUT[np.clip(vals, -1, 100) + 1][::-1]


def known_crop(grid: OccupancyGrid, points: Sequence[tuple[float, float]], margin_m: float = 1.0,
               step_m: float = 1.0) -> tuple[int, int, int, int]:
    """The part of the grid worth showing: known cells and the given points, plus a margin.

    Bounds snap to `step_m` so the view does not jitter as the robot moves.
    """
    info = grid.info
    w, h, res = int(info.width), int(info.height), float(info.resolution)
    ox, oy = float(info.origin.position.x), float(info.origin.position.y)
    vals = np.asarray(grid.data).reshape(h, w)
    rows, cols = np.nonzero(vals >= 0)
    if cols.size:
        c_lo, c_hi, r_lo, r_hi = float(cols.min()), float(cols.max()), float(rows.min()), float(rows.max())
    else:
        c_lo = r_lo = math.inf
        c_hi = r_hi = -math.inf
    for x, y in points:
        if math.isfinite(x) and math.isfinite(y):
            c, r = (x - ox) / res, (y - oy) / res
            c_lo, c_hi, r_lo, r_hi = min(c_lo, c), max(c_hi, c), min(r_lo, r), max(r_hi, r)
    if not math.isfinite(c_lo):
        return (0, 0, w, h)
    step, m = max(1.0, step_m / res), margin_m / res
    c0 = max(0, int(math.floor((c_lo - m) / step) * step))
    r0 = max(0, int(math.floor((r_lo - m) / step) * step))
    c1 = min(w, int(math.ceil((c_hi + m + 1) / step) * step))
    r1 = min(h, int(math.ceil((r_hi + m + 1) / step) * step))
    if c1 <= c0 or r1 <= r0:
        return (0, 0, w, h)
    return (c0, r0, c1 - c0, r1 - r0)


def _label(draw: ImageDraw.ImageDraw, xy: tuple[float, float], text: str, fill: tuple[int, int, int],
           font: ImageFont.ImageFont) -> None:
    x, y = xy
    box = draw.textbbox((x, y), text, font=font)
    draw.rectangle((box[0] - 2, box[1] - 1, box[2] + 2, box[3] + 1), fill=(255, 255, 255))
    draw.text((x, y), text, fill=fill, font=font)


def render_map(grid: OccupancyGrid | None, pose: Sequence[float] | None, plan: Sequence[tuple[float, float]],
               objects: Sequence[dict], goal: Sequence[float] | None, max_px: int = 520,
               estopped: bool = False, crop_known: bool = True) -> tuple[np.ndarray, MapView | None]:
    """The live map as an RGB array, with the view that maps clicks back to metres."""
    if grid is None:
        img = PILImage.new("RGB", (max_px, max_px * 2 // 3), UNKNOWN_RGB)
        d = ImageDraw.Draw(img)
        msg = "waiting for /map"
        if pose is not None:
            msg += f"\nrobot at x={pose[0]:.2f} m, y={pose[1]:.2f} m"
        d.multiline_text((20, 20), msg, fill=(40, 40, 40), font=_font(18))
        return np.asarray(img), None
    pts = list(plan)
    if pose is not None:
        pts.append((float(pose[0]), float(pose[1])))
    for o in objects:
        pos = o.get("position")
        if isinstance(pos, (list, tuple)) and len(pos) >= 2 and all(isinstance(v, (int, float)) for v in pos[:2]):
            pts.append((float(pos[0]), float(pos[1])))
    if goal is not None and len(goal) >= 2:
        pts.append((float(goal[0]), float(goal[1])))
    crop = known_crop(grid, pts) if crop_known else None
    view = map_view(grid, max_px, crop)
    img = PILImage.fromarray(np.ascontiguousarray(grid_rgb(grid, crop))).resize(view.size, PILImage.NEAREST)
    d = ImageDraw.Draw(img)
    font = _font(13)
    if len(plan) >= 2:
        d.line([view.to_px(x, y) for x, y in plan], fill=PATH_RGB, width=3)
    for o in objects:
        pos = o.get("position")
        if not (isinstance(pos, (list, tuple)) and len(pos) >= 2):
            continue
        try:
            u, v = view.to_px(float(pos[0]), float(pos[1]))
        except (TypeError, ValueError):
            continue
        r = 4
        stale = bool(o.get("stale"))
        d.ellipse((u - r, v - r, u + r, v + r), fill=(170, 170, 170) if stale else OBJECT_RGB, outline=(0, 0, 0))
        _label(d, (u + 6, v - 7), str(o.get("label") or o.get("id") or "?"), (90, 50, 0), font)
    if goal is not None and len(goal) >= 2 and all(math.isfinite(float(g)) for g in goal[:2]):
        u, v = view.to_px(float(goal[0]), float(goal[1]))
        r = 9
        d.line((u - r, v - r, u + r, v + r), fill=GOAL_RGB, width=3)
        d.line((u - r, v + r, u + r, v - r), fill=GOAL_RGB, width=3)
        d.ellipse((u - r, v - r, u + r, v + r), outline=GOAL_RGB, width=2)
        if len(goal) >= 3 and math.isfinite(float(goal[2])):
            th = float(goal[2])
            d.line((u, v, u + 2 * r * math.cos(th), v - 2 * r * math.sin(th)), fill=GOAL_RGB, width=2)
    if pose is not None:
        u, v = view.to_px(pose[0], pose[1])
        r = max(6.0, view.metres_px(0.18))
        col = (120, 0, 160) if estopped else ROBOT_RGB
        d.ellipse((u - r, v - r, u + r, v + r), fill=col, outline=(0, 0, 0), width=2)
        d.line((u, v, u + 2.2 * r * math.cos(pose[2]), v - 2.2 * r * math.sin(pose[2])), fill=(0, 0, 0), width=3)
    return np.asarray(img), view


def placeholder(text: str, size: tuple[int, int] = (480, 360)) -> np.ndarray:
    """A grey image with a message, for views that have no data yet."""
    img = PILImage.new("RGB", size, (60, 60, 60))
    ImageDraw.Draw(img).multiline_text((16, 16), text, fill=(230, 230, 230), font=_font(18))
    return np.asarray(img)


def draw_detections(frame: np.ndarray, detections: Sequence[dict[str, Any]]) -> np.ndarray:
    """Boxes, labels and confidences on a camera frame (used when /vlm/annotated is stale)."""
    if not detections:
        return frame
    img = PILImage.fromarray(np.ascontiguousarray(frame))
    d = ImageDraw.Draw(img)
    font = _font(14)
    for det in detections:
        bb = det.get("bbox")
        if not (isinstance(bb, (list, tuple)) and len(bb) == 4):
            continue
        try:
            u0, v0, u1, v1 = (float(b) for b in bb)
        except (TypeError, ValueError):
            continue
        colour = (255, 200, 0) if det.get("uncertain") else (0, 230, 120)
        d.rectangle((u0, v0, u1, v1), outline=colour, width=2)
        conf = det.get("confidence")
        text = str(det.get("label", "?")) + (f" {float(conf):.2f}" if isinstance(conf, (int, float)) else "")
        _label(d, (u0 + 2, max(0.0, v0 - 16)), text, (0, 0, 0), font)
    return np.asarray(img)


def thumbnail(frame: np.ndarray, width: int) -> np.ndarray:
    """A copy of the frame scaled to `width` pixels wide (never enlarged)."""
    h, w = frame.shape[:2]
    if w <= width:
        return np.array(frame, copy=True)
    img = PILImage.fromarray(np.ascontiguousarray(frame)).resize((width, max(1, round(h * width / w))), PILImage.BILINEAR)
    return np.asarray(img)
