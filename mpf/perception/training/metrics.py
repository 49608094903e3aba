"""Retrieval metrics of a re-ID descriptor: rank-1 and mean average precision (numpy only)."""
from __future__ import annotations

import numpy as np


def retrieval_metrics(features: np.ndarray, labels: np.ndarray) -> tuple[float, float]:
    """(rank-1, mAP) with every crop a query against all the other crops as gallery.

    features : (N, D) L2-normalised rows (ranked by cosine similarity); labels : (N,).
    Queries whose identity has no other crop are skipped.
    """
    f = np.asarray(features, dtype=np.float64)
    labels = np.asarray(labels)
    sim = f @ f.T
    np.fill_diagonal(sim, -np.inf)
    order = np.argsort(-sim, axis=1, kind="stable")[:, :-1]  # the query itself ranks last
    hits = labels[order] == labels[:, None]
    n_pos = hits.sum(1)
    keep = n_pos > 0
    hits, n_pos = hits[keep], n_pos[keep]
    rank1 = float(hits[:, 0].mean())
    precision = np.cumsum(hits, axis=1) / np.arange(1, hits.shape[1] + 1)
    ap = (precision * hits).sum(1) / n_pos
    return rank1, float(ap.mean())
