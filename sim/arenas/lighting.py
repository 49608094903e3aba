"""The light-intensity schedule of an arena: resolved LightChange list -> level at a time."""
from __future__ import annotations

from sim.arenas.config import LightChange


def light_scale_at(changes: tuple[LightChange, ...], t: float) -> float:
    """Light level at episode time ``t`` (s), relative to the arena's base lighting (1.0
    before the first change).

    Changes apply in order of ``at`` (stable for ties); each one ramps linearly from the
    level at its start to its ``scale`` over its ``ramp``; a change starting while an
    earlier ramp is still under way starts from the level reached so far. ``changes``
    must be resolved (plain numbers).
    """
    level, active = 1.0, None
    for change in sorted(changes, key=lambda c: float(c.at)):
        if float(change.at) > t:
            break
        if active is not None:
            level = _ramped(level, active, float(change.at))
        active = change
    return level if active is None else _ramped(level, active, t)


def _ramped(start: float, change: LightChange, t: float) -> float:
    """Level at ``t`` of a ramp from ``start`` (at ``change.at``) to ``change.scale``."""
    ramp = float(change.ramp)
    share = 1.0 if ramp <= 0.0 else min(max((t - float(change.at)) / ramp, 0.0), 1.0)
    return start + (float(change.scale) - start) * share
