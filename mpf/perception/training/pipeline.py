"""Train on a rendered data set, export to ONNX, check parity, write the card; install."""
from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np

from mpf.perception.boxes import imagenet_normalise
from mpf.perception.onnx_descriptor import MODELS_DIR
from mpf.perception.training.data import load_crops
from mpf.perception.training.export import export_onnx, parameter_count, parity, write_card
from mpf.perception.training.trainer import TrainConfig, train

MODEL_NAME, CARD_NAME = "sim_reid.onnx", "sim_reid.md"
PARITY_LIMIT = 1e-4
"""Largest allowed abs difference between torch's and onnxruntime's unit rows."""
PARITY_CROPS = 64


def _minutes(seconds: float) -> str:
    return f"{seconds / 60:.1f} min ({seconds:.0f} s)"


def _describe_data(paths: list[Path]) -> tuple[str, float]:
    """The card's line for the data set files, and their summed render seconds."""
    parts, seconds = [], 0.0
    for path in paths:
        with np.load(path) as z:
            info = json.loads(str(z["info"]))
        parts.append(f"`{path.name}` ({info.get('identities')} identities x {info.get('views')} views, "
                     f"seed {info.get('seed')})")
        seconds += float(info.get("render_seconds", 0.0))
    return " + ".join(parts), seconds


def train_and_export(data_paths: list[Path], out: Path, cfg: TrainConfig, progress: bool = True) -> dict:
    """Train on the joined data sets (resuming out/checkpoint.pt), export out/sim_reid.onnx,
    write out/sim_reid.md; returns the card's facts. Raises RuntimeError when the parity
    check fails."""
    import onnxruntime
    import torch

    data = load_crops(*data_paths)
    files, render_seconds = _describe_data([Path(p) for p in data_paths])
    result = train(data, out, cfg, progress)
    model = Path(out) / MODEL_NAME
    export_onnx(result.net, model)
    picks = np.random.default_rng(cfg.seed).choice(len(data.crops), min(PARITY_CROPS, len(data.crops)), replace=False)
    diff = parity(result.net, model, imagenet_normalise(data.crops[np.sort(picks)]))
    if diff > PARITY_LIMIT:
        raise RuntimeError(f"ONNX parity check failed: max abs diff {diff:.2e} > {PARITY_LIMIT:.0e}")
    batch = cfg.p * cfg.k
    facts = {
        "data set": f"{files}: {data.classes} identities, {len(data.crops)} crops, "
                    f"{data.crops.shape[2]}x{data.crops.shape[1]} px",
        "data render time": _minutes(render_seconds),
        "network": f"SimReidNet (mpf/perception/sim_reid_net.py), {parameter_count(result.net) / 1e6:.3f} M "
                   f"parameters, depthwise-separable, widths {'-'.join(map(str, cfg.widths))}, "
                   "global + 4 stripe pooling, BN neck",
        "embedding length": result.net.dim,
        "model file": f"{model.stat().st_size / 1e6:.2f} MB (ONNX opset 17)",
        "loss": f"identity cross-entropy (label smoothing {cfg.smoothing}) + batch-hard triplet "
                f"(margin {cfg.margin}), both on the BN-neck embedding (the triplet on its unit rows)",
        "training steps": result.steps,
        "batch": f"{cfg.p} identities x {cfg.k} crops = {batch}, look-alike groups together",
        "epochs (crops seen / data set)": f"{result.steps * batch / len(data.crops):.1f}",
        "optimiser": f"AdamW, lr {cfg.lr} (warm-up {cfg.warmup} steps, cosine to 1 %), "
                     f"weight decay {cfg.weight_decay}",
        "training time": _minutes(result.seconds) + f", {cfg.threads} CPU thread(s)",
        "seed": cfg.seed,
        "final loss / training accuracy (running means)": f"{result.final_loss:.3f} / {result.final_accuracy:.3f}",
        "ONNX parity (max abs diff)": f"{diff:.1e}",
        "versions": f"torch {torch.__version__}, onnxruntime {onnxruntime.__version__}",
        "config": f"`{json.dumps(dataclasses.asdict(cfg))}`",
    }
    write_card(Path(out) / CARD_NAME, facts)
    return facts


def install(out: Path, models_dir: Path = MODELS_DIR) -> list[Path]:
    """Copy out/sim_reid.onnx and out/sim_reid.md into ``models_dir``; returns the targets."""
    models_dir.mkdir(parents=True, exist_ok=True)
    targets = []
    for name in (MODEL_NAME, CARD_NAME):
        target = models_dir / name
        shutil.copyfile(Path(out) / name, target)
        targets.append(target)
    return targets
