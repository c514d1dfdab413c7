"""What nacbot-vision's training data is: the render settings and the cache format (no simulator here;
`agent.training.perception_render` renders it)."""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

import numpy as np

from vlmnode.learn.scenes import check_training_seed


CACHE_FORMAT = 3  # bumped when the cached arrays change (2: height channel; 3: per-frame camera mount)


@dataclass(frozen=True)
class MountConfig:
    """Camera mounts of training frames: most around the run-time default, a share low (robots differ)."""
    cam_z_m: float = 1.00  # m, camera height of most frames (the run-time default, sim.config.SimConfig.cam_z)
    cam_z_jitter_m: float = 0.10  # m, uniform +- around cam_z_m
    pitch_deg: float = 15.0  # deg down, of most frames (SimConfig.cam_pitch_deg)
    pitch_jitter_deg: float = 5.0  # deg, uniform +- around pitch_deg
    low_share: float = 0.25  # share of frames at a low mount instead
    low_z_m: tuple[float, float] = (0.35, 0.60)  # m, uniform range of a low mount's height
    low_pitch_deg: tuple[float, float] = (0.0, 10.0)  # deg down, uniform range of a low mount's pitch

    def __post_init__(self) -> None:
        object.__setattr__(self, "low_z_m", tuple(float(v) for v in self.low_z_m))
        object.__setattr__(self, "low_pitch_deg", tuple(float(v) for v in self.low_pitch_deg))
        if self.cam_z_m - self.cam_z_jitter_m < 0.1:
            raise ValueError(f"MountConfig: cam_z_m - cam_z_jitter_m must be >= 0.1 m, got {self.cam_z_m}, "
                             f"{self.cam_z_jitter_m}")
        if not (self.cam_z_jitter_m >= 0 and self.pitch_jitter_deg >= 0 and 0.0 <= self.low_share <= 1.0):
            raise ValueError("MountConfig: jitters must be >= 0 and low_share in [0, 1]")
        if not (0.1 <= self.low_z_m[0] <= self.low_z_m[1] and self.low_pitch_deg[0] <= self.low_pitch_deg[1]):
            raise ValueError(f"MountConfig: low ranges must be ordered (z >= 0.1 m), got {self.low_z_m}, "
                             f"{self.low_pitch_deg}")
        if not all(-60.0 <= p <= 60.0 for p in (self.pitch_deg - self.pitch_jitter_deg,
                                                self.pitch_deg + self.pitch_jitter_deg, *self.low_pitch_deg)):
            raise ValueError("MountConfig: pitches must stay within +-60 deg")

    def draw(self, rng: np.random.Generator) -> tuple[float, float]:
        """(camera height m, pitch deg down) of one frame."""
        if self.low_share > 0 and rng.random() < self.low_share:
            return float(rng.uniform(*self.low_z_m)), float(rng.uniform(*self.low_pitch_deg))
        return (float(self.cam_z_m + rng.uniform(-1, 1) * self.cam_z_jitter_m),
                float(self.pitch_deg + rng.uniform(-1, 1) * self.pitch_jitter_deg))

    def fixed(self) -> "MountConfig":
        """The run-time default mount only (validation frames)."""
        return MountConfig(self.cam_z_m, 0.0, self.pitch_deg, 0.0, 0.0, self.low_z_m, self.low_pitch_deg)


@dataclass
class RenderConfig:
    """What to render: which training scenes, how many frames of each, camera mounts and shape variation."""
    first_seed: int = 1_000_000  # first training scene seed (>= 1,000,000)
    scenes: int = 90  # training scenes (seeds first_seed .. first_seed + scenes - 1)
    frames_per_scene: int = 40  # frames per scene
    facing_share: float = 0.7  # share of frames facing a random object (the rest: a random free pose and yaw)
    min_dist: float = 0.5  # m, nearest camera-to-object distance of facing frames
    max_dist: float = 5.0  # m, farthest
    mount: MountConfig = field(default_factory=MountConfig)  # camera mount per frame
    fixed_last: int = 6  # the last scenes (at most all) are rendered at mount.fixed(): validation looks like run time
    size_jitter: float = 0.2  # per-axis proportion factor in [1/(1+j), 1+j] of furniture (training scenes only)

    def __post_init__(self) -> None:
        check_training_seed(self.first_seed)
        if isinstance(self.mount, dict):
            self.mount = MountConfig(**self.mount)
        if not (isinstance(self.scenes, int) and self.scenes >= 1):
            raise ValueError(f"RenderConfig.scenes must be an int >= 1, got {self.scenes!r}")
        if not (isinstance(self.frames_per_scene, int) and self.frames_per_scene >= 1):
            raise ValueError(f"RenderConfig.frames_per_scene must be an int >= 1, got {self.frames_per_scene!r}")
        if not 0.0 <= self.facing_share <= 1.0:
            raise ValueError(f"RenderConfig.facing_share must be in [0, 1], got {self.facing_share}")
        if not 0.0 < self.min_dist < self.max_dist:
            raise ValueError(f"RenderConfig needs 0 < min_dist < max_dist m, got {self.min_dist}, {self.max_dist}")
        if not (isinstance(self.fixed_last, int) and self.fixed_last >= 0):
            raise ValueError(f"RenderConfig.fixed_last must be an int >= 0, got {self.fixed_last!r}")
        if not 0.0 <= self.size_jitter <= 0.5:
            raise ValueError(f"RenderConfig.size_jitter must be in [0, 0.5], got {self.size_jitter}")

    def mount_of_scene(self, seed: int) -> MountConfig:
        """The mount distribution of scene `seed`'s frames."""
        fixed = seed >= self.first_seed + self.scenes - min(self.fixed_last, self.scenes)
        return self.mount.fixed() if fixed else self.mount

    def key(self) -> str:
        """Every setting the rendered cache depends on, as a JSON string (stored in and compared with the cache)."""
        return json.dumps(asdict(self), sort_keys=True)
