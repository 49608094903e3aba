"""`mpf replay BAG`: one pipeline variant open-loop over any ROS 1 or ROS 2 bag with a colour
image topic; writes its result file and an annotated video (and metrics with ground truth)."""
from __future__ import annotations

import argparse

HELP = "run a pipeline variant open-loop over a ROS 1 or ROS 2 bag's images (result file, video, metrics if ground truth)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="bag with a colour image topic: ROS 1 FILE.bag, or a ROS 2 bag folder "
                                    "(sqlite3 or MCAP)")
    parser.add_argument("--image-topic", default=None,
                        help="sensor_msgs/Image (rgb8, bgr8, mono8) or CompressedImage topic (default: the only one)")
    parser.add_argument("--pipeline", default="WIDTH_GRR", metavar="VARIANT", help="variant (default WIDTH_GRR)")
    parser.add_argument("--detector", choices=["recorded", "hog", "yolox"], default=None,
                        help="default: recorded when the bag has /mpf/detections, else hog")
    parser.add_argument("--config", metavar="FILE", default=None, help="pipeline YAML config (as for mpf run)")
    parser.add_argument("--camera", metavar="FILE", default=None,
                        help="camera YAML (intrinsics: {width, height, fx, fy, cx, cy}, mount: {x, y, z, roll, "
                             "pitch, yaw}) for bags without camera_info or /tf_static")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="output folder (default runs/replay/<bag name>); its files are replaced")
    parser.add_argument("--seed", type=int, default=0, help="seed of the pipeline's random draws (default 0)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from mpf.evaluation.report import table
    from mpf.evaluation.session import replay_bag

    out = Path(args.out) if args.out else Path("runs/replay") / Path(args.bag).stem
    summary = replay_bag(args.bag, [args.pipeline], out, args.detector, args.config, args.camera,
                         args.image_topic, video=True, seed=args.seed, progress=not args.quiet)
    print(table(summary))
    written = [f"{args.pipeline}.txt", "video.mp4", "metrics.json"] + (
        ["precision.png"] if summary["ground_truth"] else [])
    print("wrote " + ", ".join(f"{out}/{name}" for name in written))
    return 0
