"""The last gate between any follower and a robot base: limits and watchdogs.

Every command a backend sends passes through ``SafetyGuard.gate``. A normal command
comes out clamped to the velocity limits and rate-limited to the acceleration limits
(both speeding up and slowing down). A stop comes out as exact zero at once: no
camera frame within ``image_timeout``, no odometry within ``odom_timeout``, a
non-finite command, or a reason the caller gives (e-stop, pause, shutdown). The base
itself then brakes at its own acceleration limit, as the Dingo's diff_drive controller
does; a stop is never delayed by this gate's ramp.

Times are the backend's clock (s): the arrival of each frame and odometry message as
the follower saw it, not the capture stamp, so a slow camera (long latency) is not
mistaken for a dead one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from mpf.types import Command


@dataclass(frozen=True)
class SafetyConfig:
    """Limits and timeouts of the gate."""

    max_v: float = field(default=0.8, metadata=dict(
        doc="forward speed limit, both directions (the Dingo's is 1.3)", unit="m/s", range=(0.0, 1.3)))
    max_w: float = field(default=1.0, metadata=dict(
        doc="yaw rate limit (the Dingo's is 4.0)", unit="rad/s", range=(0.0, 4.0)))
    max_acc_v: float = field(default=1.0, metadata=dict(
        doc="change of forward speed per second between normal commands", unit="m/s^2", range=(0.01, 1.0)))
    max_acc_w: float = field(default=2.0, metadata=dict(
        doc="change of yaw rate per second between normal commands", unit="rad/s^2", range=(0.01, 2.0)))
    image_timeout: float = field(default=0.25, metadata=dict(
        doc="zero command when no frame arrived for this long (the Dingo's cmd_vel timeout)",
        unit="s", range=(0.01, 10.0)))
    odom_timeout: float = field(default=0.5, metadata=dict(
        doc="zero command when no odometry arrived for this long", unit="s", range=(0.01, 10.0)))


class SafetyGuard:
    """Stateful gate: call ``image_arrived`` / ``odom_arrived`` as data comes in and
    ``gate`` for every command before it is sent."""

    def __init__(self, cfg: SafetyConfig = SafetyConfig()):
        self.cfg = cfg
        self._last_image: float | None = None
        self._last_odom: float | None = None
        self._last = Command.zero()
        self._last_time: float | None = None

    def image_arrived(self, now: float) -> None:
        self._last_image = now

    def odom_arrived(self, now: float) -> None:
        self._last_odom = now

    def stop_reason(self, now: float) -> str | None:
        """Why the robot must stand at ``now`` (s), from the watchdogs alone; None if it may move."""
        cfg = self.cfg
        if self._last_image is None:
            return "no_image"
        if now - self._last_image > cfg.image_timeout:
            return "stale_image"
        if self._last_odom is None:
            return "no_odometry"
        if now - self._last_odom > cfg.odom_timeout:
            return "stale_odometry"
        return None

    def gate(self, now: float, command: Command, stop: str | None = None) -> tuple[Command, str | None]:
        """The command to send at ``now`` (s) and why it was zeroed (None when it was not).

        ``stop`` names an external reason to stand (e.g. "e_stop", "paused", "shutdown").
        """
        reason = stop or self.stop_reason(now)
        if reason is None and not (math.isfinite(command.v) and math.isfinite(command.w)):
            reason = "not_finite"
        if reason is not None:
            out = Command.zero()
        else:
            dt = 0.0 if self._last_time is None else max(0.0, now - self._last_time)
            out = Command(self._step(self._last.v, command.v, self.cfg.max_v, self.cfg.max_acc_v * dt),
                          self._step(self._last.w, command.w, self.cfg.max_w, self.cfg.max_acc_w * dt))
        self._last, self._last_time = out, now
        return out, reason

    @staticmethod
    def _step(last: float, wanted: float, limit: float, max_change: float) -> float:
        wanted = min(max(wanted, -limit), limit)
        return min(max(wanted, last - max_change), last + max_change)
