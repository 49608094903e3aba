"""``mpf run [SCENARIO] --out DIR``: one headless closed-loop episode in the simulator,
driven by the oracle follower or by an MPF pipeline variant."""
from __future__ import annotations

import argparse

from mpf.configio import ConfigError

HELP = "run a headless closed-loop episode in the simulator"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default="default",
                        help="built-in scenario name (sim/scenes/) or a YAML file (default: default)")
    parser.add_argument("--controller", choices=["oracle"], default=None,
                        help="oracle: follow the ground-truth target position (perception-free upper bound; "
                             "the default without --pipeline)")
    parser.add_argument("--pipeline", metavar="VARIANT", default=None,
                        help="run the MPF pipeline: WIDTH_GRR (the paper's, = GRR_SLT_64), GRR_ST_<N>, "
                             "GRR_SLT_<N>, WIDTH_CCF, HEIGHT_CCF, CCF_<N>")
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="pipeline YAML config (any PipelineConfig field; optional top-level variant:)")
    parser.add_argument("--out", required=True, help="output folder (created; must not hold a previous run)")
    parser.add_argument("--seconds", type=float, default=None,
                        help="sim seconds to run (default: the scenario's duration)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    parser.add_argument("--video", action="store_true", help="also write video.mp4")
    parser.add_argument("--overwrite", action="store_true", help="replace a previous run in --out")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--view", nargs="?", const="8765", default=None, metavar="PORT",
                        help="serve a live Foxglove view on ws://localhost:PORT (default 8765; [view] extra)")


def run(args: argparse.Namespace) -> int:
    if args.controller == "oracle" and (args.pipeline or args.config):
        raise ConfigError("mpf run", "", "--controller oracle and --pipeline/--config exclude each other")
    from pathlib import Path

    from mpf.variants import load_pipeline_config
    from sim.episode import print_metrics, run_episode

    from sim.view import view_watcher

    watch = view_watcher(args.view)
    out = Path(args.out)
    variant = args.pipeline or "WIDTH_GRR"
    pipeline = None
    if args.pipeline is not None or args.config is not None:
        pipeline = load_pipeline_config(variant, args.config)
    metrics, timing = run_episode(args.scenario, out, args.seconds, args.seed, args.video, args.overwrite,
                                  progress=not args.quiet, pipeline=pipeline,
                                  pipeline_name=variant if pipeline is not None else None, watch=watch)
    print_metrics({**metrics, **timing})
    written = ["metrics.json", "timing.json", "groundtruth.csv"] + (
        ["frames.csv", "timing.csv"] if pipeline else []) + (["video.mp4"] if args.video else []) + ["plot.png"]
    print("wrote " + ", ".join(f"{out}/{name}" for name in written))
    return 0
