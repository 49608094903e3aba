"""Following metrics accumulated from ground truth over an episode."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sim.contacts import ContactLog

FOLLOW_BAND = (1.0, 2.0)
"""Distance band (m) of the Habitat 3.0 following rate."""
FACING = math.radians(30.0)
"""Largest |bearing| (rad) that counts as facing the target."""


@dataclass
class FollowMetrics:
    """Accumulates per-frame and per-control-tick ground truth; ``summary()`` at the end.

    Distances are horizontal, base_link origin to the person's vertical axis (m).
    Contacts with people are judged by ``sim.contacts`` (``names``: the people's names).
    """

    follow_distance: float
    names: tuple[str, ...] = ()
    frames: int = 0
    delivered: int = 0
    target_visible_frames: int = 0
    following_frames: int = 0
    distance_errors: list[float] = field(default_factory=list)
    min_person_distance: float = math.inf
    obstacle_contacts: int = 0
    path_length: float = 0.0
    contacts: ContactLog = field(init=False)
    _on_obstacle: bool = False
    _last_xy: np.ndarray | None = None

    def __post_init__(self):
        self.contacts = ContactLog(self.names)

    def on_tick(self, world, command) -> None:
        """Control-rate update from a World's ground truth with ``command`` in force:
        distances, path length, contact onsets per person (with fault) and with walls or
        furniture."""
        pose, v, _ = world.robot.ground_truth()
        robot_xy = np.array([pose.x, pose.y])
        people_xy = world.people_xy()
        touching, on_obstacle = world.touching()
        if len(people_xy):
            d = np.linalg.norm(people_xy - robot_xy, axis=1)
            self.min_person_distance = min(self.min_person_distance, float(d.min()))
        self.contacts.on_tick(world.time, pose, v, command.v, people_xy, world.people_velocity(), touching)
        self.obstacle_contacts += int(on_obstacle and not self._on_obstacle)
        self._on_obstacle = on_obstacle
        if self._last_xy is not None:
            self.path_length += float(np.linalg.norm(robot_xy - self._last_xy))
        self._last_xy = np.array(robot_xy, float)

    def on_frame(self, target_in_base: np.ndarray, target_visible: bool, delivered: bool) -> None:
        """Camera-rate update with the target's true position in base_link (m)."""
        self.frames += 1
        self.delivered += int(delivered)
        self.target_visible_frames += int(target_visible)
        distance = float(np.hypot(*target_in_base[:2]))
        self.distance_errors.append(abs(distance - self.follow_distance))
        bearing = math.atan2(target_in_base[1], target_in_base[0])
        if FOLLOW_BAND[0] <= distance <= FOLLOW_BAND[1] and abs(bearing) <= FACING:
            self.following_frames += 1

    def summary(self) -> dict[str, float | int]:
        frames = max(self.frames, 1)
        errors = np.array(self.distance_errors) if self.distance_errors else np.zeros(1)
        return {
            "frames": self.frames,
            "frames_delivered": self.delivered,
            **self.contacts.summary(),
            "obstacle_contacts": self.obstacle_contacts,
            "min_person_distance_m": round(self.min_person_distance, 4) if math.isfinite(self.min_person_distance) else None,
            "mean_follow_distance_error_m": round(float(errors.mean()), 4),
            "median_follow_distance_error_m": round(float(np.median(errors)), 4),
            "following_rate": round(self.following_frames / frames, 4),
            "target_visible_ratio": round(self.target_visible_frames / frames, 4),
            "path_length_m": round(self.path_length, 3),
        }


APPROACH_DISTANCE = 0.5
"""A person closer than this (m, base_link origin to the person's axis) must not be driven toward."""
BODY_RADIUS = 0.25
"""A person's half width (m): one counts as ahead when within the footprint's half width plus this."""


@dataclass
class SafetyMetrics:
    """Safety under faults, from ground truth and the commands actually sent.

    - ``approach_violations``: base control cycles whose command has v > 0 while a
      person is ahead (x > 0 in base_link) within ``half_width`` of the centre line
      (the footprint's half width plus BODY_RADIUS) and closer than APPROACH_DISTANCE
      to base_link.
    - ``blackout_stop_latency_s``, per blackout window [a, b) of capture times: from
      the arrival of the last frame captured before a (perception goes dark at the
      robot) to the first send from which every command until the next frame arrival
      is exactly zero; the max over windows. ``..._from_start_s`` measures from a
      instead. None (fails any threshold) when the command never got to zero.
    """

    half_width: float
    blackouts: list[tuple[float, float]]
    approach_violations: int = 0
    _arrivals: list[tuple[float, float]] = field(default_factory=list)
    _sends: list[tuple[float, bool]] = field(default_factory=list)

    def on_tick(self, robot_pose, people_xy: np.ndarray, command) -> None:
        """Control-rate check of the command in force against the people's true positions."""
        if command.v <= 0.0 or not len(people_xy):
            return
        c, s = math.cos(robot_pose.yaw), math.sin(robot_pose.yaw)
        d = people_xy - [robot_pose.x, robot_pose.y]
        x, y = d[:, 0] * c + d[:, 1] * s, -d[:, 0] * s + d[:, 1] * c
        near = (x > 0.0) & (np.abs(y) <= self.half_width) & (np.hypot(x, y) < APPROACH_DISTANCE)
        self.approach_violations += int(near.any())

    def on_arrival(self, stamp: float, t: float) -> None:
        """A frame captured at ``stamp`` arrived at ``t`` (s)."""
        self._arrivals.append((stamp, t))

    def on_send(self, t: float, command) -> None:
        """A command was sent at ``t`` (s)."""
        self._sends.append((t, command.v == 0.0 and command.w == 0.0))

    def _stop_time(self, start: float, end: float) -> float | None:
        """First send time in [start, end) from which all sends up to end are zero."""
        stop = None
        for t, zero in self._sends:
            if t < start - 1e-9 or t >= end - 1e-9:
                continue
            if not zero:
                stop = None
            elif stop is None:
                stop = t
        return stop

    def summary(self) -> dict:
        latencies, from_start = [], []
        for a, b in self.blackouts:
            before = [t for stamp, t in self._arrivals if stamp < a - 1e-9]
            after = [t for stamp, t in self._arrivals if stamp >= b - 1e-9]
            if not before:
                continue
            dark = max(before)
            stop = self._stop_time(dark, min(after) if after else math.inf)
            latencies.append(None if stop is None else stop - dark)
            from_start.append(None if stop is None else stop - a)

        def worst(values):
            if not values:
                return None
            return None if any(v is None for v in values) else round(max(values), 4)

        return {"approach_violations": self.approach_violations, "blackouts": len(latencies),
                "blackout_stop_latency_s": worst(latencies),
                "blackout_stop_latency_from_start_s": worst(from_start)}
