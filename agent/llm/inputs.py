"""What the LLMNode knows of the world: the object memory, the current view and the robot's pose."""
from __future__ import annotations

import json

from agent.msgs import Odometry, String


class WorldInputs:
    """Mixin of the LLMNode: /vlm/objects (parsed only when used), /vlm/detections and /odom."""

    objects_log_period = 1.0  # s of bus time between knowledge-log passes over the memory

    def _init_inputs(self) -> None:
        self._objects: list[dict] = []
        self._objects_msg: String | None = None  # newest /vlm/objects not parsed yet
        self._objects_logged = -1e9

    def _on_objects(self, msg: String) -> None:
        # memory arrives with every camera frame; parse it only when it is used (a reply, or the
        # knowledge log at most every `objects_log_period`), not 5 times a second
        self._objects_msg = msg
        if self.memory_log is not None and self.now() - self._objects_logged >= self.objects_log_period:
            self._objects_logged = self.now()
            self.memory_log.on_objects(self.objects, self.now())

    @property
    def objects(self) -> list[dict]:
        """The latest /vlm/objects (a malformed message keeps the previous memory)."""
        msg, self._objects_msg = self._objects_msg, None
        if msg is not None:
            try:
                objs = json.loads(msg.data)
                self._objects = [o for o in objs if isinstance(o, dict) and "id" in o and "label" in o]
            except (ValueError, TypeError):
                self.log.warning("ignoring malformed /vlm/objects")
        return self._objects

    def _on_detections(self, msg: String) -> None:
        try:
            d = json.loads(msg.data)
            self.perception = str(d.get("perception", self.perception))
            self.visible = [o for o in d.get("objects", []) if isinstance(o, dict)]
        except (ValueError, TypeError, AttributeError):
            self.log.warning("ignoring malformed /vlm/detections")

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose
        self.pose = (p.position.x, p.position.y, p.orientation.yaw())
