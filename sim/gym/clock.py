"""Render-free stepping of a World for the env's ``state`` mode.

The same timeline as SimRobot (physics between events, the base controller and the
people at the control rate) but the camera events only mark step boundaries at the
frame times k / fps: nothing is rendered, nothing is delayed.
"""
from __future__ import annotations

from typing import Callable

from mpf.types import Command
from sim.world import World


class FrameClock:
    """Advances ``world`` frame time by frame time for ``duration`` sim seconds."""

    def __init__(self, world: World, duration: float, on_tick: Callable[[World], None]):
        self.world = world
        self._timestep = world.model.opt.timestep
        self._control_dt = 1.0 / world.scenario.robot.control_rate
        self._frame_dt = 1.0 / world.scenario.camera.fps
        self._duration = duration
        self._on_tick = on_tick
        self._ticks = 0
        self._frames = 0
        self.seq = -1
        """Index of the frame time reached last (frame k is at k / fps s)."""

    def now(self) -> float:
        return self.world.time

    def send(self, command: Command) -> None:
        self.world.robot.command(command, self.now())

    def next_frame(self) -> bool:
        """Run to the next frame time (control ticks due on the way run first, as in
        SimRobot); False, without moving, once that time is past ``duration``."""
        while True:
            next_control = self._ticks * self._control_dt
            next_frame = self._frames * self._frame_dt
            t_next = min(next_control, next_frame)
            if t_next > self._duration + 1e-9:
                return False
            self.world.step(int(round((t_next - self.now()) / self._timestep)))
            if next_control <= self.now() + 0.5 * self._timestep:
                self.world.update_people()
                self.world.robot.control_step(self.now())
                self._ticks += 1
                self._on_tick(self.world)
            if next_frame <= self.now() + 0.5 * self._timestep:
                self.seq = self._frames
                self._frames += 1
                return True
