"""How far the width-based range of people's boxes is from their true range.

    .venv/bin/python -m experiments.width_range_error runs/table_all/*_0

Reads groundtruth.csv of each run folder (the ground-truth visible boxes and positions
of every person), reads each box's range with the width model (``range_model =
cylinder``, ``real_width``, the D435i colour intrinsics at the run's image size), and
prints the quantiles of measured / true range (camera to body centre, ground plane)
and its lower and upper semi-deviations in log space around the median: the near-side
and far-side relative stds of ``mpf.tracker.width_model.WidthObservationConfig``.
Boxes cut by the image's left or right side (within ``--side-margin`` px) and people
less than ``--min-visible`` visible are left out; every ``--stride``-th frame is read.
"""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np

from mpf.camera import CameraModel, CameraMount, d435i_intrinsics
from mpf.tracker.width_model import WidthObservationConfig, camera_point


def range_ratios(groundtruth: Path, camera: CameraModel, cfg: WidthObservationConfig,
                 side_margin: float, min_visible: float, stride: int) -> list[float]:
    """Measured / true range of every usable ground-truth box in one run's csv."""
    ratios = []
    with groundtruth.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return ratios
    names = sorted(column[:-len(".u_tl")] for column in rows[0] if column.endswith(".u_tl"))
    k = camera.intrinsics
    for row in rows[::stride]:
        robot = float(row["robot_x"]), float(row["robot_y"])
        for name in names:
            try:
                u_tl, u_br = float(row[f"{name}.u_tl"]), float(row[f"{name}.u_br"])
                visible = float(row[f"{name}.visible_fraction"])
            except ValueError:  # not in view
                continue
            if not u_br > u_tl or u_tl <= side_margin or u_br >= k.width - side_margin or visible < min_visible:
                continue
            measured = math.hypot(*camera_point(np.array([u_tl, 0.0, u_br, 0.0]), camera, cfg))
            true = math.hypot(float(row[f"{name}.x"]) - robot[0], float(row[f"{name}.y"]) - robot[1])
            ratios.append(measured / true)
    return ratios


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders holding groundtruth.csv")
    parser.add_argument("--width", type=int, default=640, help="image width (px) of the runs")
    parser.add_argument("--height", type=int, default=360, help="image height (px) of the runs")
    parser.add_argument("--side-margin", type=float, default=12.0, help="px from the image side")
    parser.add_argument("--min-visible", type=float, default=0.1, help="least visible fraction")
    parser.add_argument("--stride", type=int, default=3, help="read every n-th frame")
    args = parser.parse_args(argv)
    camera = CameraModel(d435i_intrinsics(args.width, args.height), CameraMount())
    cfg = WidthObservationConfig(range_model="cylinder")
    ratios = np.array([r for run in args.runs for r in range_ratios(
        run / "groundtruth.csv", camera, cfg, args.side_margin, args.min_visible, args.stride)])
    if len(ratios) == 0:
        raise SystemExit("no usable boxes in the given runs")
    logs = np.log(ratios / np.median(ratios))
    quantiles = np.quantile(ratios, [0.05, 0.25, 0.5, 0.75, 0.95])
    print(f"boxes: {len(ratios)} from {len(args.runs)} runs (real_width {cfg.real_width} m)")
    print("measured / true range, quantiles 5/25/50/75/95 %: " + " ".join(f"{q:.3f}" for q in quantiles))
    print(f"near-side relative std (lower semi-deviation of log): {math.sqrt(2 * np.mean(np.minimum(logs, 0) ** 2)):.3f}")
    print(f"far-side relative std (upper semi-deviation of log): {math.sqrt(2 * np.mean(np.maximum(logs, 0) ** 2)):.3f}")


if __name__ == "__main__":
    main()
