"""Closed-loop results of pipeline variants on the built-in scenarios (markdown table).

    .venv/bin/python -m experiments.closed_loop_table [--seed 0] [--jobs 2] [--out runs/table]

Each cell is one `mpf run SCENARIO --pipeline VARIANT --seed N` episode; the runs'
folders stay under --out for inspection. The oracle row follows the true target.
"""
from __future__ import annotations

import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

SCENARIOS = ("default", "close_range", "pass_and_return", "room_lookalike")
VARIANTS = ("oracle", "WIDTH_GRR", "GRR_ST_64", "WIDTH_CCF", "HEIGHT_CCF")
COLUMNS = ("target_correct_ratio", "wrong_person_seconds", "target_lost_seconds", "collisions",
           "mean_follow_distance_error_m", "distance_error_m_median", "box_center_error_px_median")


def run_one(job: tuple[str, str, int, str]) -> dict:
    scenario, variant, seed, out = job
    os.environ.setdefault("MUJOCO_GL", "egl")
    from mpf.cli import main

    folder = Path(out) / f"{scenario}_{variant}_{seed}"
    args = ["run", scenario, "--out", str(folder), "--seed", str(seed), "--quiet", "--overwrite"]
    if variant != "oracle":
        args += ["--pipeline", variant]
    main(args)
    return json.loads((folder / "metrics.json").read_text())


def table(results: dict[tuple[str, str], dict]) -> str:
    lines = ["| scenario | variant | " + " | ".join(COLUMNS) + " |",
             "|---|---|" + "---|" * len(COLUMNS)]
    for scenario in SCENARIOS:
        for variant in VARIANTS:
            m = results[(scenario, variant)]
            cells = ["" if m.get(c) is None else str(m[c]) for c in COLUMNS]
            lines.append(f"| {scenario} | {variant} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="runs/table")
    args = parser.parse_args()
    jobs = [(s, v, args.seed, args.out) for s in SCENARIOS for v in VARIANTS]
    with ProcessPoolExecutor(args.jobs) as pool:
        results = dict(zip([(s, v) for s, v, _, _ in jobs], pool.map(run_one, jobs)))
    print(table(results))


if __name__ == "__main__":
    main()
