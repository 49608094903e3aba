"""Why did the Re-ID take that person? Each person's descriptor against the target's.

    .venv/bin/python -m experiments.reid_probe corridor1 --seeds 0 1 2 [--variant WIDTH_GRR] [--write FILE]

Runs one closed-loop episode per seed (written to ``--out``/SCENE_SEED) and, on every delivered frame,
describes each person whose true box is at least ``--min-unoccluded`` unoccluded with
the variant's own descriptor (the crop of the ground-truth box, so every person is
described whether or not the pipeline tracks them). At the first loss of the target
(TRACKING -> REID) it takes her descriptors of the ``--window`` seconds before she was
last seen as the reference and prints, per person: the resolved clothes, the mean and highest cosine
similarity of their descriptors in the ``--window`` seconds after the loss to the
reference and to their own before it, and the classifier's scores of the track on
their box in that time (matched by IoU >= 0.5), and who the Re-ID took next.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mpf.logio import write_text_atomic
from mpf.perception.features import make_feature_extractor
from mpf.tracker.geometry import iou_matrix
from mpf.variants import variant_config
from sim.episode import run_episode
from sim.runner import Observer
from sim.world import World


class DescriptorProbe(Observer):
    """Per delivered frame: (t, person index, descriptor) of every person in view, and
    (t, state, target person, {person index: score})."""

    def __init__(self, world: World, extractor, min_unoccluded: float):
        self.world, self.extractor, self.min_unoccluded = world, extractor, min_unoccluded
        self.views: list[tuple[float, int, np.ndarray]] = []
        self.frames: list[tuple[float, str, int | None, dict[int, float]]] = []

    def on_frame(self, delivery, command, output) -> None:
        if output is None or output.reid is None:
            return
        frame, capture = delivery
        t = self.world.time
        seen = [(k, v.box) for k, v in enumerate(capture.truth.views)
                if v.box is not None and v.unoccluded_fraction >= self.min_unoccluded]
        if seen:
            rows = self.extractor.extract(frame.image, np.array([b for _, b in seen], dtype=float))
            self.views += [(t, k, row) for (k, _), row in zip(seen, rows)]
        boxed = [k for k, v in enumerate(capture.truth.views) if v.box is not None]
        overlap = iou_matrix(np.array([t.box for t in output.tracks]),
                             np.array([capture.truth.views[k].box for k in boxed]))
        owner = {t.id: boxed[int(row.argmax())] for t, row in zip(output.tracks, overlap)
                 if row.size and row.max() >= 0.5}
        scores = {owner[i]: s for i, s in output.reid.scores.items() if i in owner}
        target = owner.get(output.reid.target_id)
        self.frames.append((t, output.reid.state.value, target, scores))


def colour(value) -> str:
    return value if isinstance(value, str) else "(" + ", ".join(f"{c:.2f}" for c in value) + ")"


def report(probe: DescriptorProbe, appearances: dict, window: float) -> str:
    """Markdown account of the first loss of the target."""
    names, target = probe.world.names, probe.world.target_index
    states = [f[1] for f in probe.frames]
    loss = next((i for i in range(1, len(states)) if states[i - 1] == "TRACKING" and states[i] == "REID"), None)
    if loss is None:
        return "The target was never lost (no TRACKING -> REID).\n"
    t_loss = probe.frames[loss][0]
    if not probe.views:
        return f"The target was lost at {t_loss:.2f} s; nobody was in view.\n"
    taken = next(((f[0], f[2]) for f in probe.frames[loss:] if f[1] == "TRACKING"), None)
    taken_text = ("nobody" if taken is None else
                  f"{names[taken[1]] if taken[1] is not None else 'an unmatched track'} at {taken[0]:.2f} s")
    dim = len(probe.views[0][2])

    def rows(person: int, start: float, end: float) -> np.ndarray:
        return np.array([d for t, k, d in probe.views if k == person and start <= t < end]).reshape(-1, dim)
    last_seen = max((t for t, k, _ in probe.views if k == target and t < t_loss), default=t_loss)
    reference = rows(target, last_seen - window, t_loss)
    lines = [f"Target `{names[target]}` lost at {t_loss:.2f} s; the Re-ID then took {taken_text}. "
             f"Reference: her {len(reference)} descriptors of the {window:g} s before she was last "
             f"seen ({last_seen:.2f} s).", "",
             "| person | top, pattern, pattern colour | trousers | hair | after: cosine to her (mean / max) "
             "| after: cosine to own before | scores after (min / max) |", "|---|---|---|---|---|---|---|"]
    for person, name in enumerate(names):
        a = appearances[name]
        after, before = rows(person, t_loss, t_loss + window), rows(person, 0.0, t_loss)
        sims = after @ reference.T if len(after) and len(reference) else np.zeros((0, 0))
        own = after @ before.T if len(after) and len(before) else np.zeros((0, 0))
        scores = [f[3][person] for f in probe.frames if t_loss <= f[0] < t_loss + window and person in f[3]]
        lines.append(
            f"| {name}{' (target)' if person == target else ''} | {colour(a.top)}, {a.top_pattern}, "
            f"{colour(a.pattern_colour)} | {colour(a.bottom)} | {colour(a.hair_colour)} | "
            + (f"{sims.mean():.3f} / {sims.max():.3f}" if sims.size else "not in view") + " | "
            + (f"{own.mean():.3f}" if own.size else "") + " | "
            + (f"{min(scores):.2f} / {max(scores):.2f}" if scores else "") + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--variant", default="WIDTH_GRR")
    ap.add_argument("--seconds", type=float, default=None)
    ap.add_argument("--window", type=float, default=2.0, help="seconds before and after the loss")
    ap.add_argument("--min-unoccluded", type=float, default=0.3)
    ap.add_argument("--out", type=Path, default=Path("runs/reid_probe"), help="folder of the episodes")
    ap.add_argument("--write", type=Path, default=None, help="also write the account to this markdown file")
    args = ap.parse_args()
    cfg = variant_config(args.variant)
    extractor = make_feature_extractor(cfg.features)
    command = " ".join(["python -m experiments.reid_probe", args.scenario, "--seeds", *map(str, args.seeds),
                        "--variant", args.variant])
    parts = [f"Regenerate: `.venv/bin/{command}`\n"]
    for seed in args.seeds:
        probes: list[DescriptorProbe] = []

        def watch(world: World) -> DescriptorProbe:
            probes.append(DescriptorProbe(world, extractor, args.min_unoccluded))
            return probes[-1]

        run_episode(args.scenario, args.out / f"{args.scenario}_{seed}", args.seconds, seed, pipeline=cfg,
                    pipeline_name=args.variant, overwrite=True, progress=False, watch=watch)
        parts.append(f"`{args.scenario}` seed {seed}, {args.variant}, descriptor `{cfg.features.kind}`: "
                     + report(probes[0], probes[0].world.appearances, args.window))
    text = "\n".join(parts)
    print(text)
    if args.write:
        write_text_atomic(args.write, text)


if __name__ == "__main__":
    main()
