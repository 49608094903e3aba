"""Anthropometric body dimensions from body height and shoulder width.

Segment lengths and joint heights are fractions of body height H after Drillis and
Contini (1966) as tabulated by Winter, *Biomechanics and Motor Control of Human
Movement* (Fig. 4.1). Limb girths and torso/head breadths are rounded typical adult
values expressed as fractions of H; torso and hip breadths scale with the shoulder
width instead. See sim/assets/humans/README.md.
"""
from __future__ import annotations

from dataclasses import dataclass

# Heights above the floor (fractions of H; Winter Fig. 4.1).
SHOULDER_Z = 0.818
CHIN_Z = 0.870
HIP_Z = 0.530        # hip joint (greater trochanter)
ANKLE_Z = 0.039
# Segment lengths (fractions of H; Winter Fig. 4.1).
UPPER_ARM = 0.186
FOREARM = 0.146
HAND = 0.108
THIGH = 0.245
SHANK = 0.246
FOOT_LENGTH = 0.152
FOOT_WIDTH = 0.055
# Girths and breadths (fractions of H; rounded typical adult values).
HEAD_BREADTH = 0.091
HEAD_DEPTH = 0.115
NECK_RADIUS = 0.032
CHEST_DEPTH = 0.135
UPPER_ARM_RADIUS = 0.026
FOREARM_RADIUS = 0.022
WRIST_RADIUS = 0.016
THIGH_RADIUS = 0.050
KNEE_RADIUS = 0.032
CALF_RADIUS = 0.034
ANKLE_RADIUS = 0.020
HIP_TO_SHOULDER_WIDTH = 0.191 / 0.259   # hip breadth / biacromial breadth (Winter)
WAIST_Z = 0.600      # trouser waistband (about navel height)


@dataclass(frozen=True)
class BodyDims:
    """Absolute body dimensions (m) of one figure; z is height above the floor."""

    height: float
    shoulder_width: float

    def __post_init__(self):
        if not (1.0 <= self.height <= 2.5 and 0.2 <= self.shoulder_width <= 0.8):
            raise ValueError(f"implausible body: height {self.height} m, "
                             f"shoulder width {self.shoulder_width} m")

    def h(self, fraction: float) -> float:
        """``fraction`` of the body height (m)."""
        return fraction * self.height

    @property
    def shoulder_y(self) -> float:
        """Lateral offset of each shoulder joint (m): the arm's outer side is at
        half the shoulder width."""
        return 0.5 * self.shoulder_width - self.h(UPPER_ARM_RADIUS)

    @property
    def hip_y(self) -> float:
        """Lateral offset of each hip joint (m)."""
        return 0.5 * HIP_TO_SHOULDER_WIDTH * self.shoulder_width - self.h(THIGH_RADIUS)

    @property
    def leg_length(self) -> float:
        """Hip joint to ankle (m)."""
        return self.h(THIGH + SHANK)
