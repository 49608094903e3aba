"""Kinematic walking gait: speed -> cadence and stride -> joint angles -> segment poses.

Step length follows L(v) = 0.415 H (v / 1.35 m/s)^0.6 (capped at 0.5 H): 0.415 H is
the usual step length of normal walking (Dean 1965), and both step length and cadence
v / L grow with speed (at 1.70 m and 1.35 m/s: 0.71 m, 115 steps/min). The legs are
an inverted pendulum: hip swing amplitude asin(L / (2 leg)), knee flexion during swing,
the pelvis height set so the lower foot touches the floor. Arms swing opposite the
legs. Everything is in the person frame (x forward, y left, z up, origin on the floor).
"""
from __future__ import annotations

import math

import numpy as np

from sim.humans import body as B

NORMAL_SPEED = 1.35          # m/s
NORMAL_STEP = 0.415          # step length / H at NORMAL_SPEED (Dean 1965)
STEP_EXPONENT = 0.6
MAX_STEP = 0.5               # step length / H
KNEE_GAIN = 2.2              # peak swing knee flexion / hip amplitude (about 50 deg normal)
ARM_GAIN = 0.7               # shoulder swing / hip amplitude
ELBOW_REST = 0.20            # rad
ELBOW_SWING = 0.5            # extra elbow flexion per rad of forward arm swing
ARM_ABDUCTION = 0.06         # rad, arms held slightly away from the body

MOCAP_BODIES = ("torso", "upper_arm_l", "upper_arm_r", "forearm_l", "forearm_r",
                "thigh_l", "thigh_r", "shin_l", "shin_r")
"""Mocap bodies of the articulated figure; each hangs along its local -z axis from its
joint (torso: origin at the pelvis, hip-joint height)."""
LEGS = (("l", 1.0, 0.0), ("r", -1.0, math.pi))
"""(side, sign: +1 left, -1 right, gait phase offset rad) of the two legs."""


def step_length(speed: float, height: float) -> float:
    """Step length (m) at a walking ``speed`` (m/s) for a body ``height`` (m)."""
    if speed <= 0.0:
        return 0.0
    return min(MAX_STEP, NORMAL_STEP * (speed / NORMAL_SPEED) ** STEP_EXPONENT) * height


def cadence(speed: float, height: float) -> float:
    """Steps per second at ``speed`` (m/s)."""
    length = step_length(speed, height)
    return speed / length if length > 0.0 else 0.0


class Gait:
    """Gait phase integrator; the phase (rad) advances by pi per step."""

    def __init__(self, dims: B.BodyDims, phase: float = 0.0):
        self.dims = dims
        self.phase = phase
        self.speed = 0.0

    def advance(self, speed: float, dt: float) -> None:
        """Move on by ``dt`` (s) while walking at ``speed`` (m/s, >= 0)."""
        self.speed = speed
        self.phase = (self.phase + math.pi * cadence(speed, self.dims.height) * dt) % (2 * math.pi)

    def _amplitude(self) -> float:
        """Hip swing amplitude (rad) at the current speed."""
        d = self.dims
        return math.asin(min(0.9, step_length(self.speed, d.height) / (2.0 * d.leg_length)))

    def _leg(self, sign: float, offset: float, amp: float):
        """One leg (``sign`` +1 left, -1 right; phase ``offset`` rad) in the frame of the
        hip-joint centre: hip and knee positions (3,) m, thigh and shin rotations (3, 3),
        foot height (m)."""
        d = self.dims
        phi = self.phase + offset
        hip = amp * math.sin(phi)
        knee = KNEE_GAIN * amp * max(0.0, math.cos(phi - math.pi / 12)) ** 2
        hip_pos = np.array([0.0, sign * d.hip_y, 0.0])
        thigh_r = _pitch(hip)
        knee_pos = hip_pos + thigh_r @ np.array([0.0, 0.0, -d.h(B.THIGH)])
        shin_r = _pitch(hip - knee)
        foot = (knee_pos + shin_r @ np.array([0.0, 0.0, -d.h(B.SHANK)]))[2]
        return hip_pos, thigh_r, knee_pos, shin_r, foot

    def pelvis(self, feet: list[float] | None = None) -> np.ndarray:
        """(3,) person-frame position (m) of the torso body (the pelvis), set so the lower
        foot touches the floor; ``feet``: the two foot heights if already known."""
        if feet is None:
            amp = self._amplitude()
            feet = [self._leg(sign, offset, amp)[4] for _, sign, offset in LEGS]
        return np.array([0.0, 0.0, self.dims.h(B.ANKLE_Z) - min(feet)])

    def segment_poses(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Pose of every mocap body in the person frame: name -> ((3,) position m,
        (3, 3) rotation)."""
        d = self.dims
        amp = self._amplitude()
        poses: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        feet = []
        for side, sign, offset in LEGS:
            hip_pos, thigh_r, knee_pos, shin_r, foot = self._leg(sign, offset, amp)
            feet.append(foot)
            poses["thigh_" + side] = (hip_pos, thigh_r)
            poses["shin_" + side] = (knee_pos, shin_r)
            phi = self.phase + offset
            arm = -ARM_GAIN * amp * math.sin(phi)
            shoulder_pos = np.array([0.0, sign * d.shoulder_y, d.h(B.SHOULDER_Z - B.HIP_Z)])
            upper_r = _roll(sign * ARM_ABDUCTION) @ _pitch(arm)
            elbow_pos = shoulder_pos + upper_r @ np.array([0.0, 0.0, -d.h(B.UPPER_ARM)])
            poses["upper_arm_" + side] = (shoulder_pos, upper_r)
            poses["forearm_" + side] = (elbow_pos, upper_r @ _pitch(
                ELBOW_REST + ELBOW_SWING * max(0.0, arm)))
        pelvis = self.pelvis(feet)
        poses["torso"] = (np.zeros(3), np.eye(3))
        return {name: (pelvis + pos, rot) for name, (pos, rot) in poses.items()}


def _pitch(angle: float) -> np.ndarray:
    """Rotation swinging a segment that hangs along -z forward (toward +x) by ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _roll(angle: float) -> np.ndarray:
    """Rotation about +x: a segment hanging along -z moves toward +y for angle > 0."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
