"""Losses of the re-ID training: batch-hard triplet and label-smoothed identity loss."""
from __future__ import annotations

import torch
from torch.nn import functional as F


def batch_hard_triplet(features: torch.Tensor, labels: torch.Tensor, margin: float) -> torch.Tensor:
    """Mean over anchors of max(0, margin + d(hardest positive) - d(hardest negative)).

    features : (B, D), L2-normalised inside; labels : (B,). Euclidean distances between
    unit rows (0..2). Anchors without a positive or a negative in the batch count 0.
    """
    f = F.normalize(features, dim=1)
    dist = torch.cdist(f, f).clamp_min(0.0)
    same = labels[:, None] == labels[None, :]
    eye = torch.eye(len(labels), dtype=torch.bool, device=labels.device)
    positive = torch.where(same & ~eye, dist, torch.zeros_like(dist)).amax(1)
    negative = torch.where(~same, dist, torch.full_like(dist, 1e4)).amin(1)
    valid = (same & ~eye).any(1) & (~same).any(1)
    loss = F.relu(margin + positive - negative)
    return (loss * valid).sum() / valid.sum().clamp_min(1)


def identity_loss(logits: torch.Tensor, labels: torch.Tensor, smoothing: float) -> torch.Tensor:
    """Cross-entropy over the training identities with label smoothing."""
    return F.cross_entropy(logits, labels, label_smoothing=smoothing)
