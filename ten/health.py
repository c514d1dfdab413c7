"""Sensor loss watch of the TEN: /scan, /odom or /tf, once flowing, silent past its TenConfig limit is a
fault; the robot is held at zero while it lasts (issue K)."""
from __future__ import annotations

from dataclasses import dataclass

from ten.config import TenConfig


@dataclass(frozen=True)
class SensorEvent:
    """What changed this control cycle: ``lost`` (a new fault), ``fail`` (a fault that lasted
    ``fault_fail_after`` while a task runs) or ``back`` (every sensor flows again)."""
    kind: str     # lost | fail | back
    message: str  # lost: the fault; fail: the failure reason; back: the topic that came back


class SensorWatch:
    """Tells when a sensor that was flowing went silent, how long ago, and when it came back."""

    def __init__(self, cfg: TenConfig):
        self.cfg = cfg
        self.fault: str | None = None  # e.g. "lost /scan for 0.4 s" while a sensor that was flowing is silent
        self._topic: str | None = None  # the silent topic
        self._since = 0.0               # bus time the current fault was detected

    def check(self, now: float, last_scan_t: float | None, last_odom_t: float | None,
              last_tf_t: float | None, task_running: bool) -> SensorEvent | None:
        """Compare each sensor's last message time with its limit (a sensor never heard from is no fault:
        the safety filter holds zero then); returns the event to act on, if any."""
        c = self.cfg
        lost = None
        for topic, ts, limit in (("/scan", last_scan_t, c.scan_loss_timeout),
                                 ("/odom", last_odom_t, c.odom_loss_timeout),
                                 ("/tf", last_tf_t, c.tf_loss_timeout)):
            if ts is not None and now - ts > limit:
                lost = (topic, now - ts)
                break
        if lost is not None:
            if self.fault is None:
                self.fault, self._topic, self._since = f"lost {lost[0]} for {lost[1]:.1f} s", lost[0], now
                return SensorEvent("lost", self.fault)
            if task_running and now - self._since >= c.fault_fail_after:
                return SensorEvent("fail", f"lost {lost[0]} for {lost[1]:.1f} s: stopped")
            return None
        if self.fault is not None:
            topic, self.fault, self._topic = self._topic, None, None
            return SensorEvent("back", topic)
        return None
