"""Colour and material words -> render colours, so the image matches the attributes."""
from __future__ import annotations

RGB = tuple[float, float, float]

COLORS: dict[str, RGB] = {
    "red": (0.85, 0.08, 0.08),
    "green": (0.10, 0.60, 0.15),
    "blue": (0.10, 0.25, 0.85),
    "yellow": (0.95, 0.85, 0.10),
    "orange": (0.95, 0.50, 0.05),
    "purple": (0.50, 0.15, 0.65),
    "pink": (0.95, 0.55, 0.70),
    "white": (0.93, 0.93, 0.93),
    "black": (0.06, 0.06, 0.06),
    "gray": (0.50, 0.50, 0.50),
    "grey": (0.50, 0.50, 0.50),
    "brown": (0.45, 0.28, 0.12),
    "beige": (0.85, 0.78, 0.60),
    "teal": (0.05, 0.55, 0.55),
    "cyan": (0.20, 0.80, 0.85),
}

# material words give a colour only when no colour word is present
MATERIALS: dict[str, RGB] = {
    "wooden": (0.60, 0.40, 0.20),
    "wood": (0.60, 0.40, 0.20),
    "metal": (0.62, 0.64, 0.67),
    "metallic": (0.62, 0.64, 0.67),
    "steel": (0.62, 0.64, 0.67),
    "glass": (0.65, 0.82, 0.92),
    "plastic": (0.80, 0.80, 0.78),
    "leather": (0.30, 0.18, 0.10),
    "fabric": (0.55, 0.55, 0.60),
    "cardboard": (0.72, 0.55, 0.35),
    "ceramic": (0.95, 0.95, 0.95),
    "porcelain": (0.95, 0.95, 0.95),
    "marble": (0.88, 0.88, 0.85),
}

# a category's colour when its attributes name neither a colour nor a material
CATEGORY_DEFAULT: dict[str, RGB] = {
    "plant": (0.15, 0.55, 0.15),
    "window": (0.65, 0.82, 0.92),
    "door": (0.55, 0.35, 0.18),
    "box": (0.72, 0.55, 0.35),
    "toilet": (0.95, 0.95, 0.95),
    "sink": (0.95, 0.95, 0.95),
    "fridge": (0.90, 0.90, 0.92),
}

STRUCTURE: dict[str, RGB] = {
    "wall": (0.86, 0.85, 0.80),
    "floor": (0.58, 0.53, 0.47),
    "robot": (0.15, 0.15, 0.17),
}


def color_words() -> list[str]:
    """All colour words the renderer knows."""
    return sorted(COLORS)


def color_for(attributes: list[str], category: str) -> RGB:
    """The render colour: first colour word, else first material word, else a category default."""
    for a in attributes:
        if a in COLORS:
            return COLORS[a]
    for a in attributes:
        if a in MATERIALS:
            return MATERIALS[a]
    return CATEGORY_DEFAULT.get(category, (0.60, 0.60, 0.60))
