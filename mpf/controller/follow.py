"""Person-following controller: keep the target at a set distance straight ahead.

Input is the target's position (and, when known, velocity) in base_link at a stamp;
output is a base ``Command`` within the configured velocity and acceleration limits.
The paper's controller holds a given x and drives y to zero with PID; we add an
optional feed-forward of the target's own forward speed, without which a P/PI loop
lags a walking person by metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mpf.controller.pid import Pid, PidGains
from mpf.safety import SafetyConfig
from mpf.types import Command


@dataclass(frozen=True)
class FollowConfig:
    """Gains, limits and policies of the following controller."""

    distance: float = field(default=1.5, metadata=dict(
        doc="following distance kept to the target (base_link x)", unit="m", range=(0.3, 5.0)))
    distance_pid: PidGains = field(default_factory=lambda: PidGains(kp=0.8, ki=0.1, kd=0.0, i_clamp=0.2))
    heading_pid: PidGains = field(default_factory=lambda: PidGains(kp=1.5, ki=0.1, kd=0.05, i_clamp=0.2))
    feedforward: float = field(default=1.0, metadata=dict(
        doc="share of the target's forward speed added to v", range=(0.0, 1.5)))
    max_v: float | None = field(default=None, metadata=dict(
        doc="the controller's own forward speed cap, below the robot's (mpf.safety.SafetyConfig.max_v, "
            "which also gates every command); null: the robot's", unit="m/s", range=(0.0, 1.3)))
    max_w: float | None = field(default=None, metadata=dict(
        doc="the controller's own yaw rate cap; null: the robot's safety.max_w", unit="rad/s", range=(0.0, 4.0)))
    max_acc_v: float | None = field(default=None, metadata=dict(
        doc="the controller's own forward acceleration cap; null: the robot's safety.max_acc_v",
        unit="m/s^2", range=(0.01, 1.0)))
    max_acc_w: float | None = field(default=None, metadata=dict(
        doc="the controller's own yaw acceleration cap; null: the robot's safety.max_acc_w",
        unit="rad/s^2", range=(0.01, 2.0)))
    stop_distance: float = field(default=0.65, metadata=dict(
        doc="forward speed is capped so the robot can stop (at max_acc_v) before the target, "
            "counting her closing speed, is this close (0.65 m: the Dingo's bumper 0.28 m, "
            "a body 0.2-0.25 m, 0.15 m to spare)",
        unit="m", range=(0.2, 5.0)))
    range_margin: float = field(default=0.0, metadata=dict(
        doc="the target's stopping cap takes her to be x / (1 + range_margin) ahead when her "
            "estimate says x (a box width reads people too far more often than too near: "
            "0.33 is the far-side spread measured on the simulator's people, "
            "experiments/width_range_error.py; 1.1 covers a person seen side-on); 0: trust the "
            "estimate and follow as close as `distance` (docs/pipeline.md has what 0.33 and 1.1 did)",
        range=(0.0, 2.0)))
    others_range_margin: float = field(default=1.1, metadata=dict(
        doc="the same for the caps from the other people in the robot's lane; 1.1: a person "
            "seen side-on, whose box is as wide as her body is deep (about 0.26 m against the "
            "width model's 0.55 m), can be 2.1x nearer than her width range says "
            "(docs/pipeline.md has what it did)",
        range=(0.0, 2.0)))
    clearance: float = field(default=0.55, metadata=dict(
        doc="a person other than the target this close to the robot's centre line (the Dingo's "
            "half width 0.26 m + a body 0.25 m + 0.04 m), now or within `lookahead`, caps forward "
            "speed so the robot stops stop_distance short of her, counting her closing speed",
        unit="m", range=(0.0, 5.0)))
    lookahead: float = field(default=1.0, metadata=dict(
        doc="how far ahead (at their current velocity) other people's positions are checked "
            "against `clearance`", unit="s", range=(0.0, 5.0)))
    reverse: bool = field(default=False, metadata=dict(doc="back away when the target is closer than distance"))
    drive_bearing: float = field(default=math.radians(45.0), metadata=dict(
        doc="drive forward only while |bearing| is below this", unit="rad", range=(0.0, math.pi)))
    stale_after: float = field(default=0.5, metadata=dict(
        doc="a target estimate older than this commands zero", unit="s", range=(0.0, 10.0)))
    lost_policy: Literal["stop", "turn_to_last"] = field(default="stop", metadata=dict(
        doc="without a target: stop, or turn in place toward the last bearing for lost_turn_time"))
    lost_turn_time: float = field(default=3.0, metadata=dict(
        doc="how long turn_to_last keeps turning", unit="s", range=(0.0, 60.0)))
    lost_turn_rate: float = field(default=0.5, metadata=dict(
        doc="yaw rate of turn_to_last", unit="rad/s", range=(0.0, 2.0)))


REFERENCE_CODE = FollowConfig(
    distance=1.0, distance_pid=PidGains(kp=0.1), heading_pid=PidGains(kp=0.1), feedforward=0.0,
    max_v=0.1, max_w=0.1, stop_distance=0.2)
"""The released reference code's controller: w = clip(0.1 atan2(y, x), +-0.1),
v = clip(0.1 (x - 1.0), 0, 0.1) while |bearing| < 45 deg, no reversing, 0.5 s stale stop."""


@dataclass(frozen=True)
class TargetInBase:
    """Target position (m) and optional velocity (m/s) in base_link at ``stamp`` (s):
    (2,) arrays or (x, y) tuples."""

    stamp: float
    position: np.ndarray | tuple[float, float]
    velocity: np.ndarray | tuple[float, float] | None = None


@dataclass(frozen=True)
class Limits:
    """The limits a controller drives within (m/s, rad/s, m/s^2, rad/s^2)."""

    max_v: float
    max_w: float
    max_acc_v: float
    max_acc_w: float


def effective_limits(cfg: FollowConfig, robot: SafetyConfig) -> Limits:
    """The robot's limits, lowered where the controller has a cap of its own."""
    def cap(own: float | None, robots: float) -> float:
        return robots if own is None else min(own, robots)

    return Limits(cap(cfg.max_v, robot.max_v), cap(cfg.max_w, robot.max_w),
                  cap(cfg.max_acc_v, robot.max_acc_v), cap(cfg.max_acc_w, robot.max_acc_w))


class FollowController:
    """Turns target estimates into limited base commands; one call per control cycle.
    ``robot`` is the robot's safety config: its limits bound the controller's own."""

    def __init__(self, cfg: FollowConfig, robot: SafetyConfig = SafetyConfig()):
        self.cfg = cfg
        self.limits = effective_limits(cfg, robot)
        self._distance = Pid(cfg.distance_pid)
        self._heading = Pid(cfg.heading_pid)
        self.reset()

    def reset(self) -> None:
        self._distance.reset()
        self._heading.reset()
        self._last = Command.zero()
        self._last_time: float | None = None
        self._last_seen: TargetInBase | None = None

    def step(self, now: float, target: TargetInBase | None, others: np.ndarray | None = None) -> Command:
        """Command at time ``now`` (s) given the latest estimate (None: no target) and the
        other people ``others``: N rows x, y (m), vx, vy (m/s, world velocity in
        base_link axes), as an (N, 4) array or a list of 4-tuples, or None."""
        dt = 0.0 if self._last_time is None else max(now - self._last_time, 0.0)
        self._last_time = now
        if target is not None and now - target.stamp <= self.cfg.stale_after:
            self._last_seen = target
            age = max(now - target.stamp, 0.0)
            wanted = self._follow(target, dt, age)
            if others is not None and len(others):
                rows = others.tolist() if isinstance(others, np.ndarray) else others
                wanted = Command(min(wanted.v, self._speed_before(rows, age)), wanted.w)
        else:
            self._distance.reset()
            self._heading.reset()
            wanted = self._lost(now)
        self._last = self._limit(wanted, dt)
        return self._last

    def _follow(self, target: TargetInBase, dt: float, age: float) -> Command:
        cfg = self.cfg
        x, y = float(target.position[0]), float(target.position[1])
        bearing = math.atan2(y, x)
        w = self._heading.step(bearing, dt)
        v = self._distance.step(x - cfg.distance, dt)
        closing = 0.0
        if target.velocity is not None:
            vx = float(target.velocity[0])
            v += cfg.feedforward * vx
            closing = max(-vx, 0.0)
        if abs(bearing) >= cfg.drive_bearing:
            v = 0.0
        v = min(v, self._stopping_speed(x, closing, age, cfg.range_margin))
        if not cfg.reverse:
            v = max(v, 0.0)
        return Command(v, w)

    def _stopping_speed(self, x: float, closing: float, delay: float, margin: float) -> float:
        """Fastest forward speed v (m/s) that still stops stop_distance short of something
        estimated x m ahead (taken as x / (1 + margin)) coming closer at ``closing`` m/s,
        when braking can start only ``delay`` s from now (the age of the estimate: a stop
        that happened since is not yet seen): v delay + v^2 / 2a + closing (delay + v / a) <= gap."""
        gap = max(x / (1.0 + margin) - self.cfg.stop_distance - closing * delay, 0.0)
        a = self.limits.max_acc_v
        b = a * delay + closing
        return math.sqrt(b * b + 2.0 * a * gap) - b

    def _speed_before(self, others: list, age: float) -> float:
        """Speed cap (m/s) from the people ahead within ``clearance`` of the centre line
        now or ``lookahead`` seconds on (or crossing it), seen in estimates ``age`` s old."""
        cfg = self.cfg
        cap = math.inf
        for x, y, vx, vy in others:  # a few rows: plain floats beat numpy here
            later = y + vy * cfg.lookahead
            if x > 0.0 and (abs(y) < cfg.clearance or abs(later) < cfg.clearance
                            or _sign(y) != _sign(later)):
                cap = min(cap, self._stopping_speed(x, max(-vx, 0.0), age, cfg.others_range_margin))
        return cap

    def _lost(self, now: float) -> Command:
        cfg, seen = self.cfg, self._last_seen
        if cfg.lost_policy == "turn_to_last" and seen is not None and now - seen.stamp <= cfg.lost_turn_time:
            side = math.copysign(1.0, float(seen.position[1]))
            return Command(0.0, side * cfg.lost_turn_rate)
        return Command.zero()

    def _limit(self, wanted: Command, dt: float) -> Command:
        cfg = self.limits
        v = _clip(wanted.v, -cfg.max_v if self.cfg.reverse else 0.0, cfg.max_v)
        w = _clip(wanted.w, -cfg.max_w, cfg.max_w)
        v = _clip(v, self._last.v - cfg.max_acc_v * dt, self._last.v + cfg.max_acc_v * dt)
        w = _clip(w, self._last.w - cfg.max_acc_w * dt, self._last.w + cfg.max_acc_w * dt)
        return Command(v, w)


def _sign(value: float) -> int:
    return 1 if value > 0.0 else -1 if value < 0.0 else 0


def _clip(value: float, lo: float, hi: float) -> float:
    if not math.isfinite(value):
        return 0.0
    return min(max(value, lo), hi)
