"""Perception backends chosen by name: `learned` (nacbot-vision, trained here on rendered scenes), `oracle`
(simulator ground truth) and `models` (BLIP-2 + CLIP + SAM)."""
from __future__ import annotations

from typing import Any, Callable, Protocol

from vlmnode.frame import Detection, Frame


class Backend(Protocol):
    """What the VLMNode needs from a backend."""
    perception: str  # name used in replies and reports
    needs_segmentation: bool  # subscribes to /camera/segmentation/image_raw and /sim/objects
    timings: dict[str, float]  # ms of the last detect() per stage

    def detect(self, frame: Frame) -> list[Detection]: ...

    def set_scene_objects(self, objects: list[dict]) -> None: ...


def _oracle(cfg: Any) -> Backend:
    from vlmnode.backends.oracle import OracleBackend
    return OracleBackend(cfg)


def _models(cfg: Any) -> Backend:
    from vlmnode.backends.models import ModelsBackend
    return ModelsBackend(cfg)


def _learned(cfg: Any) -> Backend:
    from vlmnode.backends.learned import LearnedBackend
    return LearnedBackend(cfg)


BACKENDS: dict[str, Callable[[Any], Backend]] = {"oracle": _oracle, "models": _models, "learned": _learned}


def make_backend(name: str, cfg: Any) -> Backend:
    """Build a backend by name; an unknown name lists the choices."""
    if name not in BACKENDS:
        raise ValueError(f"unknown perception backend {name!r}; choices: {', '.join(sorted(BACKENDS))}")
    return BACKENDS[name](cfg)
