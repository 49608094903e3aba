"""Distance error of the target estimate per 1 m bin of the true distance (the paper's
tracking-accuracy plot): abs(estimated - true) distance from base_link, over the frames
where the pipeline's target is the true target."""
from __future__ import annotations

import numpy as np


def distance_bins(pairs: list[tuple[float, float]]) -> dict[int, list[float]]:
    """(true, estimated) distances (m) -> abs errors (m) per whole-metre bin of the true one."""
    bins: dict[int, list[float]] = {}
    for true, estimated in pairs:
        bins.setdefault(int(true), []).append(abs(estimated - true))
    return bins


def bin_summary(bins: dict[int, list[float]]) -> dict[str, dict]:
    """``{"B-B+1": {frames, median_m, mean_m, max_m}}`` in bin order (JSON-ready)."""
    return {f"{b}-{b + 1}": {"frames": len(v), "median_m": round(float(np.median(v)), 4),
                             "mean_m": round(float(np.mean(v)), 4), "max_m": round(float(np.max(v)), 4)}
            for b, v in sorted(bins.items())}


def markdown_table(bins: dict[int, list[float]]) -> str:
    """The bins as a Markdown table: bin, frames, median and mean error (m)."""
    lines = ["| true distance | frames | median error (m) | mean error (m) |", "|---|---|---|---|"]
    lines += [f"| {b}-{b + 1} m | {len(v)} | {np.median(v):.3f} | {np.mean(v):.3f} |" for b, v in sorted(bins.items())]
    return "\n".join(lines)
