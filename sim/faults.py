"""The scenario's ``faults:`` section: perception and odometry faults injected on purpose.

Faults that existing sections already express are set there (frame drops:
``camera.effects.drop_rate``; detector misses, false positives and box jitter:
``detector``; motion blur: ``camera.effects.motion_blur``; illumination change:
``arena.lighting.changes``). This section adds what they cannot:

- ``blackouts``: bursts in which no frame is delivered (frames captured in
  [at, at + duration) are lost, whatever ``drop_rate`` says);
- ``extra_latency``: added to ``camera.latency``;
- ``odometry_yaw_drift``: a constant heading error rate of the wheel odometry (a gyro
  bias or a systematic slip), on top of ``robot.odometry`` calibration errors;
- ``cut_in``: a look-alike of the target who waits out of the way, walks (via optional
  waypoints) toward the robot at time ``at`` until ``approach`` m from it, so that she
  stands between robot and target, holds there, and walks back the way she came.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from mpf.configio import Uniform
from mpf.types import Odometry, Pose2D
from sim.humans import ApproachRobot, PersonConfig, StartPose, Wait, WalkTo
from sim.humans.config import Step


@dataclass(frozen=True)
class Blackout:
    """A burst without frames."""

    at: float | Uniform = field(metadata=dict(doc="start of the burst", unit="s", range=(0.0, None)))
    duration: float = field(default=1.0, metadata=dict(
        doc="length of the burst: frames captured in [at, at + duration) are lost", unit="s",
        range=(0.001, 60.0)))


@dataclass(frozen=True)
class CutIn:
    """A look-alike of the follow target stepping between robot and target."""

    at: float | Uniform = field(metadata=dict(doc="time she starts walking in", unit="s", range=(0.0, None)))
    start: tuple[float, float] = field(metadata=dict(
        doc="where she waits before and returns to after (world; best out of the camera's view)", unit="m"))
    via: tuple[tuple[float, float], ...] = field(default=(), metadata=dict(
        doc="waypoints walked from start before turning toward the robot (and back after)", unit="m"))
    approach: float = field(default=0.8, metadata=dict(
        doc="she walks toward the robot until this close to its centre", unit="m", range=(0.5, 5.0)))
    hold: float = field(default=2.0, metadata=dict(doc="how long she stands there", unit="s",
                                                   range=(0.0, 60.0)))
    speed: float = field(default=1.2, metadata=dict(doc="walking speed", unit="m/s", range=(0.05, 3.0)))
    similarity: float = field(default=1.0, metadata=dict(
        doc="look-alike similarity to the target (1 identical clothes)", range=(0.0, 1.0)))
    name: str = field(default="cut_in", metadata=dict(doc="her name in logs (must be unused)"))


@dataclass(frozen=True)
class FaultsConfig:
    """Injected faults; all off by default."""

    blackouts: tuple[Blackout, ...] = field(default=(), metadata=dict(
        doc="bursts without frames: {at: s, duration: s}"))
    extra_latency: float = field(default=0.0, metadata=dict(
        doc="added to camera.latency (capture to delivery)", unit="s", range=(0.0, 1.0)))
    odometry_yaw_drift: float = field(default=0.0, metadata=dict(
        doc="heading error rate added to the wheel odometry", unit="rad/s", range=(-0.5, 0.5)))
    cut_in: CutIn | None = field(default=None, metadata=dict(
        doc="a look-alike of the target steps between robot and target; null = none"))


def blackout_windows(faults: FaultsConfig) -> list[tuple[float, float]]:
    """[start, end) capture-time windows (s) of a resolved config's blackouts, sorted."""
    return sorted((float(b.at), float(b.at) + b.duration) for b in faults.blackouts)


def in_blackout(windows: list[tuple[float, float]], t: float) -> bool:
    """Whether capture time ``t`` (s) falls in a blackout window."""
    return any(start - 1e-9 <= t < end - 1e-9 for start, end in windows)


def _cut_in_steps(cut: CutIn) -> list[tuple[Step, str | None]]:
    """The cut-in's path (wait, walk in, approach the robot, hold, walk back the same way),
    each step with the ``faults.cut_in`` field it walks to (None: no waypoint)."""
    there = [(WalkTo(tuple(map(float, p)), cut.speed), f"faults.cut_in.via[{k}]") for k, p in enumerate(cut.via)]
    return ([(Wait(cut.at), None)] + there + [(ApproachRobot(cut.approach, cut.speed), None), (Wait(cut.hold), None)]
            + there[::-1] + [(WalkTo(tuple(cut.start), cut.speed), "faults.cut_in.start")])


def cut_in_person(cut: CutIn, target: str) -> PersonConfig:
    """The scripted look-alike of a cut-in, facing her first waypoint."""
    first = tuple(map(float, cut.via[0])) if cut.via else None
    yaw = 0.0 if first is None else math.atan2(first[1] - cut.start[1], first[0] - cut.start[0])
    return PersonConfig(name=cut.name, like=target, similarity=cut.similarity,
                        start=StartPose(float(cut.start[0]), float(cut.start[1]), yaw),
                        path=tuple(step for step, _ in _cut_in_steps(cut)))


def cut_in_fields(cut: CutIn) -> tuple[str | None, ...]:
    """Per step of ``cut_in_person``'s path, the scenario field its waypoint comes from."""
    return tuple(where for _, where in _cut_in_steps(cut))


class DriftedOdometry:
    """Wheel odometry with a heading error growing at ``yaw_rate`` (rad/s).

    Each update takes the true-wheel estimate's motion since the previous one in the
    body frame and applies it to the drifted pose, whose heading also turns by
    ``yaw_rate * dt``; so position errors grow with distance driven, as with a gyro bias.
    """

    def __init__(self, yaw_rate: float, first: Odometry):
        self.yaw_rate = yaw_rate
        self._previous = first
        self._latest = first

    @property
    def latest(self) -> Odometry:
        return self._latest

    def update(self, odom: Odometry) -> Odometry:
        """Feed the next wheel odometry estimate; returns the drifted one."""
        if self.yaw_rate == 0.0:
            self._previous = self._latest = odom
            return odom
        a, b, d = self._previous.pose, odom.pose, self._latest.pose
        c, s = math.cos(a.yaw), math.sin(a.yaw)
        dx, dy = b.x - a.x, b.y - a.y
        fwd, left = c * dx + s * dy, -s * dx + c * dy  # motion in the previous body frame
        cd, sd = math.cos(d.yaw), math.sin(d.yaw)
        dt = max(odom.stamp - self._previous.stamp, 0.0)
        yaw = math.remainder(d.yaw + (b.yaw - a.yaw) + self.yaw_rate * dt, 2 * math.pi)
        pose = Pose2D(d.x + cd * fwd - sd * left, d.y + sd * fwd + cd * left, yaw)
        self._previous = odom
        self._latest = Odometry(odom.stamp, pose, odom.v, odom.w + self.yaw_rate)
        return self._latest
