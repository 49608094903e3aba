"""A discrete PID loop with integral clamping and derivative on the measurement."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class PidGains:
    """Gains of one loop; output units are those of the command it drives."""

    kp: float = field(default=0.0, metadata=dict(doc="proportional gain", range=(0.0, None)))
    ki: float = field(default=0.0, metadata=dict(doc="integral gain", range=(0.0, None)))
    kd: float = field(default=0.0, metadata=dict(doc="derivative gain", range=(0.0, None)))
    i_clamp: float = field(default=0.0, metadata=dict(
        doc="bound on |ki * integral| (output units)", range=(0.0, None)))


class Pid:
    """PID on an error signal sampled at irregular times.

    The derivative acts on the error's change between calls; the integral term is
    clamped to ``i_clamp`` so it cannot wind up while the output saturates.
    """

    def __init__(self, gains: PidGains):
        self.gains = gains
        self.reset()

    def reset(self) -> None:
        self._integral_term = 0.0
        self._last_error: float | None = None

    def step(self, error: float, dt: float) -> float:
        """Output for ``error`` after ``dt`` seconds (dt <= 0 skips I and D)."""
        g = self.gains
        derivative = 0.0
        if dt > 0.0:
            self._integral_term += g.ki * error * dt
            bound = g.i_clamp
            self._integral_term = min(max(self._integral_term, -bound), bound)
            if self._last_error is not None:
                derivative = (error - self._last_error) / dt
        self._last_error = error
        return g.kp * error + self._integral_term + g.kd * derivative
