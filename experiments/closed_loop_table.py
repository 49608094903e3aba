"""Closed-loop results of pipeline variants on the built-in scenarios (markdown table).

    .venv/bin/python -m experiments.closed_loop_table [--seeds 0] [--jobs 2] [--out runs/table]
    .venv/bin/python -m experiments.closed_loop_table --scenarios corridor1 room lab_corridor \\
        --variants WIDTH_GRR GRR_ST_64 --seeds 0 1 2 --write experiments/results/closed_loop/paper.md

Each row is one `mpf run SCENARIO --pipeline VARIANT --seed N [--config FILE]` episode
(SCENARIO: a built-in name or a scene file, shown by its stem);
the runs' folders stay under --out for inspection. The oracle row follows the true target.
With --write the table is also written to that file (atomically).
"""
from __future__ import annotations

import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from mpf.cli import main as mpf_main  # first: it keeps numpy's BLAS on one thread in the workers
from mpf.logio import write_text_atomic

SCENARIOS = ("default", "close_range", "pass_and_return", "room_lookalike")
VARIANTS = ("oracle", "WIDTH_GRR", "GRR_ST_64", "WIDTH_CCF", "HEIGHT_CCF")
COLUMNS = ("target_correct_ratio", "wrong_person_seconds", "target_lost_seconds", "collisions", "at_fault_collisions",
           "mean_follow_distance_error_m", "distance_error_m_median", "box_center_error_px_median")


class RunFailed(RuntimeError):
    """An episode of the table did not run (a scene file's error, a bad config)."""


def run_one(job: tuple[str, str, int, str, str | None]) -> dict:
    scenario, variant, seed, out, config = job
    os.environ.setdefault("MUJOCO_GL", "egl")
    folder = Path(out) / f"{Path(scenario).stem}_{variant}_{seed}"
    args = ["run", scenario, "--out", str(folder), "--seed", str(seed), "--quiet", "--overwrite"]
    if variant != "oracle":
        args += ["--pipeline", variant] + (["--config", config] if config else [])
    code = mpf_main(args)
    if code:
        raise RunFailed(f"mpf {' '.join(args)} exited {code} (its error is printed above)")
    return json.loads((folder / "metrics.json").read_text())


def table(results: dict[tuple[str, str, int], dict]) -> str:
    """One row per (scenario, variant, seed) in the order of ``results``."""
    lines = ["| scenario | variant | seed | " + " | ".join(COLUMNS) + " |",
             "|---|---|---|" + "---|" * len(COLUMNS)]
    for (scenario, variant, seed), m in results.items():
        cells = ["" if m.get(c) is None else str(m[c]) for c in COLUMNS]
        lines.append(f"| {Path(scenario).stem} | {variant} | {seed} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS))
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="runs/table")
    parser.add_argument("--write", type=Path, help="also write the table to this markdown file")
    parser.add_argument("--config", help="pipeline YAML config for every pipeline variant (as for mpf run --config)")
    args = parser.parse_args()
    jobs = [(s, v, seed, args.out, args.config) for s in args.scenarios for v in args.variants for seed in args.seeds]
    with ProcessPoolExecutor(args.jobs) as pool:
        try:
            results = dict(zip([(s, v, seed) for s, v, seed, _, _ in jobs], pool.map(run_one, jobs)))
        except RunFailed as exc:
            pool.shutdown(cancel_futures=True)
            parser.exit(2, f"closed_loop_table: {exc}\n")
    text = table(results)
    print(text)
    if args.write:
        args.write.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(args.write, text + "\n")


if __name__ == "__main__":
    main()
