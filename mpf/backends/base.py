"""The Robot interface every backend (simulator, ROS 1, bag replay) implements."""
from __future__ import annotations

from typing import Protocol

from mpf.types import Command, Frame, Odometry


class Robot(Protocol):
    """What the pipeline sees of a robot: frames in, odometry, commands out.

    Times are the backend's clock in seconds (sim time in simulation, ROS time on the
    robot). A backend never applies a command outside its own limits.
    """

    def next_frame(self) -> Frame | None:
        """Block until the next colour frame is delivered; None when the stream ended."""

    def odometry(self) -> Odometry:
        """The latest odometry."""

    def send(self, command: Command) -> None:
        """Send a base command (the backend clamps it to its limits)."""

    def now(self) -> float:
        """Current time of the backend's clock (s)."""

    def close(self) -> None:
        """Stop the robot and release resources."""
