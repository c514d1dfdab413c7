"""A small TF buffer: time-stamped transforms of a frame tree, looked up at a stamp (one for every node;
the quaternion/matrix helpers are agent.core.geometry's)."""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from agent.core.geometry import make_transform


def _slerp(q0: np.ndarray, q1: np.ndarray, a: float) -> np.ndarray:
    d = float(np.dot(q0, q1))
    if d < 0:
        q1, d = -q1, -d
    if d > 0.9995:
        q = q0 + a * (q1 - q0)
        return q / np.linalg.norm(q)
    th = math.acos(min(1.0, d))
    return (math.sin((1 - a) * th) * q0 + math.sin(a * th) * q1) / math.sin(th)


@dataclass
class _Link:
    parent: str
    times: list[float] = field(default_factory=list)
    trans: list[np.ndarray] = field(default_factory=list)
    quats: list[np.ndarray] = field(default_factory=list)


class TFBuffer:
    """Keeps `cache` seconds of each parent→child transform; a link seen once is static."""

    def __init__(self, cache: float = 10.0, tolerance: float = 0.25):
        self.cache, self.tolerance = cache, tolerance
        self._links: dict[str, _Link] = {}

    def add(self, parent: str, child: str, t: float, translation, quat) -> None:
        """Record child's pose in parent at time t (ROS TransformStamped semantics)."""
        parent, child = parent.lstrip("/"), child.lstrip("/")
        link = self._links.get(child)
        if link is None or link.parent != parent:
            link = self._links[child] = _Link(parent)
        i = bisect.bisect_right(link.times, t)
        if i > 0 and link.times[i - 1] == t:  # same stamp: replace
            i -= 1
            del link.times[i], link.trans[i], link.quats[i]
        link.times.insert(i, t)
        link.trans.insert(i, np.asarray(translation, float))
        q = np.asarray(quat, float)
        link.quats.insert(i, q / (np.linalg.norm(q) or 1.0))
        while len(link.times) > 2 and link.times[-1] - link.times[0] > self.cache:
            del link.times[0], link.trans[0], link.quats[0]

    def add_message(self, msg) -> None:
        """Add every TransformStamped of a TFMessage."""
        for ts in msg.transforms:
            tr, q = ts.transform.translation, ts.transform.rotation
            self.add(ts.header.frame_id, ts.child_frame_id, ts.header.stamp.to_sec(),
                     (tr.x, tr.y, tr.z), (q.x, q.y, q.z, q.w))

    def _link_at(self, child: str, t: float) -> np.ndarray:
        link = self._links[child]
        n = len(link.times)
        if n == 1:
            return make_transform(link.trans[0], link.quats[0])
        i = bisect.bisect_left(link.times, t)
        if i < n and link.times[i] == t:
            return make_transform(link.trans[i], link.quats[i])
        if 0 < i < n:
            t0, t1 = link.times[i - 1], link.times[i]
            a = (t - t0) / (t1 - t0)
            tr = (1 - a) * link.trans[i - 1] + a * link.trans[i]
            return make_transform(tr, _slerp(link.quats[i - 1], link.quats[i], a))
        j = 0 if i == 0 else n - 1
        if abs(link.times[j] - t) <= self.tolerance:
            return make_transform(link.trans[j], link.quats[j])
        raise LookupError(f"no transform {link.parent}->{child} at t={t:.3f}; have "
                          f"[{link.times[0]:.3f}, {link.times[-1]:.3f}]")

    def lookup(self, target: str, source: str, t: float) -> np.ndarray:
        """4x4 T with p_target = T @ p_source at time t; LookupError when not available."""
        target, source = target.lstrip("/"), source.lstrip("/")
        chain_s = self._chain(source)
        chain_t = self._chain(target)
        common = next((f for f in chain_s if f in chain_t), None)
        if common is None:
            raise LookupError(f"frames {source!r} and {target!r} are not connected; known: {sorted(self.frames())}")
        t_common_source = np.eye(4)
        for f in chain_s[:chain_s.index(common)]:
            t_common_source = self._link_at(f, t) @ t_common_source
        t_common_target = np.eye(4)
        for f in chain_t[:chain_t.index(common)]:
            t_common_target = self._link_at(f, t) @ t_common_target
        return np.linalg.inv(t_common_target) @ t_common_source

    def can_transform(self, target: str, source: str, t: float) -> bool:
        try:
            self.lookup(target, source, t)
            return True
        except LookupError:
            return False

    def _chain(self, frame: str) -> list[str]:
        chain = [frame]
        while frame in self._links and len(chain) < 64:
            frame = self._links[frame].parent
            chain.append(frame)
        return chain

    def frames(self) -> set[str]:
        return set(self._links) | {l.parent for l in self._links.values()}
