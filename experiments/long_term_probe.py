"""What the GRR sample sets hold, frame by frame, on a recorded bag (GRR_SLT vs GRR_ST).

    .venv/bin/python -m experiments.long_term_probe runs/bags/long_term-s100-*.bag \\
        [--out experiments/results/paper/long_term_probe.md]

Runs GRR_SLT_64 and GRR_ST_64 open-loop over the bag's recorded detections (as
`mpf evaluate` does) and writes, per 1 s slice of the episode: the target's visible
fraction, each variant's Re-ID state and whether it reports the right person, and what
the target's (positive) sample sets hold: short-term and long-term sizes, how many of the
long-term entries are *whole-body* samples (taken at WHOLE_BODY_M or more, where her
whole body is in view; in the close stretch at 0.8 m only her legs and the hem of her top
are), and how many whole-body samples the training set replays.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mpf.backends.bag import BagFile
from mpf.backends.bag.frames import BagFrames
from mpf.evaluation.openloop import VariantRun
from mpf.evaluation.session import frame_detector, load_camera, load_pipeline_config
from mpf.logio import write_text_atomic
from mpf.pipeline import build_pipeline
from mpf.safety import SafetyConfig
from mpf.reid.sample_features import DISTANCE_SCALE, split_sample

VARIANTS = ("GRR_SLT_64", "GRR_ST_64")
WHOLE_BODY_M = 2.0
"""A positive sample taken at this distance (m) or more shows the target's whole body
(the camera, 0.88 m high with a 42.5 deg vertical field of view, sees a 1.8 m person's
head and feet from about 2.2 m)."""
SLICE_S = 1.0


def whole_body(rows) -> int:
    """How many (D + 3,) samples were taken at WHOLE_BODY_M or more (their distance cue)."""
    rows = list(rows)
    if not rows:
        return 0
    distances = split_sample(np.stack(rows))[1][:, 2] * DISTANCE_SCALE
    return int(np.count_nonzero(distances >= WHOLE_BODY_M))


def positive_counts(reid) -> dict:
    """Sizes of the target's sample sets in a Re-ID state machine (zeros before it has a GRR classifier)."""
    positives = getattr(reid.classifier, "positives", None)
    if positives is None:
        return dict(short=0, long=0, long_whole=0, replay_whole=0)
    training = positives.training_set()
    replayed = len(training) - len(positives.short_term)
    return dict(short=len(positives.short_term), long=len(positives.long_term),
                long_whole=whole_body(positives.long_term),
                replay_whole=whole_body(training[:replayed]))


def probe(bag_path: Path, seed: int) -> list[dict]:
    """One dict per frame: stamp, the target's visible fraction, and per variant its Re-ID
    state, whether it reports the true target, and its positive sets' counts."""
    runs = {name: VariantRun(name, build_pipeline(load_pipeline_config(name, None),
                                                  np.random.default_rng([seed, 0x9E1D]), SafetyConfig()))
            for name in VARIANTS}
    rows: list[dict] = []
    camera = load_camera(None)
    with BagFile(bag_path) as bag:
        frames = BagFrames(bag, None, camera.intrinsics, None)
        detect = frame_detector("recorded", bag, runs[VARIANTS[0]].pipeline.cfg, [])
        for bag_frame in frames:
            current = detect(bag_frame)
            truth, frame = bag_frame.truth, bag_frame.frame
            row = {"t": frame.stamp, "visible": float(truth.visible_fraction[truth.target])}
            for name, run in runs.items():
                out = run.pipeline.step(frame, current, frame.stamp, frame.odom)
                run.score(bag_frame, out)
                row[name] = dict(state=out.reid.state.value, right=run.results[-1].is_target,
                                 **positive_counts(run.pipeline.reid))
            rows.append(row)
    return rows


def markdown(rows: list[dict], bag_path: Path) -> str:
    start = rows[0]["t"]
    lines = [f"Sample sets of the target on `{bag_path.name}` (recorded detections, seed as in the bag's name), "
             f"per {SLICE_S:g} s: visible = the target's mean visible fraction; per variant the Re-ID state at the "
             f"slice's end, right = share of the slice's frames reporting the true target, ST / LT = short- and "
             f"long-term positives, LT whole = long-term positives taken at >= {WHOLE_BODY_M:g} m (her whole body in view), "
             f"replay whole = such samples in the training set's long-term replay.", "",
             "| t (s) | visible | " + " | ".join(f"{v} state | right | ST | LT | LT whole | replay whole"
                                               for v in VARIANTS) + " |",
             "|---:|---:|" + "---|---:|---:|---:|---:|---:|" * len(VARIANTS)]
    slices: dict[int, list[dict]] = {}
    for r in rows:
        slices.setdefault(int((r["t"] - start) // SLICE_S), []).append(r)
    for k, group in sorted(slices.items()):
        last = group[-1]
        cells = [f"{k * SLICE_S:.0f}", f"{np.nanmean([g['visible'] for g in group]):.2f}"]
        for v in VARIANTS:
            s = last[v]
            right = np.mean([g[v]["right"] for g in group])
            cells += [s["state"], f"{right:.2f}", str(s["short"]), str(s["long"]), str(s["long_whole"]),
                      str(s["replay_whole"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag", type=Path)
    parser.add_argument("--seed", type=int, default=100, help="pipeline seed (the bag's evaluation seed)")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    text = markdown(probe(args.bag, args.seed), args.bag)
    print(text)
    if args.out:
        write_text_atomic(args.out, text)


if __name__ == "__main__":
    main()
