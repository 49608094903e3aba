"""Ridge regression with an unpenalised intercept, solved in closed form."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class RidgeConfig:
    """L2-regularised least squares refitted from scratch on every update."""

    alpha: float = field(default=1.0, metadata=dict(
        doc="L2 regularisation weight on the coefficients (not the intercept); > 0",
        range=(0.0, None)))

    def __post_init__(self):
        if not self.alpha > 0.0:
            raise ValueError(f"alpha must be > 0 (the dual system is singular otherwise), got {self.alpha}")


class RidgeRegressor:
    """Minimises ||y - X w - b||^2 + alpha ||w||^2 over (w, b).

    Centring X and y removes b; w then solves the primal system
    (Xc^T Xc + alpha I) w = Xc^T yc (d x d) when n >= d, or the dual one
    w = Xc^T (Xc Xc^T + alpha I)^-1 yc (n x n) when n < d: both give the same w.
    """

    def __init__(self, cfg: RidgeConfig):
        self._alpha = cfg.alpha
        self._coef: np.ndarray | None = None
        self._intercept = 0.0

    @property
    def fitted(self) -> bool:
        return self._coef is not None

    def fit(self, x: np.ndarray, y: np.ndarray) -> None:
        """Fit on (n, d) inputs x and (n,) targets y (n >= 1)."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        if x.ndim != 2 or y.shape != (x.shape[0],) or x.shape[0] == 0:
            raise ValueError(f"need (n, d) inputs and (n,) targets with n >= 1, got {x.shape} and {y.shape}")
        x_mean, y_mean = x.mean(axis=0), y.mean()
        xc, yc = x - x_mean, y - y_mean
        n, d = xc.shape
        if n >= d:
            coef = np.linalg.solve(xc.T @ xc + self._alpha * np.eye(d), xc.T @ yc)
        else:
            coef = xc.T @ np.linalg.solve(xc @ xc.T + self._alpha * np.eye(n), yc)
        self._coef = coef
        self._intercept = float(y_mean - x_mean @ coef)

    def predict(self, x: np.ndarray) -> np.ndarray:
        """(K,) regression outputs for (K, d) inputs."""
        if self._coef is None:
            raise RuntimeError("ridge regressor used before it was fitted")
        return np.asarray(x, dtype=np.float64) @ self._coef + self._intercept
