"""Render-free stepping of a world for the env's ``state`` mode.

The same timeline as SimRobot (physics between events, the base controller and the
people at the control rate) but the camera events only mark step boundaries at the
frame times k / fps: nothing is rendered, nothing is delayed. The world is a MuJoCo
World or a KinematicWorld (both: step(n), update_people, robot, time). Events are
scheduled on the physics step grid (event time / timestep, rounded).
"""
from __future__ import annotations

from typing import Callable

from mpf.types import Command
from sim.kinematic import KinematicWorld
from sim.world import World


class FrameClock:
    """Advances ``world`` frame time by frame time for ``duration`` sim seconds."""

    def __init__(self, world: World | KinematicWorld, duration: float, on_tick: Callable[[World], None]):
        self.world = world
        self._timestep = world.scenario.physics.timestep
        self._control_dt = 1.0 / world.scenario.robot.control_rate
        self._frame_dt = 1.0 / world.scenario.camera.fps
        self._end = duration + 1e-9
        self._on_tick = on_tick
        self._ticks = 0
        self._frames = 0
        self._control = self._frame = (0.0, 0)  # (time s, physics step) of the next tick / frame
        self._step = 0  # physics steps taken
        self.seq = -1
        """Index of the frame time reached last (frame k is at k / fps s)."""

    def now(self) -> float:
        return self.world.time

    def send(self, command: Command) -> None:
        self.world.robot.command(command, self.world.time)

    def next_frame(self) -> bool:
        """Run to the next frame time (control ticks due on the way run first, as in
        SimRobot); False, without moving, once that time is past ``duration``."""
        world, timestep = self.world, self._timestep
        control_step = world.robot.control_step
        while True:
            (t_control, control_at), (t_frame, frame_at) = self._control, self._frame
            if min(t_control, t_frame) > self._end:
                return False
            target = control_at if control_at < frame_at else frame_at
            if target > self._step:
                world.step(target - self._step)
                self._step = target
            if control_at <= target:
                world.update_people(visual=False)  # nothing is rendered: the physics' bodies only
                control_step(world.time)
                self._ticks += 1
                t = self._ticks * self._control_dt
                self._control = (t, round(t / timestep))
                self._on_tick(world)
            if frame_at <= target:
                self.seq = self._frames
                self._frames += 1
                t = self._frames * self._frame_dt
                self._frame = (t, round(t / timestep))
                return True
