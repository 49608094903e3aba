"""`mpf evaluate FILE.bag --pipeline VARIANT [VARIANT ...]`: precision and distance error
of pipeline variants run open-loop over a recorded bag with ground truth."""
from __future__ import annotations

import argparse

HELP = "score pipeline variants open-loop on a recorded bag with ground truth (precision, distance error)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="bag with ground truth (from `mpf record`): ROS 1 FILE.bag, or a ROS 2 "
                                    "bag folder (sqlite3 or MCAP)")
    parser.add_argument("--pipeline", nargs="+", required=True, metavar="VARIANT",
                        help="variants: WIDTH_GRR, WIDTH_CCF, HEIGHT_CCF, GRR_ST_<N>, GRR_SLT_<N>, CCF_<N>")
    parser.add_argument("--detector", choices=["recorded", "hog", "yolox"], default="recorded",
                        help="recorded: the detections in the bag (default); hog or yolox: run that detector")
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="pipeline YAML config applied to every variant (as for mpf run --config)")
    parser.add_argument("--image-topic", default=None, help="image topic (default: the only one)")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="output folder (default runs/evaluate/<bag name>); its files are replaced")
    parser.add_argument("--seed", type=int, default=0, help="seed of the pipelines' random draws (default 0)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from mpf.evaluation.report import table
    from mpf.evaluation.session import replay_bag

    out = Path(args.out) if args.out else Path("runs/evaluate") / Path(args.bag).stem
    summary = replay_bag(args.bag, args.pipeline, out, args.detector, args.config, image_topic=args.image_topic,
                         require_truth=True, seed=args.seed, progress=not args.quiet)
    print(table(summary))
    print(f"skipped messages {summary['skipped_messages'] or 'none'}, unreadable {summary['unreadable_messages']}")
    print(f"wrote {out}/metrics.json, {out}/precision.png, "
          + ", ".join(f"{out}/{name}.txt" for name in summary["variants"]))
    return 0
