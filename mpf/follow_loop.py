"""The follow loop: one object between a robot's inputs and its base, on the robot and
in every simulated run.

In: frames with the detections found in them (``on_frame``), odometry (``on_odometry``),
e-stop and pause, each with its arrival time ``now`` (s, the caller's clock: ROS time
on the robot, sim time in the simulator). Out: ``tick(now)``, called at a fixed rate
(``mpf.backends.ros.config.RobotNodeConfig.rate``, on the robot and in the simulator
alike) and right after each frame, returns the command to send; every command has
passed the one ``mpf.safety.SafetyGuard`` built from the robot's limits.

A tick RE-PREDICTS rather than holding the last frame's command: the follower's latest
target estimate is predicted to ``now`` and seen from the latest odometry
(``Follower.command``, e.g. ``mpf.pipeline.Pipeline.command``), then gated. A 15 Hz
camera with a held command would drive on an error up to 67 ms (plus the camera's
latency) stale; the re-predicted command is also the one the simulated results were
measured with.

Thread-safe: the robot node calls the intake from rospy threads and ``on_frame`` from
a worker while its timer ticks. A tick that finds the follower busy with a frame
re-gates the last command instead of waiting (the robot keeps its rate); in the
simulator the calls come one at a time, so every tick re-predicts.
"""
from __future__ import annotations

import threading
from typing import Protocol

from mpf.pipeline import PipelineOutput
from mpf.safety import SafetyConfig, SafetyGuard
from mpf.types import Command, Detection, Frame, Odometry


class Follower(Protocol):
    """What the loop drives: the pipeline, or a simulator's stand-in for it."""

    def step(self, frame: Frame, detections: list[Detection], now: float, odom: Odometry,
             hold: bool = False, detect_ms: float | None = None) -> PipelineOutput | None:
        """Take one frame and its detections at ``now`` (s)."""

    def command(self, now: float, odom: Odometry, hold: bool = False) -> Command:
        """The command at ``now`` (s) from the latest estimates, seen from ``odom``."""


class FollowLoop:
    """Inputs, the follower and the safety gate; see the module docstring."""

    def __init__(self, follower: Follower, safety: SafetyConfig):
        self.follower = follower
        self.guard = SafetyGuard(safety)
        self.e_stopped = False
        self.paused = False
        self.shutting_down = False
        self.last_output: PipelineOutput | None = None
        self.odometry: Odometry | None = None
        """The latest odometry received."""
        self._command = Command.zero()
        self._lock = threading.Lock()
        self._follower_lock = threading.Lock()

    def on_odometry(self, odom: Odometry, now: float) -> None:
        with self._lock:
            self.odometry = odom
            self.guard.odom_arrived(now)

    def on_e_stop(self, active: bool) -> None:
        with self._lock:
            self.e_stopped = bool(active)

    def on_pause(self, active: bool) -> None:
        with self._lock:
            self.paused = bool(active)

    def shutdown(self) -> None:
        """From now on every tick is a zero command."""
        with self._lock:
            self.shutting_down = True

    def _stop(self) -> str | None:
        return ("shutdown" if self.shutting_down else "e_stop" if self.e_stopped
                else "paused" if self.paused else None)

    def on_frame(self, frame: Frame, detections: list[Detection], now: float,
                 detect_ms: float | None = None) -> PipelineOutput | None:
        """Run the follower on ``frame`` and its ``detections`` at ``now`` (s), with the
        latest odometry. Paused or e-stopped, perception runs and the command is zero.
        A frame the follower refuses (``skipped``) does not feed the image watchdog."""
        with self._lock:
            odom, hold = self.odometry, self._stop() is not None
        if odom is None:
            return None
        with self._follower_lock:
            out = self.follower.step(frame, detections, now, odom, hold, detect_ms)
        with self._lock:
            if out is None or out.skipped is None:
                self.guard.image_arrived(now)
            if out is not None:
                self.last_output = out
                self._command = out.command
        return out

    def tick(self, now: float) -> tuple[Command, str | None]:
        """The gated command to send at ``now`` (s) and why it is zero (None if it is not)."""
        with self._lock:
            odom, stop = self.odometry, self._stop()
        if odom is not None and self._follower_lock.acquire(blocking=False):
            try:
                command = self.follower.command(now, odom, stop is not None)
            finally:
                self._follower_lock.release()
            with self._lock:
                self._command = command
        with self._lock:
            return self.guard.gate(now, self._command, stop)
