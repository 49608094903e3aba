"""Box overlap and planar frame helpers shared by the trackers.

Boxes are (N, 4) float arrays ``[u_tl, v_tl, u_br, v_br]`` in pixels. Planar poses are
``mpf.types.Pose2D`` of base_link in the odom frame (m, rad).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mpf.types import Pose2D


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N, 4) and (M, 4) boxes -> (N, M) intersection over union; 0 for empty boxes."""
    a = np.asarray(a, dtype=float).reshape(-1, 4)
    b = np.asarray(b, dtype=float).reshape(-1, 4)
    lo = np.maximum(a[:, None, :2], b[None, :, :2])
    hi = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.prod(np.clip(hi - lo, 0.0, None), axis=2)
    area_a = np.prod(np.clip(a[:, 2:] - a[:, :2], 0.0, None), axis=1)
    area_b = np.prod(np.clip(b[:, 2:] - b[:, :2], 0.0, None), axis=1)
    union = area_a[:, None] + area_b[None, :] - inter
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(union > 0, inter / union, 0.0)


@dataclass(frozen=True)
class OverlapConfig:
    """Which boxes are too overlapped to give a trustworthy width (paper eq. 4)."""

    rule: Literal["paper", "code", "off"] = field(default="paper", metadata=dict(
        doc="paper: drop a box whose largest IoU with any other box is >= threshold (eq. 4); "
            "code: drop both boxes of every pair with IoU > threshold (reference code); "
            "off: keep all"))
    threshold: float = field(default=0.5, metadata=dict(
        doc="IoU threshold delta_iou", range=(0.0, 1.0)))


def overlap_keep(boxes: np.ndarray, cfg: OverlapConfig) -> np.ndarray:
    """(N, 4) boxes -> (N,) bool mask of the boxes to keep under ``cfg.rule``.

    Under both rules a box is dropped exactly when it overlaps some other box enough;
    they differ only at IoU == threshold ("paper" drops it, "code" keeps it).
    """
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
    if cfg.rule == "off" or len(boxes) < 2:
        return np.ones(len(boxes), dtype=bool)
    iou = iou_matrix(boxes, boxes)
    np.fill_diagonal(iou, 0.0)
    largest = iou.max(axis=1)
    if cfg.rule == "paper":
        return largest < cfg.threshold
    return ~(largest > cfg.threshold)


def rotation2d(yaw: float) -> np.ndarray:
    """(2, 2) rotation by ``yaw`` (rad)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def base_to_odom(points: np.ndarray, pose: Pose2D) -> np.ndarray:
    """(N, 2) base_link points -> (N, 2) odom points (m), base_link at ``pose``."""
    return np.atleast_2d(points) @ rotation2d(pose.yaw).T + np.array([pose.x, pose.y])


def odom_to_base(points: np.ndarray, pose: Pose2D) -> np.ndarray:
    """(N, 2) odom points -> (N, 2) base_link points (m), base_link at ``pose``."""
    return (np.atleast_2d(points) - np.array([pose.x, pose.y])) @ rotation2d(pose.yaw)
