"""Retrieval metrics of a re-ID descriptor: rank-1 and mean average precision (numpy only)."""
from __future__ import annotations

import numpy as np


def per_query(features: np.ndarray, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per query (rank-1 hit, average precision, index of the query) with every crop a
    query against all the other crops as gallery.

    features : (N, D) L2-normalised rows (ranked by cosine similarity); labels : (N,).
    Queries whose identity has no other crop are skipped: the arrays are (Q,), Q <= N.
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
    precision = np.cumsum(hits, axis=1) / np.arange(1, hits.shape[1] + 1)
    return hits[:, 0], (precision * hits).sum(1) / n_pos, np.flatnonzero(keep)


def retrieval_metrics(features: np.ndarray, labels: np.ndarray) -> tuple[float, float]:
    """(rank-1, mAP) over ``per_query``'s queries."""
    rank1, ap, _ = per_query(features, labels)
    return float(rank1.mean()), float(ap.mean())
