"""What a TEN behaviour (search, route following) sees each control cycle and what it may ask for."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ten.camera import CameraMount
from ten.costmap import Costmap
from ten.goals import GoalPose
from ten.mapping import OccupancyMap


@dataclass
class View:
    """The node's state a behaviour decides on (read-only by convention)."""
    now: float                              # s, bus time
    pose: tuple[float, float, float]        # map frame x, y (m), yaw (rad)
    map: OccupancyMap
    costmap: Costmap
    objects: dict[str, dict]                # /vlm/objects by id
    busy: str | None                        # sub-step running: None | goto | primitive
    rooms: list = field(default_factory=list)  # ten.rooms.RoomArea of /map/rooms (empty without a plan)
    camera: CameraMount | None = None       # the colour camera's mount and view (TF + camera_info; None until known)

    def free(self) -> np.ndarray:
        return self.map.logodds < self.map.cfg.free_threshold

    def robot_cell(self) -> tuple[int, int]:
        return self.costmap.world_to_cell(self.pose[0], self.pose[1])


@dataclass
class Action:
    """A behaviour's request: wait | rotate (angle rad, + = left) | drive (m) | goto (goal) |
    found (target_id) | succeed | fail (message is the reason the LLMNode says)."""
    kind: str
    goal: GoalPose | None = None
    amount: float = 0.0
    target_id: str | None = None
    message: str = ""


class Behaviour(Protocol):
    """What the executor asks of a search or route behaviour (ten.search, ten.route)."""
    state_name: str          # the task state while it runs: "searching" | "navigating"
    message: str             # what it is doing, for /ten/status
    progress: float          # 0..1
    recovery_tries_field: str  # the TenConfig field naming its sub-goals' recovery budget

    def tick(self, view: View) -> Action | None:
        """What to do this control cycle (None: go on with the current sub-step)."""

    def on_sub_done(self, view: View, kind: str, ok: bool, why: str = "") -> None:
        """A goto / primitive sub-step ended (``ok``) or was dropped (``why``)."""

    def status_extra(self) -> dict:
        """Extra /ten/status keys (search, route)."""
