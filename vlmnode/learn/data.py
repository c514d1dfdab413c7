"""What nacbot-vision's training data is: the render settings and the cache format (no simulator here;
`agent.training.perception_render` renders it)."""
from __future__ import annotations

from dataclasses import dataclass

from vlmnode.learn.scenes import check_training_seed


CACHE_FORMAT = 2  # bumped when the cached arrays change (2: height channel)


@dataclass
class RenderConfig:
    """What to render: which training scenes and how many frames of each."""
    first_seed: int = 1_000_000  # first training scene seed (>= 1,000,000)
    scenes: int = 90  # training scenes (seeds first_seed .. first_seed + scenes - 1)
    frames_per_scene: int = 40  # frames per scene
    facing_share: float = 0.7  # share of frames facing a random object (the rest: a random free pose and yaw)
    min_dist: float = 0.5  # m, nearest camera-to-object distance of facing frames
    max_dist: float = 5.0  # m, farthest

    def __post_init__(self) -> None:
        check_training_seed(self.first_seed)
        if not (isinstance(self.scenes, int) and self.scenes >= 1):
            raise ValueError(f"RenderConfig.scenes must be an int >= 1, got {self.scenes!r}")
        if not (isinstance(self.frames_per_scene, int) and self.frames_per_scene >= 1):
            raise ValueError(f"RenderConfig.frames_per_scene must be an int >= 1, got {self.frames_per_scene!r}")
        if not 0.0 <= self.facing_share <= 1.0:
            raise ValueError(f"RenderConfig.facing_share must be in [0, 1], got {self.facing_share}")
        if not 0.0 < self.min_dist < self.max_dist:
            raise ValueError(f"RenderConfig needs 0 < min_dist < max_dist m, got {self.min_dist}, {self.max_dist}")
