"""ONNX export of a trained sim_reid net, the torch/onnxruntime parity check, the model card.

The graph takes ``input`` (N, 3, 128, 64) float32 ImageNet-normalised RGB crops (N
free) and returns ``embedding`` (N, D) float32 L2-normalised rows.
"""
from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import torch

from mpf.logio import write_text_atomic
from mpf.perception.sim_reid_net import Normalised, SimReidNet

OPSET = 17
INPUT, OUTPUT = "input", "embedding"


def export_onnx(net: SimReidNet, path: Path, crop_size: tuple[int, int] = (64, 128)) -> None:
    """Write ``net`` (eval mode) followed by L2 normalisation to ``path``, atomically."""
    try:
        import onnx  # noqa: F401  (the exporter needs it)
    except ImportError:
        raise ImportError("ONNX export needs the onnx package: pip install onnx") from None
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    model = Normalised(net).eval()
    example = torch.zeros(1, 3, crop_size[1], crop_size[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(model, (example,), str(tmp), dynamo=False, opset_version=OPSET,
                          input_names=[INPUT], output_names=[OUTPUT],
                          dynamic_axes={INPUT: {0: "n"}, OUTPUT: {0: "n"}})
    os.replace(tmp, path)


def parity(net: SimReidNet, path: Path, batch: np.ndarray) -> float:
    """Max abs difference between torch's and onnxruntime's (one thread) unit rows on
    ``batch`` ((N, 3, H, W) float32 normalised crops)."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    session = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    got = session.run([OUTPUT], {INPUT: batch.astype(np.float32)})[0]
    with torch.inference_mode():
        want = Normalised(net).eval()(torch.from_numpy(batch)).numpy()
    return float(np.abs(got - want).max())


def parameter_count(net: SimReidNet) -> int:
    return int(sum(p.numel() for p in net.parameters()))


EVAL_BEGIN, EVAL_END = "<!-- evaluation: begin -->", "<!-- evaluation: end -->"
"""Markers around the card's evaluation section (rewritten by experiments/descriptor_eval.py)."""


def write_card(path: Path, facts: dict, evaluation: str | None = None) -> None:
    """Write the model card (markdown) from ``facts`` (name -> value rows of the training
    run) and an optional evaluation section; an existing card's evaluation section is
    kept when none is given."""
    path = Path(path)
    if evaluation is None and path.exists():
        text = path.read_text()
        if EVAL_BEGIN in text and EVAL_END in text:
            evaluation = text[text.index(EVAL_BEGIN) + len(EVAL_BEGIN):text.index(EVAL_END)].strip()
    rows = "\n".join(f"| {k} | {v} |" for k, v in facts.items())
    body = f"""# sim_reid: a person re-ID descriptor trained on the simulator's own people

`sim_reid.onnx`: (N, 3, 128, 64) float32 crops, RGB scaled to 0..1 and standardised with the
ImageNet mean and std (`mpf.perception.boxes.imagenet_normalise` of `crop_resize` to 64x128), to
(N, {facts.get('embedding length', 'D')}) float32 L2-normalised embeddings. Run by onnxruntime in
`mpf.perception.onnx_descriptor.OnnxDescriptor` (`features.kind: sim_reid`).

**In-domain only.** It was trained on people rendered by this simulator (`sim/humans/`: textured
cylinders and articulated mesh figures, palette colours, four shirt patterns), never on photographs
of people. Its scores in simulation are in-domain results; on a real robot use a re-ID checkpoint
trained on real data (`features.kind: deepsort_resnet` with your checkpoint).

## Training run

| what | value |
|---|---|
{rows}

## Evaluation

{EVAL_BEGIN}
{evaluation or "Not evaluated yet: run `python experiments/descriptor_eval.py`."}
{EVAL_END}
"""
    write_text_atomic(path, body)


def replace_evaluation(path: Path, evaluation: str) -> None:
    """Rewrite the evaluation section of the card at ``path`` in place (atomically)."""
    path = Path(path)
    text = path.read_text()
    if EVAL_BEGIN not in text or EVAL_END not in text:
        raise ValueError(f"{path}: no evaluation markers {EVAL_BEGIN} ... {EVAL_END}")
    head, rest = text.split(EVAL_BEGIN, 1)
    tail = rest.split(EVAL_END, 1)[1]
    write_text_atomic(path, f"{head}{EVAL_BEGIN}\n{evaluation.strip()}\n{EVAL_END}{tail}")
