"""The label sets of nacbot-vision: categories (with background and "other"), colour and material words."""
from __future__ import annotations

BACKGROUND = "background"
OTHER = "other"  # an object of a category the model does not know: reported as "something"
# categories the training scenes contain (gen:SEED furniture and small objects, doors, windows, and the extra
# categories vlmnode.learn.scenes substitutes in); index 0 is background, the last is "other"
CATEGORIES: tuple[str, ...] = (
    BACKGROUND, "table", "desk", "chair", "sofa", "shelf", "plant", "box", "cabinet", "bed", "cart", "book", "cup",
    "laptop", "door", "window", "lamp", "stool", "bench", "counter", "sink", "toilet", "fridge", "tv", "monitor",
    OTHER)
COLOURS: tuple[str, ...] = ("red", "green", "blue", "yellow", "orange", "purple", "pink", "white", "black", "gray",
                            "brown")
MATERIALS: tuple[str, ...] = ("wooden", "metal", "glass", "fabric", "plastic", "leather", "cardboard")
IGNORE = 255  # target value of pixels a head is not trained on (no such attribute word)
_COLOUR_ALIASES = {"grey": "gray"}
_MATERIAL_ALIASES = {"wood": "wooden", "metallic": "metal", "steel": "metal"}


def category_index(category: str) -> int:
    """Class index of a scene category: unknown categories are "other"."""
    return CATEGORIES.index(category) if category in CATEGORIES else CATEGORIES.index(OTHER)


def colour_index(attributes: list[str]) -> int:
    """Index of the first colour word among the attributes, else IGNORE."""
    for a in attributes:
        a = _COLOUR_ALIASES.get(a, a)
        if a in COLOURS:
            return COLOURS.index(a)
    return IGNORE


def material_index(attributes: list[str]) -> int:
    """Index of the first material word among the attributes, else IGNORE."""
    for a in attributes:
        a = _MATERIAL_ALIASES.get(a, a)
        if a in MATERIALS:
            return MATERIALS.index(a)
    return IGNORE
