"""`mpf train-descriptor --out DIR`: render re-ID identities, train sim_reid, export ONNX.

Steps, each skipped when its output is already in DIR: render the training set
(DIR/train_<N>x<V>_s<seed>.npz), train (DIR/checkpoint.pt; a rerun resumes it), export
DIR/sim_reid.onnx with the torch/onnxruntime parity check, write the card DIR/sim_reid.md.
``--install`` then copies the model and card to mpf/perception/models/.
"""
from __future__ import annotations

import argparse
import dataclasses

HELP = "render simulated people, train the sim_reid re-ID descriptor on them, export it to ONNX"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, help="working folder (data set, checkpoint, model, card)")
    parser.add_argument("--identities", type=int, default=2400, help="training identities (default 2400)")
    parser.add_argument("--views", type=int, default=14, help="rendered views per identity (default 14)")
    parser.add_argument("--data", action="append", default=None, metavar="NPZ",
                        help="train on this rendered data set instead of rendering one; repeat to join "
                             "several (e.g. rendered with different seeds)")
    parser.add_argument("--steps", type=int, default=8000, help="training steps (default 8000)")
    parser.add_argument("--batch-ids", type=int, default=16, help="identities per batch (default 16)")
    parser.add_argument("--batch-views", type=int, default=4, help="crops per identity in a batch (default 4)")
    parser.add_argument("--widths", type=int, nargs=4, default=None, metavar="C",
                        help="channels of the net after its stem and its three downsampling stages "
                             "(default 24 48 96 192)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the data set and the training (default 0)")
    parser.add_argument("--jobs", type=int, default=1, help="rendering processes (default 1; same bytes for any)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads of the training (default 1)")
    parser.add_argument("--install", action="store_true",
                        help="copy the model and card to mpf/perception/models/ (the shipped descriptor)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")


def _positive(name: str, value: int) -> None:
    from mpf.configio import ConfigError

    if value < 1:
        raise ConfigError("mpf train-descriptor", name, f"{value} must be at least 1")


def run(args: argparse.Namespace) -> int:
    import os

    os.environ.setdefault("LP_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from pathlib import Path

    from mpf.configio import ConfigError, MissingExtra

    try:
        import onnx  # noqa: F401  (torch's ONNX export needs it)
        import torch  # noqa: F401
    except ImportError as exc:
        raise MissingExtra("mpf train-descriptor", "train", exc.name) from None
    from mpf.perception.training.pipeline import install, train_and_export

    for name in ("identities", "views", "steps", "batch_ids", "batch_views", "jobs", "threads"):
        _positive("--" + name.replace("_", "-"), getattr(args, name))
    for width in args.widths or ():
        _positive("--widths", width)
    out = Path(args.out)
    if args.data is not None:
        data = [Path(p) for p in args.data]
        for path in data:
            if not path.is_file():
                raise ConfigError(str(path), "", "data set file not found")
    else:
        data = [out / f"train_{args.identities}x{args.views}_s{args.seed}.npz"]
        if not data[0].exists():
            from sim.reid_data.dataset import save, training_set

            rendered = training_set(args.identities, args.views, args.seed, progress=not args.quiet,
                                    jobs=args.jobs)
            save(rendered, data[0])
            print(f"rendered {rendered.info['crops']} crops of {args.identities} identities in "
                  f"{rendered.info['render_seconds']:.0f} s -> {data[0]}")
    from mpf.perception.training.trainer import TrainConfig

    cfg = TrainConfig(steps=args.steps, p=args.batch_ids, k=args.batch_views, seed=args.seed,
                      threads=args.threads)
    if args.widths is not None:
        cfg = dataclasses.replace(cfg, widths=tuple(args.widths))
    facts = train_and_export(data, out, cfg, progress=not args.quiet)
    print(f"trained {facts['training steps']} steps in {facts['training time']}; ONNX parity "
          f"(max abs diff torch vs onnxruntime) {facts['ONNX parity (max abs diff)']} -> {out / 'sim_reid.onnx'}")
    if args.install:
        print(f"installed {', '.join(str(p) for p in install(out))}")
    return 0
