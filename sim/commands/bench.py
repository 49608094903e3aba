"""``mpf bench sim|pipeline``: the simulator's performance figures, or the MPF pipeline's
cost per stage in closed loop (sim/bench.py)."""
from __future__ import annotations

import argparse

HELP = "print performance figures"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("what", choices=["sim", "pipeline"],
                        help="sim: physics, rendering and real-time factor; pipeline: ms/frame per stage on one core")
    parser.add_argument("--scenario", default="default")
    parser.add_argument("--variant", default="WIDTH_GRR", help="pipeline variant for `bench pipeline`")
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="pipeline YAML config for `bench pipeline` (as for mpf run --config)")
    parser.add_argument("--seconds", type=float, default=20.0, help="sim seconds of each episode")


def run(args: argparse.Namespace) -> int:
    from sim.bench import bench_pipeline, bench_sim

    if args.what == "pipeline":
        bench_pipeline(args.scenario, args.variant, args.config, args.seconds)
    else:
        bench_sim(args.scenario, args.seconds)
    return 0
