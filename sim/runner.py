"""One simulated episode at sim time: the world, the follow loop, and observers.

``Episode`` steps the world (``sim.backend.SimRobot``) and, when given one, the follow
loop the robot node runs (``mpf.follow_loop.FollowLoop``); everything that looks at the
episode is an ``Observer`` passed to ``Episode.run`` (as dm_control's environment leaves
logging to whoever drives it): run's logs, metrics and video, record's bag, sim-ros's
publishing and scoring. ``closed_loop`` is the stepping itself, also driven one frame at
a time by the gym env.
"""
from __future__ import annotations

import dataclasses
import time
from typing import Callable, Iterator, Sequence

from mpf.follow_loop import FollowLoop
from mpf.pipeline import PipelineOutput
from mpf.types import Command, Detection
from sim.backend import TICK, Capture, Delivery, SimRobot
from sim.world import World


class Observer:
    """Sees one episode; every hook is a no-op unless overridden. Hooks of several
    observers run in the order they were given to ``Episode.run``."""

    def on_step(self, world: World, command: Command) -> None:
        """After each base control step (the scenario's control rate, 50 Hz), with the
        command last sent to the base."""

    def on_capture(self, capture: Capture) -> None:
        """Each camera capture, delivered or dropped, in time order (all captures up to
        a frame's arrival come before its ``on_frame``)."""

    def on_send(self, t: float, command: Command) -> None:
        """Each command the follow loop sends at ``t`` (s): at its ticks and arrivals."""

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        """Each frame's arrival at the follower: the command the base was last sent and
        the pipeline's output (its ``command`` the one sent; None for the oracle and
        without a follow loop)."""

    def on_end(self) -> None:
        """The episode reached its end or was stopped (not called after an error)."""

    def close(self) -> None:
        """Last, always (after an error too)."""


def no_detections(capture: Capture) -> list[Detection]:
    """The detector of a follower that reads ground truth (the oracle): none."""
    return []


def never() -> bool:
    return False


def closed_loop(robot: SimRobot, loop: FollowLoop | None, detect: Callable[[Capture], list[Detection]],
                start_after: float, on_send: Callable[[float, Command], None] | None = None
                ) -> Iterator[tuple[list[Capture], Delivery | None, Command | None, PipelineOutput | None]]:
    """Drive the follow loop ``loop`` on ``robot`` to the end, as the robot node does.

    At every event the loop receives the latest wheel odometry; at each frame arrival
    it takes the frame with ``detect(capture)``'s detections, and at each arrival and
    each of the robot's ``TICK`` (the node's rate) ``loop.tick`` gives the command the
    robot is sent (``on_send(t, command)`` sees it). The loop is paused before
    ``start_after`` (s). Yields, per delivered frame, the captures recorded since the
    previous one, the delivery, the command sent and what the follower produced; last,
    the remaining captures and None for the rest. Without a loop (``None``: commands
    reach the robot elsewhere) it only steps the world and yields frames, command None.
    """
    if loop is not None:
        loop.on_pause(start_after > 0.0)
    captures: list[Capture] = []
    while True:
        event = robot.next_event()
        captures += robot.drain_captures()
        if event is None:
            yield captures, None, None, None
            return
        command = produced = None
        if loop is not None:
            now = robot.now()
            if loop.paused and now >= start_after:
                loop.on_pause(False)
            loop.on_odometry(robot.odometry(), now)
            if event is not TICK:
                start = time.perf_counter()
                detections = detect(event.capture)
                produced = loop.on_frame(event.frame, detections, now, 1000.0 * (time.perf_counter() - start))
            command, _ = loop.tick(now)
            robot.send(command)
            if on_send is not None:
                on_send(now, command)
        if event is not TICK:
            yield captures, event, command, produced
            captures = []


class Episode:
    """A world run for ``duration`` sim seconds (``seed``: the camera's random effects),
    driven by ``loop`` (ticked at ``tick_rate`` Hz, the robot node's rate; paused before
    ``start_after`` s; its frames' detections from ``detect``) or, with ``loop`` None, by
    whoever sends ``robot`` commands (an observer: sim-ros's bridge)."""

    def __init__(self, world: World, seed: int, duration: float, tick_rate: float | None = None,
                 loop: FollowLoop | None = None, detect: Callable[[Capture], list[Detection]] = no_detections,
                 start_after: float = 0.0):
        self.loop, self.detect, self.start_after = loop, detect, start_after
        self._observers: tuple[Observer, ...] = ()
        self.robot = SimRobot(world, seed, duration, self._on_step, tick_rate)

    def _on_step(self, world: World) -> None:
        for observer in self._observers:
            observer.on_step(world, self.robot.last_sent)

    def _on_send(self, t: float, command: Command) -> None:
        for observer in self._observers:
            observer.on_send(t, command)

    def run(self, observers: Sequence[Observer], stop: Callable[[], bool] = never) -> None:
        """Run to the end (or until ``stop()`` is true after a frame), calling
        ``observers``; the robot is stopped and every observer closed even on error."""
        self._observers = observers = tuple(observers)
        try:
            for captures, delivery, command, output in closed_loop(self.robot, self.loop, self.detect,
                                                                   self.start_after, self._on_send):
                for capture in captures:
                    for observer in observers:
                        observer.on_capture(capture)
                if delivery is None:
                    break
                if output is not None:
                    output = dataclasses.replace(output, command=command)  # what was sent
                for observer in observers:
                    observer.on_frame(delivery, self.robot.last_sent, output)
                if stop():
                    break
            for observer in observers:
                observer.on_end()
        finally:
            self.robot.close()
            for observer in observers:
                observer.close()
