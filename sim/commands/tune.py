"""``mpf tune``: tune controller (or any pipeline) parameters with a persistent Optuna
study over seeded episodes, then compare the best with the defaults on held-out seeds
(sim/tune/)."""
from __future__ import annotations

import argparse

HELP = "tune controller (or any pipeline) parameters with a persistent Optuna study"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--study", required=True,
                        help="study name; its files go to STORAGE/NAME/ (a rerun resumes it)")
    parser.add_argument("--scenarios", required=True, help="comma-separated scenario names or YAML files")
    parser.add_argument("--trials", type=int, required=True, help="completed trials the study should hold")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes sharing the study (default 1)")
    parser.add_argument("--mode", choices=["state", "full"], default="state",
                        help="state: PID on noisy ground truth, no rendering (fast); full: the real pipeline (slow)")
    parser.add_argument("--params", metavar="FILE", default=None,
                        help="parameter-range YAML (default: the packaged sim/tune/data/tune_controller.yaml)")
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="base pipeline YAML (as for mpf run --config); its values are the defaults")
    parser.add_argument("--seeds", type=int, default=3,
                        help="tuning episodes per scenario, seeds 0..K-1 (default 3)")
    parser.add_argument("--holdout-seeds", type=int, default=3,
                        help="held-out episodes per scenario, seeds 1000..1000+K-1 (default 3)")
    parser.add_argument("--seconds", type=float, default=None,
                        help="sim seconds per episode (default: the scenario's)")
    parser.add_argument("--storage", default="runs/tune",
                        help="folder of the studies (default runs/tune), or a shared database "
                             "postgresql://USER@HOST:PORT/DB ([cluster] extra; the study's files then go to "
                             "runs/tune/NAME/)")
    parser.add_argument("--seed", type=int, default=0, help="sampler seed (default 0)")
    parser.add_argument("--plot", action="store_true", help="also write the optimisation history as history.png")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sim.tune.report import DEFAULT_PARAMS, print_summary, tune
    from sim.tune.space import load_space
    from sim.tune.study import TuneSettings

    settings = TuneSettings(
        study=args.study, scenarios=tuple(s for s in args.scenarios.split(",") if s), trials=args.trials,
        space=load_space(args.params or DEFAULT_PARAMS), config=Path(args.config) if args.config else None,
        storage=args.storage, jobs=args.jobs, mode=args.mode, seeds=args.seeds,
        holdout_seeds=args.holdout_seeds, seconds=args.seconds, seed=args.seed)
    print_summary(tune(settings, plot=args.plot))
    return 0
