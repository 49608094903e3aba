"""SimRobot: the simulator as the robot: its camera, odometry and base.

Sim time advances only inside ``next_frame``: physics steps between events, the base
controller runs at its control rate, the camera captures at its frame rate (frame k at
k / fps s) and each frame is delivered ``latency`` (plus ``faults.extra_latency``)
seconds after its capture; frames captured in a ``faults.blackouts`` window are lost.
Every capture, delivered or dropped, is also recorded with its ground truth for the logs.
``next_frame`` returns deliveries (a frame with its capture) only; ``next_event`` also
reports each tick of the follow loop (``TICK``, at ``tick_rate``: the robot node's
``RobotNodeConfig.rate``), for the loop that commands between frames.
"""
from __future__ import annotations

import time
from collections import deque
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, NamedTuple

import mujoco
import numpy as np

from mpf.types import Command, Frame, Odometry, Pose2D
from sim.camera import ImageEffects, Renderer
from sim.detector import FrameTruth
from sim.faults import DriftedOdometry, blackout_windows, in_blackout
from sim.groundtruth import CameraPose, PersonView, frame_views, outline, render_regions
from sim.world import World


TICK = "tick"
"""What ``SimRobot.next_event`` returns at a tick of the follow loop."""


@dataclass(frozen=True)
class PersonState:
    """A person's world pose (m, rad), velocity (m/s) and view in one frame."""

    pose: Pose2D
    velocity: np.ndarray
    view: PersonView


@dataclass(frozen=True)
class Capture:
    """Ground truth at one frame's capture time, and the image as delivered."""

    stamp: float
    seq: int
    delivered: bool
    robot_pose: Pose2D
    robot_v: float
    robot_w: float
    odom: Odometry
    command_sent: Command
    command_applied: Command
    people: tuple[PersonState, ...]
    image: np.ndarray
    truth: FrameTruth


class Delivery(NamedTuple):
    """A frame as the follower receives it, and its capture (ground truth, for the
    simulator's oracle detector and the scores)."""

    frame: Frame
    capture: Capture


class SimRobot:
    """A World run for ``duration`` sim seconds as the robot's camera, odometry and base;
    ``on_tick`` runs after each base control step, ``tick_rate`` (Hz) paces ``TICK``."""

    def __init__(self, world: World, seed: int, duration: float,
                 on_tick: Callable[[World], None] | None = None, tick_rate: float | None = None):
        self.world = world
        cam = world.scenario.camera
        self._timestep = world.model.opt.timestep
        self._control_dt = 1.0 / world.scenario.robot.control_rate
        self._frame_dt = 1.0 / cam.fps
        faults = world.scenario.faults
        self._latency = cam.latency + faults.extra_latency
        self.blackouts = blackout_windows(faults)
        """[start, end) capture-time windows (s) without delivered frames."""
        self._odometry = DriftedOdometry(faults.odometry_yaw_drift, world.robot.odometry())
        self._loop_dt = None if tick_rate is None else 1.0 / tick_rate
        self._loop_ticks = 0
        self._duration = duration
        self._ticks = 0
        self._seq = 0
        self._pending: deque[tuple[float, Delivery]] = deque()
        self._captures: list[Capture] = []
        self._on_tick = on_tick
        self._renderer = Renderer(world.model, cam, world.scenario.arena.lighting.shadows)
        self._effects = ImageEffects(cam.effects, cam.intrinsics(), np.random.default_rng([seed, 0xCA3]))
        self.last_sent = Command.zero()
        self.seconds = {"physics": 0.0, "render": 0.0, "segmentation": 0.0, "groundtruth": 0.0, "effects": 0.0}
        """Wall time (s) spent in each part of the simulation, for profiling: physics (and
        posing the people), render (the RGB image alone), segmentation, groundtruth, effects."""

    @contextmanager
    def _timed(self, part: str):
        start = time.perf_counter()
        yield
        self.seconds[part] += time.perf_counter() - start

    def ms_per_frame(self) -> dict[str, float]:
        """Mean wall milliseconds per captured frame of each simulation part."""
        frames = max(self._seq, 1)
        return {k: round(1000.0 * v / frames, 3) for k, v in self.seconds.items()}

    def now(self) -> float:
        return self.world.time

    def odometry(self) -> Odometry:
        """The robot's wheel odometry (with ``faults.odometry_yaw_drift``) at the last tick."""
        return self._odometry.latest

    def send(self, command: Command) -> None:
        self.last_sent = command
        self.world.robot.command(command, self.now())

    def next_frame(self) -> Delivery | None:
        """Run the world until the next frame arrives; None once ``duration`` is reached."""
        while (delivery := self._due_frame()) is None:
            if not self._advance():
                return None
        return delivery

    def next_event(self) -> Delivery | str | None:
        """Run the world to the next frame arrival (returns its Delivery) or follow-loop
        tick (returns TICK); None once ``duration`` is reached. A frame arriving at a
        tick's time comes before that TICK."""
        while (delivery := self._due_frame()) is None:
            if self._loop_dt is not None and self._loop_ticks * self._loop_dt <= self.now() + 0.5 * self._timestep:
                self._loop_ticks += 1
                return TICK
            if not self._advance():
                return None
        return delivery

    def _due_frame(self) -> Delivery | None:
        """The next delivery if it has arrived by now."""
        if self._pending and self._pending[0][0] <= self.now() + 1e-9:
            return self._pending.popleft()[1]
        return None

    def drain_captures(self) -> list[Capture]:
        """Captures recorded since the last call, in time order."""
        out, self._captures = self._captures, []
        return out

    def close(self) -> None:
        self.world.robot.command(Command.zero(), self.now())
        self._renderer.close()

    def _advance(self) -> bool:
        next_control = self._ticks * self._control_dt
        next_capture = self._seq * self._frame_dt
        events = [next_control, next_capture]
        if self._loop_dt is not None and self._loop_ticks * self._loop_dt > self.now() + 0.5 * self._timestep:
            events.append(self._loop_ticks * self._loop_dt)  # (a due tick is next_event's to report)
        if self._pending:
            events.append(self._pending[0][0])
        t_next = min(events)
        if t_next > self._duration + 1e-9:
            return False
        with self._timed("physics"):
            self.world.step(int(round((t_next - self.now()) / self._timestep)))
        if next_control <= self.now() + 0.5 * self._timestep:
            with self._timed("physics"):
                self.world.update_people(visual=False)  # the capture below poses the limbs
                self.world.robot.control_step(self.now())
                self._odometry.update(self.world.robot.odometry())
            self._ticks += 1
            if self._on_tick is not None:
                self._on_tick(self.world)
        if next_capture <= self.now() + 0.5 * self._timestep:
            self._capture()
            self._seq += 1
        return True

    def _capture(self) -> None:
        world = self.world
        k = world.camera.intrinsics
        with self._timed("physics"):  # the scene at the capture: every limb posed
            world.update_people()
            mujoco.mj_kinematics(world.model, world.data)
            mujoco.mj_camlight(world.model, world.data)
        with self._timed("render"):
            rgb = self._renderer.render_rgb(world.data)
        with self._timed("groundtruth"):
            pose = world.camera_pose()
            shapes = [outline(p.convex_parts_world(), pose, k) for p in world.people]
            regions, owner = render_regions(shapes, k)
        with self._timed("segmentation"):
            geom_ids = self._renderer.segment(world.data, regions)
        with self._timed("groundtruth"):
            labels, views = frame_views(geom_ids, regions, owner, shapes, world.geom_to_person, k)
            truth = FrameTruth(labels, tuple(views), self._keypoints(pose),
                               tuple(v.full_box for v in views))
        pose, v, w = world.robot.ground_truth()
        with self._timed("effects"):
            image = self._effects.apply(rgb, self.now(), w)
            dropped = self._effects.dropped() or in_blackout(self.blackouts, self.now())
        odom = self.odometry()
        people = tuple(PersonState(p.pose(), p.velocity(), view) for p, view in zip(world.people, views))
        capture = Capture(self.now(), self._seq, not dropped, pose, v, w, odom,
                          self.last_sent, world.robot.applied_command, people, image, truth)
        if not dropped:
            frame = Frame(image, self.now(), self._seq, world.camera, odom)
            self._pending.append((self.now() + self._latency, Delivery(frame, capture)))
        self._captures.append(capture)

    def _keypoints(self, pose: CameraPose) -> np.ndarray:
        """(N, 3, 3) rows (u px, v px, depth m) of every person's neck and ankles."""
        k = self.world.camera.intrinsics
        out = np.zeros((len(self.world.people), 3, 3))
        for i, person in enumerate(self.world.people):
            opt = pose.to_optical(person.keypoints_world())
            depth = opt[:, 2]
            with np.errstate(divide="ignore", invalid="ignore"):
                out[i, :, 0] = np.where(depth > 0, k.fx * opt[:, 0] / depth + k.cx, np.nan)
                out[i, :, 1] = np.where(depth > 0, k.fy * opt[:, 1] / depth + k.cy, np.nan)
            out[i, :, 2] = depth
        return out
