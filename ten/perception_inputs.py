"""TEN inputs from the VLMNode: detections for the search's interest map, and scan requests for an
unstable goal object (thesis §3.8.2: look around before committing to a jumpy position)."""
from __future__ import annotations

import json
import math

import numpy as np

from agent.core.msgs import String
from ten.goal_inputs import compose
from ten.primitives import Primitive
from ten.search import SearchBehaviour
from ten.tasks import Task


class PerceptionInputs:
    """Mixin of the TaskExecutionNode: /vlm/detections and /vlm/request_scan."""

    def _pose_at(self, t: float) -> tuple[float, float, float] | None:
        """Map-frame robot pose at bus time t (nearest odometry sample)."""
        if not self.pose_hist:
            return self.pose
        best = min(self.pose_hist, key=lambda s: abs(s[0] - t))
        return compose(self.T_map_odom, best[1])

    def _on_request_scan(self, msg: String) -> None:
        """The VLMNode saw the goal object's position jump (thesis §3.8.2): look around in place once,
        then re-plan to its refreshed estimate, instead of committing to the jumpy one."""
        try:
            d = json.loads(msg.data)
            oid = str(d["object_id"])
        except (ValueError, TypeError, KeyError) as e:
            self.log.warning("ignoring malformed /vlm/request_scan: %s", e)
            return
        t = self.task
        if (t is None or t.kind != "goto" or t.behaviour is not None or t.target_id != oid
                or t.state not in ("planning", "navigating") or oid in t.scanned or t.scan is not None):
            return
        t.scanned.add(oid)
        t.scan = Primitive("rotate", 2 * math.pi, self.cfg)
        label = (self.objects.get(oid) or {}).get("label") or oid
        self._set_state("rotating", f"the {label}'s position looked unstable; looking around before going on")

    def _on_detections(self, msg: String) -> None:
        """Feed the search's interest map with the current frame's verified objects."""
        t = self.task
        if t is None or not isinstance(t.behaviour, SearchBehaviour) or self.cfg.search_guidance != "interest":
            return
        if self.cam_k is None or self.T_base_cam is None or self.map is None:
            return
        try:
            d = json.loads(msg.data)
            objs = d.get("objects", []) if isinstance(d, dict) else []
            stamp_t = float(d.get("stamp", self.now())) if isinstance(d, dict) else self.now()
            if not isinstance(objs, list):
                raise ValueError("'objects' is not a list")
        except (ValueError, TypeError) as e:
            self.log.warning("ignoring malformed /vlm/detections: %s", e)
            return
        pose = self._pose_at(stamp_t)
        if pose is None:
            return
        c, s = math.cos(pose[2]), math.sin(pose[2])
        T_map_base = np.array([[c, -s, 0, pose[0]], [s, c, 0, pose[1]], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        m = self.map
        try:
            t.behaviour.on_detections(objs, T_map_base @ self.T_base_cam, self.cam_k, self.cam_width,
                                      m.logodds < self.cfg.free_threshold, m.occupied(), m.resolution, m.origin)
        except (ValueError, TypeError, KeyError) as e:
            self.log.warning("detections not used for the interest map: %s", e)

    def _step_lookaround(self, t: Task, now: float) -> tuple[float, float]:
        """One control cycle of the look-around asked for by /vlm/request_scan; re-plans when done."""
        v, w, done = t.scan.step(self.odom_pose)
        if done:
            t.scan = None
            self._set_state("planning", "looked around; planning to the refreshed position")
            self._plan()
            self.monitor.reset(now)
            return 0.0, 0.0
        return v, w
