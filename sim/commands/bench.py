"""``mpf bench [sim|pipeline]``: the simulator's performance figures, or the MPF pipeline's
cost per stage in closed loop (sim/bench.py); without an argument both, written to a JSON
file as well."""
from __future__ import annotations

import argparse

HELP = "print performance figures"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("what", nargs="?", choices=["sim", "pipeline"], default=None,
                        help="sim: physics, rendering and real-time factor; pipeline: ms/frame per stage on one core; "
                             "default: both, and their figures into --json")
    parser.add_argument("--scenario", default="default")
    parser.add_argument("--variant", default="WIDTH_GRR", help="pipeline variant for `bench pipeline`")
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="pipeline YAML config for `bench pipeline` (as for mpf run --config)")
    parser.add_argument("--seconds", type=float, default=20.0, help="sim seconds of each episode")
    parser.add_argument("--json", metavar="FILE", default=None,
                        help="also write the figures to FILE (default runs/bench.json when both run)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from mpf.configio import ConfigError
    from mpf.logio import write_json_atomic
    from sim.bench import bench_pipeline, bench_sim

    if not args.seconds > 0:
        raise ConfigError("mpf bench", "--seconds", f"{args.seconds} must be > 0")
    figures = {}
    if args.what in (None, "sim"):
        figures["sim"] = bench_sim(args.scenario, args.seconds)
    if args.what in (None, "pipeline"):
        figures["pipeline"] = bench_pipeline(args.scenario, args.variant, args.config, args.seconds)
    out = args.json if args.json is not None else ("runs/bench.json" if args.what is None else None)
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        write_json_atomic(out, figures)
        print(f"wrote {out}")
    return 0
