"""Track-to-measurement association: gating and assignment on a cost matrix.

The cost is the squared Euclidean distance between a track's expected observation and
a processed measurement (paper eq. 5), averaged per 2-D point when a measurement holds
several (the height tracker's neck and ankle pixels). The gate is either a chi-square
test on the Mahalanobis distance of the innovation (degrees of freedom = measurement
size) or a bound on the root of the cost (m for the width tracker, px for the height
tracker).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Literal

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.stats import chi2


@dataclass(frozen=True)
class AssociationConfig:
    """How measurements are assigned to tracks."""

    method: Literal["gnn", "greedy"] = field(default="gnn", metadata=dict(
        doc="gnn: globally optimal assignment (paper); greedy: repeatedly take the "
            "cheapest remaining pair (reference code)"))
    gate: Literal["chi2", "distance"] = field(default="chi2", metadata=dict(
        doc="chi2: Mahalanobis distance of the innovation within the gate_probability "
            "quantile; distance: root of the cost <= gate_distance"))
    gate_probability: float = field(default=0.999, metadata=dict(
        doc="chi-square gate probability", range=(0.5, 0.999999)))
    gate_distance: float = field(default=1.0, metadata=dict(
        doc="metric gate: m (width tracker) or px (height tracker)", unit="m or px",
        range=(0.0, None)))
    gate_floor: float | None = field(default=None, metadata=dict(
        doc="the chi2 gate also admits pairs whose root cost is within this (a track "
            "that stood still has a tight gate a walking-off person can outrun); null = off",
        unit="m or px", range=(0.0, None)))
    continuation_iou: float | None = field(default=None, metadata=dict(
        doc="a track matched in the previous frame that no measurement passes the gate of "
            "this frame takes a left-over detection whose box overlaps its last box by at "
            "least this IoU (a box that widened or narrowed as she turned reads a range "
            "outside the gate); null = off", range=(0.0, 1.0)))


@dataclass(frozen=True)
class Innovation:
    """Residual (k,) of a measurement against a track's expected observation, with its
    (k, k) covariance S; k is even (2-D points stacked)."""

    residual: np.ndarray
    cov: np.ndarray

    def cost(self) -> float:
        """Squared distance per 2-D point (paper eq. 5 for a single point)."""
        return float(self.residual @ self.residual) / (len(self.residual) / 2)

    def mahalanobis2(self) -> float:
        """Squared Mahalanobis distance r^T S^-1 r."""
        return float(self.residual @ np.linalg.solve(self.cov, self.residual))


def admits(innovation: Innovation, cfg: AssociationConfig) -> bool:
    """Whether the pair passes the gate (a non-finite innovation never does)."""
    if not (np.all(np.isfinite(innovation.residual)) and np.all(np.isfinite(innovation.cov))):
        return False
    if cfg.gate == "distance":
        return innovation.cost() <= cfg.gate_distance ** 2
    if cfg.gate_floor is not None and innovation.cost() <= cfg.gate_floor ** 2:
        return True
    return innovation.mahalanobis2() <= chi2_gate(cfg.gate_probability, len(innovation.residual))


@lru_cache(maxsize=None)
def chi2_gate(probability: float, dof: int) -> float:
    """The chi-square quantile of ``probability`` with ``dof`` degrees of freedom, computed
    once per pair of arguments (scipy's ppf per track-measurement pair took half of the
    tracker's time on a 12-person scene)."""
    return float(chi2.ppf(probability, dof))


def assign(cost: np.ndarray, allowed: np.ndarray,
           method: Literal["gnn", "greedy"]) -> list[tuple[int, int]]:
    """(T, M) cost and (T, M) bool gate -> list of (track row, measurement column) pairs.

    Costs must be >= 0. Every returned pair is allowed; each row and column appears at
    most once. gnn returns, among the assignments with the most allowed pairs, one of
    least total cost; greedy takes pairs in increasing cost while both ends are free.
    """
    cost = np.asarray(cost, dtype=float)
    allowed = np.asarray(allowed, dtype=bool)
    if cost.size == 0 or not allowed.any():
        return []
    if method == "greedy":
        return _greedy(cost, allowed)
    # a disallowed pair costs more than any set of allowed pairs; dropped afterwards
    big = 1.0 + min(cost.shape) * cost[allowed].max()
    rows, cols = linear_sum_assignment(np.where(allowed, cost, big))
    return [(int(r), int(c)) for r, c in zip(rows, cols) if allowed[r, c]]


def _greedy(cost: np.ndarray, allowed: np.ndarray) -> list[tuple[int, int]]:
    pairs = []
    free_rows = np.ones(cost.shape[0], dtype=bool)
    free_cols = np.ones(cost.shape[1], dtype=bool)
    for flat in np.argsort(np.where(allowed, cost, np.inf), axis=None, kind="stable"):
        r, c = np.unravel_index(flat, cost.shape)
        if not allowed[r, c]:
            break
        if free_rows[r] and free_cols[c]:
            pairs.append((int(r), int(c)))
            free_rows[r] = free_cols[c] = False
    return pairs
