"""Distance error of the pipeline's target estimate per 1 m bin of the true distance.

    .venv/bin/mpf run distance_sweep --pipeline WIDTH_GRR --out runs/sweep
    .venv/bin/python -m experiments.distance_bins runs/sweep

Reads metrics.json, frames.csv and groundtruth.csv of one pipeline run. Only frames whose
estimated target is the true target count; distances are from base_link, the estimate
seen from the frame's odometry pose, the truth from the ground-truth pose.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path

from mpf.evaluation.distance import distance_bins, markdown_table
from sim.scenario import load_scenario


def distance_errors(run: Path) -> dict[int, list[float]]:
    """abs(estimated - true) distance (m) per whole-metre bin of the true distance."""
    scenario, _ = load_scenario(json.loads((run / "metrics.json").read_text())["scenario"])
    who = scenario.follow.target
    truth = {r["t"]: r for r in csv.DictReader((run / "groundtruth.csv").open())}
    pairs = []
    for row in csv.DictReader((run / "frames.csv").open()):
        if row["target_is"] != who:
            continue
        g = truth[row["t"]]
        true = math.hypot(float(g[f"{who}.x"]) - float(g["robot_x"]), float(g[f"{who}.y"]) - float(g["robot_y"]))
        est = math.hypot(float(row["target_x"]) - float(g["odom_x"]), float(row["target_y"]) - float(g["odom_y"]))
        pairs.append((true, est))
    return distance_bins(pairs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="folder of a `mpf run ... --pipeline` episode")
    print(markdown_table(distance_errors(parser.parse_args().run)))


if __name__ == "__main__":
    main()
