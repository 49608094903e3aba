"""The paper's results regenerated in simulation from recorded bags.

    .venv/bin/python -m experiments.paper_results record     # bags into runs/bags/ (reused)
    .venv/bin/python -m experiments.paper_results evaluate   # mpf evaluate of each bag (reused)
    .venv/bin/python -m experiments.paper_results write      # tables, plots, findings
    .venv/bin/python -m experiments.paper_results all [--seeds 100 101] [--watch MIN]

Every step is idempotent: a bag is named after its scene, seed and a digest of the scene
file (runs/bags/SCENE-sSEED-DIGEST.bag), so an existing bag is reused and an edited scene
is recorded again; an evaluation (runs/paper/eval/<bag name>/) is reused when it holds
the expected variants. The outputs (experiments/results/paper/) use each scene's
evaluation of its current file, else the newest of an older version (marked in findings.md).

Pixel thresholds: the paper's images are 1280x720, the simulator's 640x360. Precision is
reported at 50 px of our images (P@50px) and at the paper's 50 px scaled to the evaluated
image width (P@25px at 640 px, metrics.json's ``paper_threshold_px``); the precision
verdicts use the scaled one. AP (mean precision over 1..100 px) is not scaled: the paper
does not define its AP's threshold range.

Seeds: the reported tables use only EVAL_SEEDS (100, 101). Nothing is tuned on them:
`mpf tune` tunes on seeds 0..K-1 (K <= 100) and holds out 1000.., and the regression suites
(sim/regress/data/suites.yaml) run seeds 0..2.
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from mpf.evaluation.distance import distance_bins
from mpf.evaluation.precision import AT_PX, PAPER_IMAGE_SIZE, THRESHOLDS_PX, paper_threshold
from mpf.evaluation.report import P50_KEY, PAPER_KEY
from mpf.logio import write_text_atomic

PAPER_SCENES = ("corridor1", "corridor2", "lab_corridor", "room")
"""Analogues of the paper's custom-dataset sequences (the Re-ID table)."""
ICVS_SCENES = ("corridor_corners", "multi_crossings", "same_clothes", "clothes_change",
               "illumination_change", "crowd")
"""ICVS-2017-style scenarios (precision at 50 px)."""
CLOSE_RANGE = "close_range"
DISTANCE_SCENE = "distance_sweep"
LONG_TERM = "long_term"
"""The long-term sample scene (close following with only the legs in view beside trouser
look-alikes, an occlusion of 5 s or more, whole-body reappearance); not a paper analogue."""
SCENES = (DISTANCE_SCENE, CLOSE_RANGE, "corridor1", "room", LONG_TERM, "same_clothes", "corridor_corners",
          "multi_crossings", "clothes_change", "illumination_change", "crowd", "corridor2", "lab_corridor")
"""Every scene, in the order they are recorded and evaluated (the findings' scenes first)."""
assert sorted(SCENES) == sorted((DISTANCE_SCENE, CLOSE_RANGE, LONG_TERM) + PAPER_SCENES + ICVS_SCENES)

REID_VARIANTS = ("CCF_16", "CCF_32", "CCF_64", "CCF_128",
                 "GRR_ST_16", "GRR_ST_32", "GRR_ST_64", "GRR_ST_128", "GRR_SLT_64")
SYSTEM_VARIANTS = ("HEIGHT_CCF", "WIDTH_CCF", "WIDTH_GRR")
DISTANCE_VARIANTS = ("WIDTH_GRR", "HEIGHT_CCF")
EVAL_SEEDS = (100, 101)
"""Evaluation seeds (bag recording and pipeline draws); tuning and regression never use them."""

PAPER_AP = {  # the paper's custom-dataset average precision (%), per sequence in PAPER_SCENES order
    "CCF_16": (55.0, 89.0, 32.6, 32.7), "CCF_32": (53.4, 80.6, 90.5, 32.6),
    "CCF_64": (41.2, 39.7, 83.0, 33.0), "CCF_128": (53.9, 49.9, 84.4, 34.5),
    "GRR_ST_16": (61.4, 32.3, 89.7, 97.0), "GRR_ST_32": (61.4, 37.7, 90.6, 97.2),
    "GRR_ST_64": (61.4, 98.3, 90.6, 97.2), "GRR_ST_128": (61.0, 98.4, 92.7, 35.4),
    "GRR_SLT_64": (99.3, 95.6, 92.8, 97.2)}
PAPER_P50 = {"WIDTH_GRR": 97.3, "WIDTH_CCF": 96.2, "HEIGHT_CCF": 92.0}
"""The paper's precision (%) at 50 px on the ICVS 2017 dataset."""
PAPER_RANGE_M = 7
"""The paper's distance-accuracy set spans 0.5-7 m: frames at 7 m or more are left out of its verdict."""
REAL_WIDTH_M = 0.55
"""The width model's body width (mpf.tracker.width_model default), for the implied-width figures."""
CAMERA_HEIGHT_M, HALF_VFOV_DEG = 0.88, 21.4
"""The simulated D435i's height above the floor (m) and half vertical field of view (deg, 640x360, fy 458)."""
FEET_VISIBLE_M = CAMERA_HEIGHT_M / math.tan(math.radians(HALF_VFOV_DEG))
"""Nearest distance (m) at which a standing person's feet are in view."""
MARGIN = 5.0
"""Percentage points by which one method must beat another for a finding to count."""
LONG_TERM_MARGIN = 10.0
"""AP points (%) by which GRR_SLT_64 must beat GRR_ST_64 on LONG_TERM."""
KEYS = (P50_KEY, PAPER_KEY, "average_precision")
"""The per-variant figures the tables show, in column order."""

BAG_DIR = Path("runs/bags")
EVAL_DIR = Path("runs/paper/eval")
OUT_DIR = Path("experiments/results/paper")
SETTLE_S = 120.0
"""A scene file edited less than this long ago (s) is not recorded yet (it may be mid-edit)."""


def variants_for(scene: str) -> tuple[str, ...]:
    """The variants evaluated on ``scene``."""
    if scene in PAPER_SCENES or scene == LONG_TERM:
        return REID_VARIANTS
    return DISTANCE_VARIANTS if scene == DISTANCE_SCENE else SYSTEM_VARIANTS


# ---------------------------------------------------------------- bags and evaluations

def scene_digest(scene: str) -> str | None:
    """First 8 hex digits of the scene file's SHA-256, or None if there is no such file."""
    from sim.scenario import SCENES_DIR

    path = SCENES_DIR / f"{scene}.yaml"
    return hashlib.sha256(path.read_bytes()).hexdigest()[:8] if path.is_file() else None


def bag_path(scene: str, seed: int, digest: str) -> Path:
    return BAG_DIR / f"{scene}-s{seed}-{digest}.bag"


def current_bag(scene: str, seed: int) -> Path | None:
    """The bag of the scene file as it is now, if recorded."""
    digest = scene_digest(scene)
    path = None if digest is None else bag_path(scene, seed, digest)
    return path if path is not None and path.is_file() else None


def log(message: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {message}", flush=True)


def record_pending(scenes: tuple[str, ...], seeds: tuple[int, ...]) -> int:
    """Record every (scene, seed) without a current bag (seed-major, SCENES order);
    superseded bags of the same scene and seed are removed. Returns how many were made."""
    from sim.record import record_episode
    from sim.scenario import SCENES_DIR

    made = 0
    BAG_DIR.mkdir(parents=True, exist_ok=True)
    for seed in seeds:
        for scene in scenes:
            digest = scene_digest(scene)
            if digest is None or current_bag(scene, seed) is not None:
                continue
            age = time.time() - (SCENES_DIR / f"{scene}.yaml").stat().st_mtime
            if age < SETTLE_S:
                log(f"{scene}: edited {age:.0f} s ago, not recorded yet")
                continue
            out = bag_path(scene, seed, digest)
            log(f"recording {out}")
            try:
                s = record_episode(scene, out, seed=seed, progress=False)
            except Exception as exc:  # a scene being written may not load yet: skip it this round
                log(f"{scene} seed {seed}: recording failed: {type(exc).__name__}: {exc}")
                continue
            log(f"  {s['frames']} frames, {s['sim_seconds']:.1f} sim s, {s['bytes'] / 1e6:.1f} MB, "
                f"{s['wall_seconds']:.0f} s wall ({s['real_time_factor']}x)")
            for old in BAG_DIR.glob(f"{scene}-s{seed}-*.bag"):
                if old != out:
                    old.unlink()
            made += 1
    return made


def eval_dir(bag: Path) -> Path:
    return EVAL_DIR / bag.stem


def complete(folder: Path, variants: tuple[str, ...]) -> bool:
    """``folder`` holds an evaluation of exactly ``variants`` with their per-frame scores and
    the image size (older evaluations without it are redone)."""
    path = folder / "metrics.json"
    if not path.is_file():
        return False
    metrics = json.loads(path.read_text())
    return metrics.get("image_size") is not None and set(metrics["variants"]) == set(variants) and all(
        (folder / f"{v}.frames.csv").is_file() for v in variants)


def evaluated(bag: Path, variants: tuple[str, ...]) -> bool:
    return complete(eval_dir(bag), variants)


def latest_evaluation(scene: str, seed: int) -> tuple[Path, bool] | None:
    """The evaluation of the scene file as it is now, else the newest of an older version
    of it (flag False), else None."""
    bag = current_bag(scene, seed)
    if bag is not None and evaluated(bag, variants_for(scene)):
        return eval_dir(bag), True
    older = sorted((d for d in EVAL_DIR.glob(f"{scene}-s{seed}-*") if complete(d, variants_for(scene))),
                   key=lambda d: (d / "metrics.json").stat().st_mtime)
    return (older[-1], False) if older else None


def evaluate_pending(scenes: tuple[str, ...], seeds: tuple[int, ...]) -> int:
    """`mpf evaluate` (recorded detections, pipeline seed = bag seed) of every current bag
    not evaluated yet. Returns how many were run."""
    from mpf.evaluation.report import table
    from mpf.evaluation.session import replay_bag

    done = 0
    for seed in seeds:
        for scene in scenes:
            bag = current_bag(scene, seed)
            if bag is None or evaluated(bag, variants_for(scene)):
                continue
            log(f"evaluating {bag} with {' '.join(variants_for(scene))}")
            start = time.perf_counter()
            try:
                summary = replay_bag(bag, list(variants_for(scene)), eval_dir(bag), "recorded",
                                     require_truth=True, seed=seed, progress=False)
            except Exception as exc:  # reported, and tried again on the next round
                log(f"{bag}: evaluation failed: {type(exc).__name__}: {exc}")
                continue
            log(f"  {time.perf_counter() - start:.0f} s wall\n{table(summary)}")
            done += 1
    return done


# ---------------------------------------------------------------- loading results

@dataclass
class SceneResult:
    """The evaluations of one scene: metrics.json per seed, and per variant the
    per-frame rows (FRAME_COLUMNS of mpf.evaluation.report) of all seeds."""

    metrics: dict[int, dict] = field(default_factory=dict)
    frames: dict[str, list[dict]] = field(default_factory=dict)
    older: set[int] = field(default_factory=set)
    """Seeds whose evaluation is of an older version of the scene file."""

    def values(self, variant: str, key: str) -> list[float]:
        """``key`` of ``variant`` per seed, as % (seeds without it left out)."""
        out = []
        for m in self.metrics.values():
            v = m["variants"].get(variant, {}).get(key)
            if v is not None:
                out.append(100 * v)
        return out

    def mean(self, variant: str, key: str) -> float | None:
        v = self.values(variant, key)
        return float(np.mean(v)) if v else None

    def curve(self, variant: str) -> np.ndarray | None:
        """Mean precision curve (fractions) over seeds."""
        curves = [m["variants"][variant]["precision_curve"] for m in self.metrics.values()
                  if m["variants"].get(variant, {}).get("precision_curve") is not None]
        return np.mean(curves, axis=0) if curves else None


def load_results(scenes: tuple[str, ...], seeds: tuple[int, ...]) -> dict[str, SceneResult]:
    """The latest evaluations of ``scenes`` (latest_evaluation; scenes without any left out)."""
    results: dict[str, SceneResult] = {}
    for scene in scenes:
        r = SceneResult()
        for seed in seeds:
            found = latest_evaluation(scene, seed)
            if found is None:
                continue
            folder, current = found
            if not current:
                r.older.add(seed)
            r.metrics[seed] = json.loads((folder / "metrics.json").read_text())
            for v in variants_for(scene):
                with (folder / f"{v}.frames.csv").open() as f:
                    r.frames.setdefault(v, []).extend(csv.DictReader(f))
        if r.metrics:
            results[scene] = r
    return results


OUTCOMES = {"ok": "o", "off": "x", "missed": "m", "false": "f"}
"""Frame outcomes at 50 px and their timeline letters: ok (within 50 px, or target out of
view and none reported), off (a box more than 50 px away), missed (target in view, none
reported), false (a target reported while the true one is out of view)."""


def outcome(row: dict) -> str:
    """The OUTCOMES key of one per-frame row."""
    err, in_view, reported = float(row["centre_error_px"]), row["in_view"] == "1", row["reported"] == "1"
    if in_view and reported:
        return "ok" if err <= AT_PX else "off"
    return "missed" if in_view else ("false" if reported else "ok")


def breakdown(rows: list[dict]) -> dict[str, int]:
    """How many frames had each outcome (and ``frames``, the total)."""
    out = {"frames": len(rows)} | {k: 0 for k in OUTCOMES}
    for r in rows:
        out[outcome(r)] += 1
    return out


def timeline(rows: list[dict], width: int = 60) -> str:
    """The outcomes as at most ``width`` letters (OUTCOMES), each the worst of its frames."""
    step = max(1, math.ceil(len(rows) / width))
    rank = ["ok", "off", "false", "missed"]
    return "".join(OUTCOMES[max((outcome(r) for r in rows[i:i + step]), key=rank.index)]
                   for i in range(0, len(rows), step))


def distance_errors(rows: list[dict]) -> dict[int, list[float]]:
    """abs error (m) per 1 m bin of the true distance, from per-frame rows."""
    return distance_bins([(float(r["true_m"]), float(r["estimated_m"])) for r in rows if r["true_m"]])


def diagnose(scene: str, seed: int, variant: str) -> dict[str, tuple[int, float, float]]:
    """Per frame outcome of ``variant`` (OUTCOMES) over the frames with the target in view:
    (frames, median visible fraction of the target, share of them where a recorded
    detection overlaps her visible box with IoU >= 0.5). Reads the evaluated bag."""
    from mpf.backends.bag import BagFile, BagFrames
    from mpf.tracker.geometry import iou_matrix

    found = latest_evaluation(scene, seed)
    bag = None if found is None else BAG_DIR / f"{found[0].name}.bag"
    if bag is None or not bag.is_file():
        raise SystemExit(f"{scene} seed {seed}: no evaluated bag in {BAG_DIR}")
    rows = {int(r["seq"]): r for r in csv.DictReader((found[0] / f"{variant}.frames.csv").open())}
    seen: dict[str, list[tuple[float, bool]]] = {}
    with BagFile(bag) as b:
        for f in BagFrames(b):
            t, r = f.truth, rows.get(f.frame.seq)
            if t is None or r is None or t.target_box is None:
                continue
            dets = np.array([d.box for d in f.detections or []], float).reshape(-1, 4)
            hit = bool(len(dets)) and iou_matrix(t.target_box[None], dets)[0].max() >= 0.5
            seen.setdefault(outcome(r), []).append((float(t.visible_fraction[t.target]), hit))
    return {k: (len(v), float(np.median([x for x, _ in v])), float(np.mean([h for _, h in v])))
            for k, v in seen.items()}


# ---------------------------------------------------------------- tables

AP_NOTE = ("AP: mean precision over the thresholds 1..100 px of the simulated images, not scaled to the paper's "
           "image size (the paper does not say over which thresholds its AP is taken).")


def fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}"


def scene_mean(results: dict[str, SceneResult], scenes: list[str] | tuple[str, ...], variant: str, key: str) -> float:
    """Mean over ``scenes`` of ``variant``'s ``key`` (%, each scene's mean over seeds)."""
    return float(np.mean([results[s].mean(variant, key) for s in scenes]))


def image_sizes(results: dict[str, SceneResult], scenes: tuple[str, ...]) -> list[tuple[int, int]]:
    """The distinct (width, height) px of the images of ``scenes``' evaluations."""
    return sorted({tuple(m["image_size"]) for s in scenes if s in results for m in results[s].metrics.values()})


def scaled_px(results: dict[str, SceneResult], scenes: tuple[str, ...]) -> str:
    """The paper's 50 px scaled to the image width of ``scenes``' evaluations, as a label (px:
    "25" at 640 px wide, "25/33.1" when the widths differ, "?" without any)."""
    return "/".join(f"{paper_threshold(w):g}" for w, _ in image_sizes(results, scenes)) or "?"


def heads(results: dict[str, SceneResult], scenes: tuple[str, ...]) -> list[str]:
    """Column headings of the KEYS figures."""
    w, h = PAPER_IMAGE_SIZE
    return [f"P@{AT_PX}px", f"P@{scaled_px(results, scenes)}px (= paper's {AT_PX} px at {w}x{h})", "AP"]


def precision_note(results: dict[str, SceneResult], scenes: tuple[str, ...]) -> str:
    """Caption sentence: what the two precision columns of ``scenes`` are."""
    w, h = PAPER_IMAGE_SIZE
    sizes = "/".join(f"{a}x{b}" for a, b in image_sizes(results, scenes)) or "-"
    return (f"P@{AT_PX}px: precision at {AT_PX} px of the simulated {sizes} images; P@{scaled_px(results, scenes)}px: "
            f"at the paper's {AT_PX} px on its {w}x{h} images scaled to the simulated image width ({AT_PX} px x "
            f"width / {w}), the threshold to compare with the paper.")


def seeds_note(results: dict[str, SceneResult], scenes: tuple[str, ...]) -> str:
    """Which seeds the figures of ``scenes`` come from (per scene when they differ)."""
    have = {sc: sorted(results[sc].metrics) for sc in scenes if sc in results}
    used = sorted({s for v in have.values() for s in v})
    note = f"seed{'s' if len(used) > 1 else ''} {', '.join(map(str, used)) or 'none'}"
    if len(used) > 1:
        note += ", mean over seeds"
        if any(v != used for v in have.values()):
            note += " (per scene: " + "; ".join(f"{sc} {', '.join(map(str, v))}" for sc, v in have.items()) + ")"
    return note


def spearman(a: list[float] | tuple[float, ...], b: list[float] | tuple[float, ...]) -> float | None:
    """Spearman's rank correlation of two paired sequences (ties get their average rank);
    None with fewer than 3 pairs or a constant sequence."""
    if len(a) < 3 or len(set(a)) < 2 or len(set(b)) < 2:
        return None
    return float(spearmanr(a, b).statistic)


def paper_correlation(results: dict[str, SceneResult]) -> tuple[float | None, int]:
    """Spearman's rho between the simulated AP (mean over seeds) and PAPER_AP over the cells
    (REID_VARIANTS x PAPER_SCENES) that are simulated, and how many cells those are."""
    pairs = [(results[s].mean(v, "average_precision"), PAPER_AP[v][i]) for v in REID_VARIANTS
             for i, s in enumerate(PAPER_SCENES) if s in results]
    sim, paper = zip(*[p for p in pairs if p[0] is not None]) if pairs else ((), ())
    return spearman(sim, paper), len(sim)


def correlation_text(results: dict[str, SceneResult]) -> str:
    """One sentence: the rank correlation of the simulated AP table with the paper's."""
    rho, n = paper_correlation(results)
    total = len(REID_VARIANTS) * len(PAPER_SCENES)
    return (f"Spearman rank correlation between the simulated and the paper's AP over the (Re-ID variant, paper "
            f"scene) cells: {'-' if rho is None else f'{rho:.2f}'} over {n} of {total} cells"
            + ("" if n == total else " (the others not recorded yet)")
            + f"; `{LONG_TERM}` is not a paper scene and is left out.")


def reid_table(results: dict[str, SceneResult]) -> str:
    """Markdown: average precision (%) per variant and paper analogue, sim next to paper."""
    head = "| method | " + " | ".join(f"{s} sim | paper" for s in PAPER_SCENES) + " | mean sim | mean paper |"
    lines = ["Average precision (%) of the Re-ID variants on the paper analogues, open-loop on the recorded "
             f"bags ({seeds_note(results, PAPER_SCENES)}); `-` = scene not recorded yet. {AP_NOTE}", "",
             head, "|---|" + "---:|---:|" * (len(PAPER_SCENES) + 1)]
    for v in REID_VARIANTS:
        sim = [results[s].mean(v, "average_precision") if s in results else None for s in PAPER_SCENES]
        have = [x for x in sim if x is not None]
        paper = PAPER_AP[v]
        cells = [f"{fmt(a)} | {b:.1f}" for a, b in zip(sim, paper)]
        mean_paper = np.mean([b for a, b in zip(sim, paper) if a is not None]) if have else None
        lines.append(f"| {v} | " + " | ".join(cells) + f" | {fmt(np.mean(have) if have else None)} | "
                     f"{fmt(mean_paper)} |")
    return "\n".join(lines) + ("\n\nmean paper = the paper's mean over the same recorded scenes.\n\n"
                               f"{correlation_text(results)}\n")


def icvs_table(results: dict[str, SceneResult]) -> str:
    """Markdown: the KEYS figures (%) of the three systems per ICVS-style scene, their mean,
    the paper's ICVS figures, and close_range apart."""
    scenes = ICVS_SCENES + (CLOSE_RANGE,)
    head = "| scene | " + " | ".join(f"{v} {h}" for v in SYSTEM_VARIANTS for h in heads(results, scenes))
    head += " | frames |"
    lines = [f"Precision and average precision (%), open-loop on the recorded bags ({seeds_note(results, scenes)}). "
             f"{precision_note(results, scenes)} {AP_NOTE}", "", head,
             "|---|" + "---:|" * (len(KEYS) * len(SYSTEM_VARIANTS) + 1)]

    def line(name: str, values: list[float | None], frames: str = "") -> str:
        return f"| {name} | " + " | ".join(map(fmt, values)) + f" | {frames} |"

    def scene_line(name: str, r: SceneResult) -> str:
        return line(name, [r.mean(v, k) for v in SYSTEM_VARIANTS for k in KEYS],
                    str(sum(m["frames"] for m in r.metrics.values())))
    icvs = [s for s in ICVS_SCENES if s in results]
    lines += [scene_line(s, results[s]) for s in icvs]
    if icvs:
        lines.append(line("**mean (ICVS-style)**", [scene_mean(results, icvs, v, k) for v in SYSTEM_VARIANTS
                                                    for k in KEYS]))
    lines.append(line(f"paper (ICVS 2017, 11 sequences; {AT_PX} px at {PAPER_IMAGE_SIZE[0]}x{PAPER_IMAGE_SIZE[1]})",
                      [PAPER_P50[v] if k == PAPER_KEY else None for v in SYSTEM_VARIANTS for k in KEYS]))
    if CLOSE_RANGE in results:
        lines.append(scene_line(f"{CLOSE_RANGE} (not ICVS; the close-range case)", results[CLOSE_RANGE]))
    missing = [s for s in ICVS_SCENES if s not in results]
    if missing:
        lines += ["", f"Not recorded yet: {', '.join(missing)}."]
    return "\n".join(lines) + "\n"


def long_term_table(results: dict[str, SceneResult]) -> str:
    """Markdown: the KEYS figures (%) of the Re-ID variants on LONG_TERM."""
    r, scenes = results.get(LONG_TERM), (LONG_TERM,)
    lines = [f"The Re-ID variants on `{LONG_TERM}` (long-term samples; not a paper scene), open-loop on the recorded "
             f"bags ({seeds_note(results, scenes)}). {precision_note(results, scenes)} {AP_NOTE}", "",
             "| method | " + " | ".join(heads(results, scenes)) + " |", "|---|" + "---:|" * len(KEYS)]
    lines += [f"| {v} | " + " | ".join(fmt(r and r.mean(v, k)) for k in KEYS) + " |" for v in REID_VARIANTS]
    if r is None:
        lines += ["", f"Not recorded yet (sim/scenes/{LONG_TERM}.yaml)."]
    return "\n".join(lines) + "\n"


def distance_table(errors: dict[str, dict[int, list[float]]], seeds: str) -> str:
    """Markdown: frames, median, mean and max error (m) per 1 m bin, per variant."""
    lines = [f"Distance error (m) per 1 m bin of the true distance on `{DISTANCE_SCENE}` ({seeds}); only frames "
             "whose reported target is the true target. Paper: total error below 0.5 m, mean about 0.35 m at "
             "0.5-1 m.", "", "| variant | true distance | frames | median (m) | mean (m) | max (m) |",
             "|---|---|---:|---:|---:|---:|"]
    for v, bins in errors.items():
        lines += [f"| {v} | {b}-{b + 1} m | {len(e)} | {np.median(e):.3f} | {np.mean(e):.3f} | {np.max(e):.3f} |"
                  for b, e in sorted(bins.items())]
        if not bins:
            lines.append(f"| {v} | - | 0 | - | - | - |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- plots

def _figure(*args, **kwargs):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    return plt, *plt.subplots(*args, **kwargs)


def _save(plt, fig, path: Path) -> None:
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.tight_layout()
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)


def plot_curves(path: Path, results: dict[str, SceneResult]) -> None:
    """Precision (%) against threshold (px) of the three systems (mean over seeds; legend:
    P@50; dashed line: the paper's 50 px scaled to the image width): a panel with the mean
    over the ICVS-style scenes, one per scene, close_range."""
    icvs = [s for s in ICVS_SCENES if s in results]
    panels = {s: {v: results[s].curve(v) for v in SYSTEM_VARIANTS} for s in icvs + [CLOSE_RANGE] if s in results}
    if icvs:
        panels = {"mean (ICVS-style)": {v: np.mean([results[s].curve(v) for s in icvs], axis=0)
                                        for v in SYSTEM_VARIANTS}} | panels
    scaled = [paper_threshold(w) for w, _ in image_sizes(results, ICVS_SCENES + (CLOSE_RANGE,))]
    cols = 3
    rows = max(1, math.ceil(len(panels) / cols))
    plt, fig, axes = _figure(rows, cols, figsize=(4 * cols, 3.2 * rows), dpi=90, squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.axis("off")
    for ax, (title, curves) in zip(axes.flat, panels.items()):
        for v, c in curves.items():
            if c is not None:
                ax.plot(THRESHOLDS_PX, 100 * c, label=f"{v} ({100 * c[AT_PX]:.1f})")
        ax.axvline(AT_PX, color="grey", lw=0.8, ls=":")
        for t in scaled:
            ax.axvline(t, color="grey", lw=0.8, ls="--")
        ax.set(title=title, xlim=(0, 100), ylim=(0, 101), xlabel="threshold (px)", ylabel="precision (%)")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=7, title_fontsize=7,
                  title=f"(P@{AT_PX}px); dashed: the paper's {AT_PX} px")
    _save(plt, fig, path)


def plot_bars(path: Path, results: dict[str, SceneResult]) -> None:
    """Precision (%) of the three systems per scene, their ICVS-style mean and close_range:
    at 50 px (top) and at the paper's 50 px scaled to the image width (bottom, beside the
    paper's ICVS figures)."""
    icvs = [s for s in ICVS_SCENES if s in results]
    head = icvs + (["mean"] if icvs else [])
    tail = [CLOSE_RANGE] if CLOSE_RANGE in results else []
    w, h = PAPER_IMAGE_SIZE
    panels = [(P50_KEY, head + tail, f"at {AT_PX} px"), (PAPER_KEY, head + ["paper"] + tail,
              f"at {scaled_px(results, ICVS_SCENES + (CLOSE_RANGE,))} px (= paper's {AT_PX} px at {w}x{h})")]

    def value(group: str, v: str, key: str) -> float:
        if group == "paper":
            return PAPER_P50[v]
        if group == "mean":
            return scene_mean(results, icvs, v, key)
        return results[group].mean(v, key) or 0.0
    plt, fig, axes = _figure(2, 1, figsize=(max(6, 1.3 * len(panels[1][1])), 7), dpi=90)
    width = 0.8 / len(SYSTEM_VARIANTS)
    labels = {"mean": "mean (ICVS-style)", "paper": "paper (ICVS 2017)"}
    for ax, (key, groups, title) in zip(axes, panels):
        x = np.arange(len(groups))
        for i, v in enumerate(SYSTEM_VARIANTS):
            bars = ax.bar(x + (i - 1) * width, [value(g, v, key) for g in groups], width, label=v)
            ax.bar_label(bars, fmt="%.0f", fontsize=6)
        ax.set_xticks(x, [labels.get(g, g) for g in groups], rotation=25, ha="right", fontsize=8)
        ax.set(ylabel="precision (%)", ylim=(0, 105), title=title)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.1), ncol=len(SYSTEM_VARIANTS),
                   frameon=False)
    _save(plt, fig, path)


def plot_boxes(path: Path, errors: dict[str, dict[int, list[float]]]) -> None:
    """Box plot of the distance error (m) per 1 m bin, one box per variant and bin."""
    bins = sorted({b for e in errors.values() for b in e})
    plt, fig, ax = _figure(figsize=(8, 4), dpi=90)
    width = 0.8 / max(1, len(errors))
    for i, (v, e) in enumerate(errors.items()):
        have = [b for b in bins if b in e]
        if have:
            pos = np.array([bins.index(b) for b in have]) + (i - (len(errors) - 1) / 2) * width
            bp = ax.boxplot([e[b] for b in have], positions=pos, widths=0.9 * width, patch_artist=True,
                            showfliers=False, medianprops=dict(color="black"))
            for patch in bp["boxes"]:
                patch.set_facecolor(f"C{i}")
            ax.plot([], [], color=f"C{i}", lw=6, label=v)
    ax.axhline(0.5, color="grey", lw=0.8, ls=":")
    ax.set_xticks(range(len(bins)), [f"{b}-{b + 1}" for b in bins])
    ax.set(xlabel="true distance (m)", ylabel="abs distance error (m)", ylim=(0, None),
           title=f"{DISTANCE_SCENE}: distance error per 1 m bin (whiskers 1.5 IQR, no fliers)")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    _save(plt, fig, path)


# ---------------------------------------------------------------- findings

def verdict(ok: bool | None) -> str:
    return "not measured yet" if ok is None else ("**reproduces**" if ok else "**does not reproduce**")


def overall(oks: list[bool]) -> str:
    """One verdict over several scenes: reproduces on all, partly, or on none."""
    return verdict(all(oks)) if all(oks) or not any(oks) else "**partly reproduces**"


def outcome_text(results: dict[str, SceneResult], scene: str, variant: str) -> str:
    rows = results[scene].frames.get(variant, [])
    if not rows:
        return f"{variant} on {scene}: no per-frame results"
    b, n = breakdown(rows), len(rows)
    return (f"{variant} on {scene}: of {n} frames {100 * b['ok'] / n:.0f} % right, {100 * b['off'] / n:.0f} % a box "
            f"> {AT_PX} px off, {100 * b['missed'] / n:.0f} % target in view but none reported, "
            f"{100 * b['false'] / n:.0f} % a target reported while she is out of view; timeline `{timeline(rows)}`")


def quote(results: dict[str, SceneResult], scenes: list[str] | tuple[str, ...], variants: tuple[str, ...]) -> str:
    """Precision (%) of ``variants`` at the paper's 50 px scaled, then at 50 px (mean over ``scenes``)."""
    def part(key: str) -> str:
        return ", ".join(f"{v} {scene_mean(results, scenes, v, key):.1f} %" for v in variants)
    return (f"precision at the paper's {AT_PX} px (P@{scaled_px(results, tuple(scenes))}px here) {part(PAPER_KEY)}; "
            f"P@{AT_PX}px {part(P50_KEY)}")


def findings(results: dict[str, SceneResult]) -> str:
    """The paper's findings, each with a verdict, the figures and the frame outcomes."""
    key = PAPER_KEY
    lines = ["# Which of the paper's findings reproduce in simulation", "",
             f"Open-loop `mpf evaluate` on bags recorded with `mpf record` (oracle follower), "
             f"{seeds_note(results, SCENES)}; only evaluation seeds {', '.join(map(str, EVAL_SEEDS))} are used "
             "(tuning uses 0..99 and 1000..; regression 0..2). A method "
             f"'beats' another when it is at least {MARGIN:.0f} percentage points better. Precision verdicts use "
             f"the paper's {AT_PX} px (on its {'x'.join(map(str, PAPER_IMAGE_SIZE))} images) scaled to the "
             f"simulated image width, P@{scaled_px(results, SCENES)}px, with P@{AT_PX}px beside; AP is over "
             f"1..100 px, not scaled. Frame outcomes are at {AT_PX} px (not scaled); a timeline has one letter per "
             "slice of the frames, the worst outcome in it: o right, x a box more than 50 px off, f a target "
             "reported while she is out of view, m target in view but none reported.", "",
             "Bags (scene-seed-digest of the scene file; * = an older version of the scene file than the one in "
             "sim/scenes/ now): " + ", ".join(
                 f"`{m['bag'].rsplit('/', 1)[-1].removesuffix('.bag')}`" + ("*" if seed in r.older else "")
                 for r in results.values() for seed, m in r.metrics.items()) + ".", ""]

    lines += ["## 1. Width-based tracking beats height-based tracking at close range", ""]
    if CLOSE_RANGE in results:
        r = results[CLOSE_RANGE]
        w, c, h = (r.mean(v, key) for v in ("WIDTH_GRR", "WIDTH_CCF", "HEIGHT_CCF"))
        ok = w - h >= MARGIN and c - h >= MARGIN
        lines += [f"{verdict(ok)} on `{CLOSE_RANGE}`: "
                  f"{quote(results, (CLOSE_RANGE,), ('WIDTH_GRR', 'WIDTH_CCF', 'HEIGHT_CCF'))}.", "",
                  f"- {outcome_text(results, CLOSE_RANGE, 'HEIGHT_CCF')}.",
                  f"- {outcome_text(results, CLOSE_RANGE, 'WIDTH_GRR')}."]
    else:
        lines.append(verdict(None) + f" (`{CLOSE_RANGE}` not evaluated).")
    lines += ["", "## 2. Long-term samples help under long occlusions", ""]
    long_scenes = [s for s in ("corridor1", "room") if s in results]
    if long_scenes:
        ap = {s: (results[s].mean("GRR_SLT_64", "average_precision"), results[s].mean("GRR_ST_64", "average_precision"))
              for s in long_scenes}
        gains = {s: slt - st for s, (slt, st) in ap.items()}
        lines.append(f"{overall([g >= MARGIN for g in gains.values()])} on the scenes with two long-term occlusions: "
                     + "; ".join(f"`{s}` AP GRR_SLT_64 {ap[s][0]:.1f} % vs GRR_ST_64 {ap[s][1]:.1f} % ({gains[s]:+.1f})"
                                 for s in long_scenes)
            + " (paper: corridor1 99.3 vs 61.4, room 97.2 vs 97.2).")
        lines += [""] + [f"- {outcome_text(results, s, v)}." for s in long_scenes for v in ("GRR_ST_64", "GRR_SLT_64")]
    else:
        lines.append(verdict(None) + " (corridor1 and room not evaluated).")

    lines += ["", "## 3. CCF fails when everyone looks alike", ""]
    alike = [s for s in ("room", "same_clothes") if s in results]
    if alike:
        parts, oks = [], []
        for s in alike:
            if s == "room":
                ccf = max(results[s].mean(v, "average_precision") for v in REID_VARIANTS if v.startswith("CCF"))
                grr = results[s].mean("GRR_SLT_64", "average_precision")
                parts.append(f"`room` AP best CCF_N {ccf:.1f} % vs GRR_SLT_64 {grr:.1f} % "
                             "(paper: at most 34.5 vs 97.2)")
            else:
                ccf = results[s].mean("WIDTH_CCF", key)
                grr = results[s].mean("WIDTH_GRR", key)
                parts.append(f"`same_clothes` {quote(results, (s,), ('WIDTH_CCF', 'WIDTH_GRR'))}")
            oks.append(grr - ccf >= MARGIN)
        lines.append(f"{overall(oks)}: " + "; ".join(parts) + ".")
        lines += [""] + [f"- {outcome_text(results, s, v)}." for s in alike for v in (
            ("CCF_64", "CCF_32", "GRR_SLT_64") if s == "room" else ("WIDTH_CCF", "WIDTH_GRR"))]
    else:
        lines.append(verdict(None) + " (room and same_clothes not evaluated).")

    lines += ["", "## 4. Distance error below 0.5 m over 0.5-7 m (mean about 0.35 m at 0.5-1 m)", ""]
    rows = results[DISTANCE_SCENE].frames.get("WIDTH_GRR", []) if DISTANCE_SCENE in results else []
    pairs = np.array([(float(r["true_m"]), float(r["estimated_m"])) for r in rows if r["true_m"]]).reshape(-1, 2)
    pairs = pairs[pairs[:, 0] < PAPER_RANGE_M]
    if len(pairs):
        true, est = pairs.T
        err = np.abs(est - true)
        bins = distance_bins(pairs.tolist())
        high = [f"{b}-{b + 1} m ({np.median(e):.2f})" for b, e in sorted(bins.items()) if np.median(e) >= 0.5]
        ok = bool(err.mean() < 0.5) and not high
        word = verdict(ok) if ok or err.mean() >= 0.5 else "**partly reproduces**"
        near = err[true < 1]
        lines.append(
            f"{word} for WIDTH_GRR on `{DISTANCE_SCENE}` (true distance 0.5-{PAPER_RANGE_M} m): mean error "
            f"{err.mean():.2f} m over {err.size} frames, median {np.median(err):.2f}, {100 * np.mean(err < 0.5):.0f} % "
            f"of frames below 0.5 m; bins whose median is 0.5 m or more: {', '.join(high) or 'none'}; 0-1 m bin mean "
            + (f"{near.mean():.2f} m over {near.size} frames (paper about 0.35)." if near.size else "- (no frame).")
            + " Per-bin box plot: distance_boxplot.png, table: distance_bins.md.")
        mid = (true >= 1)
        if mid.any():
            ratio = float(np.median(est[mid] / true[mid]))
            lines.append(f"\n- Bias: over 1-{PAPER_RANGE_M} m the median estimated/true distance is {ratio:.2f}, "
                         f"i.e. the boxes are those of a body {REAL_WIDTH_M / ratio:.2f} m wide where the width "
                         f"model assumes {REAL_WIDTH_M} m.")
        bad = (true < 1) & (err > 0.3)
        if bad.any():
            lines.append(f"- {bad.sum()} frames below 1 m have an error over 0.3 m (true {true[bad].mean():.2f} m, "
                         f"estimated {est[bad].mean():.2f} m on average): their boxes are those of a body "
                         f"{np.median(REAL_WIDTH_M * true[bad] / est[bad]):.2f} m wide, i.e. the target is seen "
                         f"side-on or obliquely, narrower than the assumed {REAL_WIDTH_M} m.")
    else:
        lines.append(verdict(None) + f" (`{DISTANCE_SCENE}` not evaluated).")

    lines += ["", f"## 5. Precision at the paper's {AT_PX} px on the ICVS-style scenes (paper: WIDTH_GRR 97.3 > "
              "WIDTH_CCF 96.2 > HEIGHT_CCF 92.0)", ""]
    icvs = [s for s in ICVS_SCENES if s in results]
    if icvs:
        means = {v: scene_mean(results, icvs, v, key) for v in SYSTEM_VARIANTS}
        order = sorted(means, key=means.get, reverse=True)
        ranked = order == ["WIDTH_GRR", "WIDTH_CCF", "HEIGHT_CCF"]
        close = {v: abs(means[v] - PAPER_P50[v]) < MARGIN for v in SYSTEM_VARIANTS}
        lines.append(
            f"The ranking {'reproduces' if ranked else 'does not reproduce'} ({' > '.join(order)}); the level "
            + ("reproduces for every system" if all(close.values()) else
               f"reproduces for {', '.join(v for v in SYSTEM_VARIANTS if close[v]) or 'none'} only")
            + f" (within {MARGIN:.0f} points of the paper). Mean over {', '.join(icvs)}: "
            + quote(results, icvs, SYSTEM_VARIANTS) + ". Tables: icvs_precision.md, plots: "
            "precision_curves.png, precision_50px.png.")
        spans = []
        for s in icvs:
            d = [float(r["true_m"]) for r in results[s].frames.get("WIDTH_GRR", []) if r["true_m"]]
            if d:
                spans.append(f"{s} {np.min(d):.1f}-{np.max(d):.1f} m (median {np.median(d):.1f})")
        if spans:
            lines += ["", "True target distance while WIDTH_GRR holds her: " + "; ".join(spans) + f". The feet are "
                      f"out of view closer than about {FEET_VISIBLE_M:.1f} m (camera {CAMERA_HEIGHT_M} m high, half "
                      f"vertical field of view {HALF_VFOV_DEG} deg): HEIGHT_CCF needs them to start a track."]
        lines += [""] + [f"- {outcome_text(results, s, v)}." for s in icvs for v in SYSTEM_VARIANTS]
    else:
        lines.append(verdict(None) + " (no ICVS-style scene evaluated).")

    lines += ["", f"## 6. Long-term samples: GRR_SLT_64 beats GRR_ST_64 by at least {LONG_TERM_MARGIN:.0f} AP on "
              f"`{LONG_TERM}`", ""]
    if LONG_TERM in results:
        slt, st = (results[LONG_TERM].mean(v, "average_precision") for v in ("GRR_SLT_64", "GRR_ST_64"))
        lines += [f"{verdict(slt - st >= LONG_TERM_MARGIN)}: AP GRR_SLT_64 {slt:.1f} % vs GRR_ST_64 {st:.1f} % "
                  f"({slt - st:+.1f}); {quote(results, (LONG_TERM,), ('GRR_SLT_64', 'GRR_ST_64'))}. Every Re-ID "
                  "variant: long_term.md.", ""] + [f"- {outcome_text(results, LONG_TERM, v)}."
                                                  for v in ("GRR_ST_64", "GRR_SLT_64")]
    else:
        lines.append(verdict(None) + f" (`{LONG_TERM}` not evaluated).")

    lines += ["", "## 7. The Re-ID table as a whole (rank correlation with the paper)", "", correlation_text(results)
              + " Table: reid_table.md."]
    return "\n".join(lines) + "\n"


WHY_FILE = "why.md"
"""Hand-written per-frame evidence (from the ``diagnose`` step) appended to findings.md."""


def why_section(out: Path) -> str:
    path = out / WHY_FILE
    return f"\n{path.read_text()}" if path.is_file() else ""


def write_outputs(results: dict[str, SceneResult], out: Path = OUT_DIR) -> list[Path]:
    """Every table, plot and findings.md into ``out``; returns the files written."""
    out.mkdir(parents=True, exist_ok=True)
    d = results.get(DISTANCE_SCENE)
    errors = {v: distance_errors(d.frames.get(v, [])) for v in DISTANCE_VARIANTS} if d else {}
    files = {"reid_table.md": reid_table(results), "icvs_precision.md": icvs_table(results),
             "long_term.md": long_term_table(results),
             "distance_bins.md": distance_table(errors, seeds_note(results, (DISTANCE_SCENE,)).replace(
                 "mean over seeds", "frames of all seeds pooled")),
             "findings.md": findings(results) + why_section(out)}
    for name, text in files.items():
        write_text_atomic(out / name, text)
    plot_curves(out / "precision_curves.png", results)
    plot_bars(out / "precision_50px.png", results)
    plot_boxes(out / "distance_boxplot.png", errors)
    return [out / n for n in (*files, "precision_curves.png", "precision_50px.png", "distance_boxplot.png")]


# ---------------------------------------------------------------- command line

def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("steps", nargs="+", choices=["record", "evaluate", "write", "all", "diagnose"],
                        help="record bags, evaluate them, write the outputs (all = the three); diagnose: "
                             "target visibility and detections per frame outcome of --variant on --scenes")
    parser.add_argument("--variant", default="WIDTH_GRR", help="variant to diagnose (default WIDTH_GRR)")
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=SCENES, metavar="SCENE",
                        help="scenes to record / evaluate (default: all of SCENES)")
    parser.add_argument("--seeds", nargs="+", type=int, default=[EVAL_SEEDS[0]],
                        help=f"evaluation seeds, from {EVAL_SEEDS} (default {EVAL_SEEDS[0]})")
    parser.add_argument("--watch", type=float, default=0.0, metavar="MIN",
                        help="keep polling sim/scenes/ for new or edited scenes for MIN minutes")
    args = parser.parse_args(argv)
    if not set(args.seeds) <= set(EVAL_SEEDS):
        parser.error(f"--seeds must be evaluation seeds {EVAL_SEEDS}: others are used for tuning or regression")
    steps = {"record", "evaluate", "write"} if "all" in args.steps else set(args.steps)
    scenes, seeds = tuple(s for s in SCENES if s in args.scenes), tuple(args.seeds)
    if "diagnose" in steps:
        for scene in scenes:
            for seed in seeds:
                for key, (n, visible, detected) in diagnose(scene, seed, args.variant).items():
                    print(f"{scene} seed {seed} {args.variant} {key}: {n} frames with the target in view, her "
                          f"visible fraction median {visible:.2f}, detected (IoU >= 0.5) in {100 * detected:.0f} %")
        return 0
    deadline = time.time() + 60 * args.watch
    first = True
    while True:
        work = 0
        for seed in seeds:  # one scene at a time: record it, then evaluate it
            for scene in scenes:
                if "record" in steps:
                    work += record_pending((scene,), (seed,))
                if "evaluate" in steps:
                    work += evaluate_pending((scene,), (seed,))
        if "write" in steps and (work or first):
            results = load_results(SCENES, EVAL_SEEDS)
            for path in write_outputs(results):
                log(f"wrote {path}")
            log(correlation_text(results))
        first = False
        if time.time() >= deadline:
            return 0
        if not work:
            time.sleep(60)


if __name__ == "__main__":
    sys.exit(main())
