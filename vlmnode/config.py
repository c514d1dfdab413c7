"""Typed configuration of the VLMNode: backend choice, thresholds, model paths, memory."""
from __future__ import annotations

from dataclasses import dataclass, field

DEFAULT_VOCABULARY = (
    "table", "chair", "sofa", "bed", "desk", "shelf", "bookshelf", "cabinet", "box", "lamp",
    "plant", "door", "window", "tv", "monitor", "laptop", "cup", "bottle", "book", "bin",
    "fridge", "sink", "toilet", "counter", "stool", "bench", "rug", "picture", "clock", "ball",
)
DEFAULT_COLOURS = ("red", "green", "blue", "yellow", "white", "black", "brown", "grey", "orange", "purple")
DEFAULT_MATERIALS = ("wooden", "metal", "plastic", "glass", "fabric")
# labels that mean "no object": a region CLIP assigns to one of these is dropped (models backend)
DEFAULT_DISTRACTORS = ("wall", "floor", "ceiling", "background")


@dataclass
class VlmConfig:
    """Everything the VLMNode needs; defaults run the embedded oracle backend."""

    backend: str = "oracle"  # "oracle" (simulator ground truth) | "learned" (nacbot-vision) | "models" (BLIP-2 + CLIP + SAM)
    threshold: float = 0.65  # CLIP confidence (softmax probability over candidates) below which an object is "uncertain"
    max_depth: float = 8.0  # m, depth beyond this (or 0/inf) is ignored
    min_mask_px: int = 30  # px, smaller masks are not detections
    pixel_offset: float = 0.0  # px added to pixel indices before K⁻¹ (0.5 when K's cx = W/2 names pixel edges)
    depth_stride: int = 1  # px, subsample mask pixels for back-projection (1 = every pixel)
    # ablations (thesis Table 5.1): the full pipeline verifies labels and localises through masks
    verify: bool = True  # False: every candidate label is taken as verified (no CLIP / confidence check)
    use_masks: bool = True  # False: a detection's box stands for its mask, size unknown (no SAM, no box fit)
    annotate_period: float = 0.5  # s of bus time between /vlm/annotated images (the page's camera view)
    min_frame_period: float = 0.0  # s of bus time between processed frames (0 = every frame)
    tf_tolerance: float = 0.25  # s, how far a TF sample may be from the image stamp when not bracketed
    tf_cache: float = 10.0  # s, TF history kept
    frame_wait: float = 1.0  # s, unpaired images older than this (vs the newest) are dropped

    # sensor validation (issue K): a message failing these is rejected, logged once per reason, counted
    focal_range: tuple[float, float] = (1.0, 1e5)  # px, plausible fx, fy of camera_info (1e-300 is not a lens)
    max_image_px: int = 8192  # px, largest accepted image / camera_info width or height
    bound_xy: float = 200.0  # m, |x| and |y| of any remembered object (the building's extent known to perception)
    bound_z: tuple[float, float] = (-1.0, 5.0)  # m, height range of any remembered object
    max_object_size: float = 50.0  # m, largest accepted object extent per axis
    status_period: float = 1.0  # s of bus time between /vlm/status messages
    stale_frame_s: float = 3.0  # s of bus time without a processed frame after which perception counts as stale

    # object memory
    memory_path: str | None = None  # JSON file; None = in-memory only
    save_period: float = 1.0  # s of bus time between memory writes (and on destroy)
    association_dist: float = 0.6  # m, same-label detections closer than this are one object (models mode)
    stale_after: int = 3  # frames in which an object should be visible but is not seen -> stale
    max_cloud_points: int = 1500  # points kept per object for multi-view box fitting (models mode)

    # per-axis fusion of known-size boxes (vlmnode.boxfit)
    face_tol: float = 0.02  # m, points this close to an extreme belong to that face
    edge_tol: float = 0.01  # m, a silhouette with a border/occlusion-cut pixel this close to its extreme is not a face
    full_extent_tol: float = 0.04  # m, visible extent within this of the size = both faces of that axis seen
    min_face_extent: float = 0.25  # fraction of the size a non-camera-facing silhouette must span to count as a face
    occlusion_tol: float = 0.05  # m, a neighbour this much nearer than the mask's outline hides part of it
    fusion_keep: int = 30  # point estimates kept per object (newest)
    move_tol: float = 0.1  # m, a view contradicting memory by more than this means the object moved (restart)
    hollow_width_categories: tuple[str, ...] = ("door",)  # frames: a visible edge across the width may be an inner edge
    localised_spread: float = 0.05  # m, per-axis half-width below which an object counts as localised
    view_keep: int = 16  # camera positions remembered per object (next-best-view planning, vlmnode.nextview)

    # instability (thesis §3.8.2)
    instability_eps: float = 0.3  # m, per-frame position jump that triggers an exploration scan
    scan_cooldown: float = 5.0  # s, at most one scan request per object in this time

    # models backend (local paths only, never downloaded)
    device: str = "auto"  # "auto" (cuda when present) | "cpu" | "cuda"
    clip_model: str = ""  # "local-dir:/dir" with open_clip_config.json (+ weights) or a built-in name, e.g. "ViT-B-32"
    clip_pretrained: str = ""  # weights file for a built-in clip_model name
    blip2_path: str = ""  # directory written by save_pretrained (config.json, weights, processor files)
    blip2_prompt: str = "a photo of"  # caption prompt
    blip2_max_tokens: int = 12  # tokens per caption
    sam_model_type: str = "vit_b"  # "vit_h" | "vit_l" | "vit_b" | "vit_tiny" (tests)
    sam_checkpoint: str = ""  # .pth file
    sam_points_per_side: int = 4  # point-prompt grid for region proposals
    sam_min_score: float = 0.5  # SAM predicted IoU below this drops a proposal
    mask_nms_iou: float = 0.6  # proposals overlapping more than this are duplicates
    max_regions: int = 8  # regions captioned and verified per frame
    attribute_threshold: float = 0.5  # CLIP probability an attribute needs to be reported
    vocabulary: tuple[str, ...] = DEFAULT_VOCABULARY  # object labels CLIP chooses among
    colours: tuple[str, ...] = DEFAULT_COLOURS
    materials: tuple[str, ...] = DEFAULT_MATERIALS
    distractors: tuple[str, ...] = DEFAULT_DISTRACTORS

    # relations used in answers
    near_dist: float = 1.0  # m, footprint gap for "near"
    next_to_gap: float = 0.5  # m, footprint gap for "next to"
    extra: dict = field(default_factory=dict)  # free-form backend options

    def validate(self) -> "VlmConfig":
        """Raise ValueError naming the first bad field; returns self."""
        from vlmnode.backends import BACKENDS
        if self.backend not in BACKENDS:
            raise ValueError(f"unknown perception backend {self.backend!r}; choices: {', '.join(sorted(BACKENDS))}")
        if not (isinstance(self.threshold, (int, float)) and 0.0 <= self.threshold <= 1.0):
            raise ValueError(f"VlmConfig.threshold must be in [0, 1], got {self.threshold}")
        for name in ("max_depth", "association_dist", "instability_eps", "tf_tolerance", "tf_cache", "face_tol", "edge_tol",
                     "full_extent_tol", "min_face_extent", "occlusion_tol", "move_tol", "localised_spread"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and v > 0):
                raise ValueError(f"VlmConfig.{name} must be > 0, got {v!r}")
        for name in ("min_mask_px", "depth_stride", "stale_after", "max_regions", "sam_points_per_side",
                     "fusion_keep", "view_keep"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= 1):
                raise ValueError(f"VlmConfig.{name} must be an int >= 1, got {v!r}")
        lo, hi = self.focal_range
        if not (0 < lo < hi and hi < float("inf")):
            raise ValueError(f"VlmConfig.focal_range must be 0 < lo < hi < inf px, got {self.focal_range!r}")
        zlo, zhi = self.bound_z
        if not (zlo < zhi):
            raise ValueError(f"VlmConfig.bound_z must be (low, high) m with low < high, got {self.bound_z!r}")
        for name in ("bound_xy", "max_object_size", "status_period", "stale_frame_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and 0 < v < float("inf")):
                raise ValueError(f"VlmConfig.{name} must be a finite number > 0, got {v!r}")
        if not (isinstance(self.max_image_px, int) and self.max_image_px >= 1):
            raise ValueError(f"VlmConfig.max_image_px must be an int >= 1, got {self.max_image_px!r}")
        return self
