"""Re-ID quality and speed of the appearance descriptors on held-out rendered identities.

    .venv/bin/python -m experiments.descriptor_eval          # renders the held-out set once

Held-out set: ``--bases`` base identities drawn with the held-out appearance seed
(never the training seed), each with one look-alike per band (similarity 0.5, 0.8,
0.9), ``--views`` views each, rendered as the training set is (runs/descriptor/, cached).
Every crop is a query against all other crops of the band's gallery:
independent = the bases alone; band s = the bases and their look-alikes at s (each
identity's twin is in the gallery); overall = all identities. Descriptors: sim_reid
(onnxruntime), ImageNet MobileNetV2 (torch) and the HSV colour histogram. Speed: ms
to describe 4 boxes of a 640x360 frame, one thread each, median of 200 calls.
Writes experiments/results/descriptor/descriptor_eval.{md,png} and the evaluation
section of the model card.
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("LP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from mpf.logio import write_text_atomic  # noqa: E402
from mpf.perception.features import FeatureConfig, make_feature_extractor  # noqa: E402
from mpf.perception.onnx_descriptor import SHIPPED_MODEL, SimReidConfig  # noqa: E402
from mpf.perception.training.metrics import per_query, retrieval_metrics  # noqa: E402

RESULTS = Path("experiments/results/descriptor")
DESCRIPTORS = ("sim_reid", "mobilenetv2", "color_histogram")
BANDS = ("independent", "0.5", "0.8", "0.9", "overall")
BATCH = 32


def describe(extractor, crops: np.ndarray) -> np.ndarray:
    """(N, D) rows of ``extractor`` for (N, h, w, 3) crops, each crop its own box."""
    n, h, w, _ = crops.shape
    out = []
    for i in range(0, n, BATCH):
        chunk = crops[i:i + BATCH]
        image = np.concatenate(list(chunk), axis=1)  # side by side: (h, len * w, 3)
        boxes = np.array([[j * w, 0, (j + 1) * w, h] for j in range(len(chunk))], dtype=float)
        out.append(extractor.extract(image, boxes))
    return np.concatenate(out)


def band_members(similarity: np.ndarray, group_of: np.ndarray, band: str) -> np.ndarray:
    """(C,) bool: identities in the gallery of ``band``."""
    if band == "overall":
        return np.ones(len(similarity), bool)
    base = similarity == 0.0
    if band == "independent":
        return base
    return base | np.isclose(similarity, float(band))


def evaluate(features: np.ndarray, labels: np.ndarray, similarity: np.ndarray,
             group_of: np.ndarray) -> dict[str, tuple[float, float]]:
    """(rank-1, mAP) per band."""
    out = {}
    for band in BANDS:
        keep = band_members(similarity, group_of, band)[labels]
        out[band] = retrieval_metrics(features[keep], labels[keep])
    return out


CONDITIONS = ("every crop", "clean", "cut by the image side", "occluded", "clean vs clean gallery")
"""Independent-band query subsets of ``by_condition``: clean = at least 95 % unoccluded and
not cut by the image side; occluded = less than 80 % unoccluded; the last one also removes
every crop that is not clean from the gallery."""


def by_condition(features: np.ndarray, labels: np.ndarray, meta: dict[str, np.ndarray],
                 independent: np.ndarray) -> dict[str, tuple[float, float]]:
    """(share of the independent band's crops, mAP of those queries) per ``CONDITIONS``."""
    clean = (meta["unoccluded"] >= 0.95) & ~meta["side_cut"]
    masks = {"every crop": np.ones(len(labels), bool), "clean": clean, "cut by the image side": meta["side_cut"],
             "occluded": meta["unoccluded"] < 0.8}
    _, ap, query = per_query(features[independent], labels[independent])
    out = {}
    for name, mask in masks.items():
        chosen = mask[independent][query]
        out[name] = (float(mask[independent].mean()), float(ap[chosen].mean()) if chosen.any() else float("nan"))
    both = independent & clean
    out["clean vs clean gallery"] = (float(both.sum() / independent.sum()),
                                     retrieval_metrics(features[both], labels[both])[1])
    return out


def speed_ms(extractor, crops: np.ndarray, repeats: int = 200) -> float:
    """Median ms of one ``extract`` of 4 boxes (about 100 x 250 px) in a 640x360 frame."""
    import cv2

    image = np.zeros((360, 640, 3), np.uint8)
    boxes = np.array([[20 + 150 * i, 60, 120 + 150 * i, 310] for i in range(4)], dtype=float)
    for i, box in enumerate(boxes.astype(int)):
        image[box[1]:box[3], box[0]:box[2]] = cv2.resize(crops[i], (100, 250))
    for _ in range(10):
        extractor.extract(image, boxes)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        extractor.extract(image, boxes)
        times.append(time.perf_counter() - start)
    return 1000.0 * float(np.median(times))


def markdown(results: dict, speeds: dict, info: dict, model: Path, conditions: dict) -> str:
    head = "| descriptor | " + " | ".join(f"{b} rank-1 | {b} mAP" for b in BANDS) + " | ms / 4 crops |"
    rule = "|---" * (2 * len(BANDS) + 2) + "|"
    rows = [f"| {name} | " + " | ".join(f"{r[b][0]:.3f} | {r[b][1]:.3f}" for b in BANDS)
            + f" | {speeds[name]:.2f} |" for name, r in results.items()]
    return "\n".join([
        f"Held-out set: {info['bases']} base identities (appearance seed {info['seed']}, never used in "
        f"training) + one look-alike each at similarity 0.5, 0.8 and 0.9 = {info['identities']} identities, "
        f"{info['views']} views each ({info['crops']} crops, rendered in {info['render_seconds']:.0f} s). "
        "Every crop queries all other crops of its band's gallery (independent: the bases; band s: the bases "
        "and their look-alikes at s; overall: all). sim_reid model: "
        f"`{model.name}`. Speed: median ms of one call describing 4 boxes of a 640x360 frame (crop, "
        "resize, normalise, net), one thread (onnxruntime for sim_reid, torch for mobilenetv2), same run.",
        "", head, rule, *rows, "",
        "Independent band by crop condition (mAP of the queries in each condition against the whole "
        "gallery; clean = at least 95 % unoccluded and not cut by the image side, occluded = under "
        "80 % unoccluded; the last row also leaves every crop that is not clean out of the gallery):", "",
        "| condition | share of crops | " + " | ".join(f"{name} mAP" for name in conditions) + " |",
        "|---" * (len(conditions) + 2) + "|",
        *[f"| {c} | {next(iter(conditions.values()))[c][0]:.2f} | "
          + " | ".join(f"{r[c][1]:.3f}" for r in conditions.values()) + " |" for c in CONDITIONS]])


def plot(results: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    x = np.arange(len(BANDS))
    width = 0.8 / len(results)
    for ax, metric, title in ((axes[0], 1, "mAP"), (axes[1], 0, "rank-1")):
        for i, (name, r) in enumerate(results.items()):
            ax.bar(x + (i - (len(results) - 1) / 2) * width, [r[b][metric] for b in BANDS], width, label=name)
        ax.set_xticks(x, [b if b in ("independent", "overall") else f"look-alike {b}" for b in BANDS],
                      rotation=15)
        ax.set_title(title)
        ax.set_ylim(0, 1)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle("Re-ID on held-out rendered identities, per look-alike band")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bases", type=int, default=200, help="held-out base identities (default 200)")
    parser.add_argument("--views", type=int, default=10, help="views per identity (default 10)")
    parser.add_argument("--seed", type=int, default=1000, help="held-out appearance seed (default 1000)")
    parser.add_argument("--cache", type=Path, default=Path("runs/descriptor"), help="folder of the rendered set")
    parser.add_argument("--model", type=Path, default=SHIPPED_MODEL, help="sim_reid ONNX model (default: shipped)")
    parser.add_argument("--card", type=Path, default=None,
                        help="model card whose evaluation section to rewrite (default: the model's .md)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args()

    import torch

    torch.set_num_threads(1)
    from sim.reid_data.dataset import heldout_set, load, save

    path = args.cache / f"heldout_{args.bases}x{args.views}_s{args.seed}.npz"
    if path.exists():
        data = load(path)
    else:
        data = heldout_set(args.bases, args.views, args.seed)
        save(data, path)
    similarity = np.array([i.similarity for i in data.identities])
    group_of = np.array([i.group for i in data.identities])
    configs = {"sim_reid": FeatureConfig(kind="sim_reid", sim_reid=SimReidConfig(model_path=str(args.model))),
               "mobilenetv2": FeatureConfig(kind="mobilenetv2"),
               "color_histogram": FeatureConfig(kind="color_histogram")}
    results, speeds, conditions = {}, {}, {}
    independent = band_members(similarity, group_of, "independent")[data.labels]
    for name in DESCRIPTORS:
        extractor = make_feature_extractor(configs[name])
        features = describe(extractor, data.crops)
        results[name] = evaluate(features, data.labels, similarity, group_of)
        conditions[name] = by_condition(features, data.labels, data.meta, independent)
        speeds[name] = speed_ms(extractor, data.crops)
        print(name, {b: tuple(round(v, 3) for v in r) for b, r in results[name].items()},
              f"{speeds[name]:.2f} ms / 4 crops", flush=True)
    info = dict(data.info, bases=args.bases)
    text = markdown(results, speeds, info, args.model, conditions)
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(
        args.out / "descriptor_eval.md", "# Appearance descriptors on held-out rendered identities\n\n"
        "Regenerate: `.venv/bin/python -m experiments.descriptor_eval`\n\n" + text + "\n")
    plot(results, args.out / "descriptor_eval.png")
    card = args.card or args.model.with_suffix(".md")
    if card.exists():
        from mpf.perception.training.export import replace_evaluation

        replace_evaluation(card, text + "\n\nPlot: `experiments/results/descriptor/descriptor_eval.png`.")
    print(f"wrote {args.out / 'descriptor_eval.md'}, {args.out / 'descriptor_eval.png'}"
          + (f", {card}" if card.exists() else ""))


if __name__ == "__main__":
    main()
