"""Choice of the person to follow when the Re-ID stage starts."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from mpf.reid.candidate import Candidate


@dataclass(frozen=True)
class InitialTargetConfig:
    """Which confirmed track becomes the initial target: the closest one that passes.

    Paper: the closest track. Koide (``initial_state.cpp``): the closest with
    x <= imprinting_max_dist (4.0 m) and |y| <= x in base_link. The MPF reference code:
    the closest, skipping tracks with |y| > 0.2 m when several are seen.
    """

    max_forward: float | None = field(default=None, metadata=dict(
        doc="farthest acceptable x in base_link (null = no limit)", unit="m", range=(0.0, None)))
    front_cone: bool = field(default=False, metadata=dict(
        doc="require |y| <= x in base_link (within 45 deg of straight ahead)"))
    max_lateral_if_several: float | None = field(default=None, metadata=dict(
        doc="when more than one track is present, skip those with |y| above this (null = off)",
        unit="m", range=(0.0, None)))


def pick_initial_target(candidates: Sequence[Candidate], cfg: InitialTargetConfig) -> Candidate | None:
    """The closest acceptable candidate, or None when none qualifies."""
    several = len(candidates) > 1

    def acceptable(c: Candidate) -> bool:
        x, y = float(c.position[0]), float(c.position[1])
        return ((cfg.max_forward is None or x <= cfg.max_forward)
                and (not cfg.front_cone or abs(y) <= x)
                and not (several and cfg.max_lateral_if_several is not None
                         and abs(y) > cfg.max_lateral_if_several))

    eligible = [c for c in candidates if acceptable(c)]
    return min(eligible, key=lambda c: c.distance) if eligible else None
