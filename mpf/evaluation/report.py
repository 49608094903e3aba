"""Scores of open-loop runs and the files they go to.

Per variant: ``VARIANT.txt``, the follow-up work's result format, one line per frame of
the image topic ``idx x1 y1 w h`` (top-left corner, width, height, px, one decimal;
``idx 0 0 0 0`` when no target is reported or the frame was unreadable); the per-frame
scores in ``VARIANT.frames.csv`` (FRAME_COLUMNS); the metrics in ``metrics.json``
(atomic; ``image_size`` [width, height] px and ``paper_threshold_px``, the paper's 50 px
scaled to that width, at the top, P50_KEY and PAPER_KEY per variant); the precision
curves of all variants in ``precision.png``.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from mpf.evaluation.distance import bin_summary, distance_bins
from mpf.evaluation.openloop import FrameResult, VariantRun
from mpf.evaluation.precision import (AT_PX, THRESHOLDS_PX, average_precision, centre_error, paper_threshold,
                                      precision_curve)
from mpf.logio import write_json_atomic, write_text_atomic


def result_text(results: list[FrameResult], count: int) -> str:
    """``idx x1 y1 w h`` lines for frames 0..count-1 (zeros where nothing is reported)."""
    boxes = {r.seq: r.box for r in results}
    lines = []
    for idx in range(max(count, max(boxes, default=-1) + 1)):
        box = boxes.get(idx)
        if box is None:
            lines.append(f"{idx} 0 0 0 0")
        else:
            lines.append(f"{idx} {box[0]:.1f} {box[1]:.1f} {box[2] - box[0]:.1f} {box[3] - box[1]:.1f}")
    return "\n".join(lines) + "\n"


FRAME_COLUMNS = ("seq", "stamp", "in_view", "reported", "is_target", "centre_error_px", "true_m", "estimated_m")
"""Per-frame scores of the frames with ground truth: in_view / reported / is_target 0 or 1,
centre error px (``inf`` = failure at every threshold), true and estimated target
distance m (empty unless is_target and the bag has the poses)."""


def frame_csv(results: list[FrameResult]) -> str:
    """FRAME_COLUMNS rows (CSV text) of the frames with ground truth."""
    lines = [",".join(FRAME_COLUMNS)]
    for r in results:
        if not r.has_truth:
            continue
        true, est = ("", "") if r.distances is None else (f"{r.distances[0]:.4f}", f"{r.distances[1]:.4f}")
        lines.append(f"{r.seq},{r.stamp:.4f},{int(r.truth_box is not None)},{int(r.box is not None)},"
                     f"{int(r.is_target)},{centre_error(r.box, r.truth_box):.2f},{true},{est}")
    return "\n".join(lines) + "\n"


def centre_errors(results: list[FrameResult]) -> np.ndarray:
    """(N,) centre errors (px) of the frames with ground truth (mpf.evaluation.precision)."""
    return np.array([centre_error(r.box, r.truth_box) for r in results if r.has_truth], float)


P50_KEY = f"precision_at_{AT_PX}px"
"""Metric: precision at AT_PX px of the evaluated image."""
PAPER_KEY = f"precision_at_paper_{AT_PX}px"
"""Metric: precision at the paper's AT_PX px scaled to the evaluated image's width (paper_threshold)."""


def variant_metrics(run: VariantRun, detect_ms: list[float], width: int | None) -> dict:
    """JSON-ready metrics of one variant on images ``width`` px wide (None: no frames)."""
    results = run.results
    errors = centre_errors(results)
    curve = precision_curve(errors)
    scored = sum(r.has_truth for r in results)
    bins = distance_bins([r.distances for r in results if r.distances is not None])
    ms = {"detect": detect_ms, **{s: v for s, v in run.stage_ms.items() if s != "detect"}}
    return {
        "frames": len(results),
        "frames_with_truth": scored,
        "frames_target_in_view": sum(r.truth_box is not None for r in results),
        "frames_target_reported": sum(r.box is not None for r in results),
        P50_KEY: round(float(curve[AT_PX]), 4) if scored else None,
        PAPER_KEY: round(float(precision_curve(errors, [paper_threshold(width)])[0]), 4) if scored else None,
        "average_precision": round(average_precision(curve), 4) if scored else None,
        "precision_curve": [round(float(p), 4) for p in curve] if scored else None,
        "distance_error_m": bin_summary(bins),
        "skipped_frames": run.pipeline.skipped_frames,
        "rejected_detections": run.rejected_detections,
        "ms_per_frame": {s: round(float(np.mean(v)), 3) if v else None for s, v in ms.items()},
    }


def plot_precision(path: Path, curves: dict[str, list[float]]) -> None:
    """Precision (%) against threshold (px), one line per variant, written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    for name, curve in curves.items():
        ax.plot(THRESHOLDS_PX, 100 * np.asarray(curve), label=f"{name} ({100 * average_precision(curve):.1f})")
    ax.axvline(AT_PX, color="grey", lw=0.8, ls=":")
    ax.set(xlabel="location error threshold (px)", ylabel="precision (%)", xlim=(0, 100), ylim=(0, 101),
           title="precision (legend: average precision, %)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".png", dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        Path(tmp).unlink(missing_ok=True)


def write_outputs(out: Path, runs: dict[str, VariantRun], frame_count: int, summary: dict) -> dict:
    """Result files, metrics.json (``summary`` plus per-variant metrics under
    ``variants``) and, with ground truth, precision.png; returns what metrics.json holds."""
    out.mkdir(parents=True, exist_ok=True)
    for name, run in runs.items():
        write_text_atomic(out / f"{name}.txt", result_text(run.results, frame_count))
        write_text_atomic(out / f"{name}.frames.csv", frame_csv(run.results))
    curves = {n: m["precision_curve"] for n, m in summary["variants"].items() if m["precision_curve"] is not None}
    if curves:
        plot_precision(out / "precision.png", curves)
    write_json_atomic(out / "metrics.json", summary)
    return summary


def table(summary: dict) -> str:
    """The per-variant figures as an aligned text table, then the distance bins."""
    scaled = summary["paper_threshold_px"]
    rows = [("variant", f"P@{AT_PX}px %", f"P@{'-' if scaled is None else f'{scaled:g}'}px (paper's {AT_PX}) %",
             "AP %", "frames", "in view", "reported", "ms/frame")]
    for name, m in summary["variants"].items():
        def pct(v):
            return "-" if v is None else f"{100 * v:.1f}"
        total = sum(v for v in m["ms_per_frame"].values() if v is not None)
        rows.append((name, pct(m[P50_KEY]), pct(m[PAPER_KEY]), pct(m["average_precision"]), str(m["frames"]),
                     str(m["frames_target_in_view"]), str(m["frames_target_reported"]), f"{total:.1f}"))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    for name, m in summary["variants"].items():
        if m["distance_error_m"]:
            cells = ", ".join(f"{b} m: {d['median_m']:.2f} ({d['frames']})" for b, d in m["distance_error_m"].items())
            lines.append(f"{name} distance error, median m (frames): {cells}")
    return "\n".join(lines)
