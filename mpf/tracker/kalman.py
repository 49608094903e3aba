"""Constant-velocity Kalman steps on a planar state ``[x, y, vx, vy]`` (m, m/s).

Stateless: ``(mean, cov) -> (mean, cov)``, with filterpy doing the algebra. Frames can
arrive at any interval, so F and Q are built from the step ``dt`` (s).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from filterpy.common import Q_continuous_white_noise
from filterpy.kalman import predict as kf_predict
from filterpy.kalman import update as kf_update

POSITION_H = np.hstack([np.eye(2), np.zeros((2, 2))])
"""(2, 4) observation matrix: the processed measurement is the position."""


@dataclass(frozen=True)
class MotionConfig:
    """Process noise of the constant-velocity model."""

    process_noise: Literal["white_acceleration", "per_step"] = field(
        default="white_acceleration", metadata=dict(
            doc="white_acceleration: continuous white-noise acceleration integrated over dt "
                "(dropped frames grow the uncertainty correctly); per_step: per_step_var added "
                "once per frame whatever dt is (reference code)"))
    accel_density: float = field(default=0.5, metadata=dict(
        doc="spectral density of the white acceleration, per axis", unit="m^2/s^3",
        range=(0.0, None)))
    per_step_var: tuple[float, float, float, float] = field(
        default=(0.03, 0.03, 0.05, 0.05), metadata=dict(
            doc="[x, y, vx, vy] variances added per frame for per_step (reference code)",
            unit="m^2, m^2/s^2", range=(0.0, None)))


def cv_transition(dt: float) -> np.ndarray:
    """(4, 4) constant-velocity transition over ``dt`` (s) for ``[x, y, vx, vy]``."""
    f = np.eye(4)
    f[0, 2] = f[1, 3] = dt
    return f


def cv_process_noise(dt: float, cfg: MotionConfig) -> np.ndarray:
    """(4, 4) process noise over ``dt`` (s) for ``[x, y, vx, vy]``."""
    if cfg.process_noise == "per_step":
        return np.diag(cfg.per_step_var).astype(float)
    return Q_continuous_white_noise(dim=2, dt=dt, spectral_density=cfg.accel_density,
                                    block_size=2, order_by_dim=False)


def predict(mean: np.ndarray, cov: np.ndarray, dt: float,
            cfg: MotionConfig) -> tuple[np.ndarray, np.ndarray]:
    """Propagate (4,) mean and (4, 4) cov by ``dt`` (s)."""
    return kf_predict(mean, cov, F=cv_transition(dt), Q=cv_process_noise(dt, cfg))


def innovation(mean: np.ndarray, cov: np.ndarray, z: np.ndarray,
               r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Residual (2,) of position measurement ``z`` and its (2, 2) covariance S."""
    return z - POSITION_H @ mean, POSITION_H @ cov @ POSITION_H.T + r


def update(mean: np.ndarray, cov: np.ndarray, z: np.ndarray,
           r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Correct (4,) mean and (4, 4) cov with a (2,) position ``z`` of covariance (2, 2) ``r``."""
    return kf_update(mean, cov, z, r, H=POSITION_H)
