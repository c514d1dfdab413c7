"""Category -> simple composed-box geometry, so a table looks like a table and a chair like a chair.

Parts are in the object's local frame: origin at the footprint centre on its bottom
face, x along the object's yaw (a chair faces +x, its back is at -x).
"""
from __future__ import annotations

from dataclasses import dataclass

from sim.colors import COLORS

RGB = tuple[float, float, float]


@dataclass
class Part:
    """One visual box: centre (m, local frame), half extents (m), colour."""
    center: tuple[float, float, float]
    half: tuple[float, float, float]
    color: RGB


def _box(x0, y0, z0, x1, y1, z1, color: RGB) -> Part:
    return Part(((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2),
                (max((x1 - x0) / 2, 1e-3), max((y1 - y0) / 2, 1e-3), max((z1 - z0) / 2, 1e-3)), color)


def _darker(c: RGB, f: float = 0.7) -> RGB:
    return (c[0] * f, c[1] * f, c[2] * f)


def _legs(dx, dy, h, t, color) -> list[Part]:
    hx, hy = dx / 2, dy / 2
    return [_box(sx * hx - (t if sx > 0 else 0), sy * hy - (t if sy > 0 else 0), 0,
                 sx * hx + (t if sx < 0 else 0), sy * hy + (t if sy < 0 else 0), h, color)
            for sx in (-1, 1) for sy in (-1, 1)]


def table(dx, dy, dz, c) -> list[Part]:
    top = 0.04
    return [_box(-dx / 2, -dy / 2, dz - top, dx / 2, dy / 2, dz, c)] + _legs(dx, dy, dz - top, 0.05, _darker(c))


def chair(dx, dy, dz, c) -> list[Part]:
    seat_h = min(0.46, dz * 0.5)
    parts = [_box(-dx / 2, -dy / 2, seat_h - 0.05, dx / 2, dy / 2, seat_h, c)]
    parts += _legs(dx, dy, seat_h - 0.05, 0.04, _darker(c))
    parts.append(_box(-dx / 2, -dy / 2, seat_h, -dx / 2 + 0.06, dy / 2, dz, c))
    return parts


def stool(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx / 2, -dy / 2, dz - 0.05, dx / 2, dy / 2, dz, c)] + _legs(dx * 0.8, dy * 0.8, dz - 0.05, 0.04, _darker(c))


def sofa(dx, dy, dz, c) -> list[Part]:
    seat = min(0.45, dz * 0.55)
    arm = min(0.15, dy * 0.15)
    return [_box(-dx / 2, -dy / 2, 0, dx / 2, dy / 2, seat, c),
            _box(-dx / 2, -dy / 2, seat, -dx / 2 + min(0.2, dx * 0.25), dy / 2, dz, _darker(c, 0.85)),
            _box(-dx / 2, -dy / 2, seat, dx / 2, -dy / 2 + arm, seat + 0.2, _darker(c, 0.85)),
            _box(-dx / 2, dy / 2 - arm, seat, dx / 2, dy / 2, seat + 0.2, _darker(c, 0.85))]


def bed(dx, dy, dz, c) -> list[Part]:
    mat = min(0.5, dz * 0.6)
    white = COLORS["white"]
    return [_box(-dx / 2, -dy / 2, 0, dx / 2, dy / 2, mat, c),
            _box(-dx / 2, -dy / 2, mat, -dx / 2 + 0.08, dy / 2, dz, _darker(c)),
            _box(-dx / 2 + 0.1, -dy / 2 + 0.1, mat, -dx / 2 + 0.45, dy / 2 - 0.1, mat + 0.1, white)]


def plant(dx, dy, dz, c) -> list[Part]:
    pot = min(0.35, dz * 0.35)
    terracotta = (0.70, 0.35, 0.20)
    return [_box(-dx * 0.3, -dy * 0.3, 0, dx * 0.3, dy * 0.3, pot, terracotta),
            _box(-dx / 2, -dy / 2, pot, dx / 2, dy / 2, dz, c)]


def shelf(dx, dy, dz, c) -> list[Part]:
    t = 0.03
    parts = [_box(-dx / 2, -dy / 2, 0, -dx / 2 + t, dy / 2, dz, c),  # back panel at -x
             _box(-dx / 2, -dy / 2, 0, dx / 2, -dy / 2 + t, dz, c),
             _box(-dx / 2, dy / 2 - t, 0, dx / 2, dy / 2, dz, c)]
    n = max(2, int(dz / 0.4))
    for k in range(n + 1):
        z = min(k * dz / n, dz - t)
        parts.append(_box(-dx / 2, -dy / 2, z, dx / 2, dy / 2, z + t, c))
    return parts


def toilet(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx / 2 + 0.05, -dy * 0.35, 0, dx / 2, dy * 0.35, dz * 0.55, c),
            _box(-dx / 2, -dy / 2, dz * 0.55, -dx / 2 + 0.18, dy / 2, dz, c)]


def sink(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx / 2, -dy / 2, 0, dx / 2, dy / 2, dz - 0.12, _darker(c, 0.9)),
            _box(-dx / 2, -dy / 2, dz - 0.12, dx / 2, dy / 2, dz, c)]


def cart(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx / 2, -dy / 2, 0.12, dx / 2, dy / 2, 0.18, c),
            _box(-dx / 2, -dy / 2, dz * 0.6, dx / 2, dy / 2, dz * 0.6 + 0.04, c),
            _box(-dx / 2, -dy / 2, 0.18, -dx / 2 + 0.04, dy / 2, dz, _darker(c))] + _legs(dx, dy, 0.12, 0.06, (0.1, 0.1, 0.1))


def lamp(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx * 0.3, -dy * 0.3, 0, dx * 0.3, dy * 0.3, 0.04, _darker(c)),
            _box(-0.02, -0.02, 0.04, 0.02, 0.02, dz - 0.3, _darker(c)),
            _box(-dx / 2, -dy / 2, dz - 0.3, dx / 2, dy / 2, dz, c)]


def door(dx, dy, dz, c) -> list[Part]:
    j = 0.05
    return [_box(-dx / 2, -dy / 2, 0, -dx / 2 + j, dy / 2, dz, c),
            _box(dx / 2 - j, -dy / 2, 0, dx / 2, dy / 2, dz, c),
            _box(-dx / 2, -dy / 2, dz - 0.1, dx / 2, dy / 2, dz, c)]


def block(dx, dy, dz, c) -> list[Part]:
    return [_box(-dx / 2, -dy / 2, 0, dx / 2, dy / 2, dz, c)]


SHAPES = {
    "table": table, "desk": table, "bench": table, "counter": block, "coffee_table": table,
    "chair": chair, "armchair": sofa, "stool": stool, "sofa": sofa, "couch": sofa, "bed": bed,
    "plant": plant, "shelf": shelf, "bookshelf": shelf, "toilet": toilet, "sink": sink,
    "cart": cart, "lamp": lamp, "door": door,
}


def parts_for(category: str, size: tuple[float, float, float], color: RGB) -> list[Part]:
    """The visual boxes for an object of this category (a single box when unknown)."""
    return SHAPES.get(category, block)(size[0], size[1], size[2], color)
