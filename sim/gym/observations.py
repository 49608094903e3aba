"""Observation spaces and observations of the person-following env, one per ``obs_mode``.

Every mode is a ``spaces.Dict``; vectors are float32, base_link is REP-103 (x forward,
y left) and odometry is the wheel odometry in the odom frame (the start pose):

- ``image``:    image (H, W, 3) uint8 RGB frame as delivered; odometry (5,) [x, y, yaw, v, w]
- ``pipeline``: target (4,) [x, y, vx, vy] (m, m/s) in base_link, the pipeline's target
                predicted to the step time (zeros without a target); has_target 0/1;
                reid_state index into REID_STATES; score (1,) the Re-ID classifier's raw
                score of the target (0 when none); odometry (5,)
- ``state``:    target (4,) [x, y, vx, vy] ground truth in base_link with StateNoise;
                has_target 0/1 (0 on a dropout, or out of view when the noise model hides
                it; the target vector is then zeros); odometry (5,)
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from gymnasium import spaces

from mpf.controller.steering import target_in_base
from mpf.pipeline import PipelineOutput
from mpf.reid.state_machine import ReidState
from mpf.types import Odometry

OBS_MODES = ("image", "pipeline", "state")
ODOMETRY_FIELDS = ("x", "y", "yaw", "v", "w")
TARGET_FIELDS = ("x", "y", "vx", "vy")
REID_STATES = tuple(ReidState)
"""Order of the ``reid_state`` index."""


@dataclass(frozen=True)
class StateNoise:
    """Perception noise of the ``state`` observation (all off by default)."""

    position_std: float = field(default=0.0, metadata=dict(
        doc="Gaussian noise on each target position coordinate", unit="m", range=(0.0, 10.0)))
    velocity_std: float = field(default=0.0, metadata=dict(
        doc="Gaussian noise on each target velocity coordinate", unit="m/s", range=(0.0, 10.0)))
    dropout: float = field(default=0.0, metadata=dict(
        doc="probability that a step has no target observation", range=(0.0, 1.0)))
    hide_out_of_view: bool = field(default=False, metadata=dict(
        doc="no target observation while the target is outside the camera's view"))


def _vector(n: int) -> spaces.Box:
    return spaces.Box(-np.inf, np.inf, (n,), np.float32)


def _odometry_space() -> spaces.Box:
    bound = np.array([np.inf, np.inf, np.pi, np.inf, np.inf], np.float32)
    return spaces.Box(-bound, bound, dtype=np.float32)


def observation_space(mode: str, resolution: tuple[int, int]) -> spaces.Dict:
    """The Dict space of ``mode``; ``resolution`` is the camera's (width, height) px."""
    if mode == "image":
        width, height = resolution
        return spaces.Dict({"image": spaces.Box(0, 255, (height, width, 3), np.uint8),
                            "odometry": _odometry_space()})
    parts = {"target": _vector(len(TARGET_FIELDS)), "has_target": spaces.Discrete(2)}
    if mode == "pipeline":
        parts.update(reid_state=spaces.Discrete(len(REID_STATES)), score=_vector(1))
    return spaces.Dict({**parts, "odometry": _odometry_space()})


def odometry_vector(odom: Odometry) -> np.ndarray:
    """(5,) float32 [x m, y m, yaw rad, v m/s, w rad/s]."""
    p = odom.pose
    return np.array([p.x, p.y, p.yaw, odom.v, odom.w], np.float32)


def image_observation(image: np.ndarray, odom: Odometry) -> dict:
    return {"image": image.copy(), "odometry": odometry_vector(odom)}


def state_observation(position, velocity, visible: bool, noise: StateNoise,
                      rng: np.random.Generator, odom: Odometry) -> dict:
    """Ground truth (position (2,) m and velocity (2,) m/s in base_link, arrays or float
    pairs) through ``noise`` (one dropout draw per step, then the Gaussians)."""
    seen = not (noise.hide_out_of_view and not visible)
    if noise.dropout > 0.0:
        seen &= bool(rng.random() >= noise.dropout)
    if not seen:
        target = np.zeros(4, np.float32)
    elif noise.position_std > 0 or noise.velocity_std > 0:
        target = np.empty(4, np.float32)
        target[:2] = position + rng.normal(0.0, noise.position_std, 2) if noise.position_std > 0 else position
        target[2:] = velocity + rng.normal(0.0, noise.velocity_std, 2) if noise.velocity_std > 0 else velocity
    else:
        target = np.array([position[0], position[1], velocity[0], velocity[1]], np.float32)
    return {"target": target, "has_target": int(seen), "odometry": odometry_vector(odom)}


def pipeline_observation(out: PipelineOutput, state: ReidState, now: float, odom: Odometry) -> dict:
    """The pipeline's latest output seen from the odometry at ``now`` (s)."""
    estimate = target_in_base(out.target, now, odom)
    target = np.zeros(4, np.float32)
    score = 0.0
    if estimate is not None:
        target[:2], target[2:] = estimate.position, estimate.velocity
        score = out.target.score if out.target.score is not None else 0.0
    return {"target": target, "has_target": int(estimate is not None),
            "reid_state": REID_STATES.index(state), "score": np.array([score], np.float32),
            "odometry": odometry_vector(odom)}
