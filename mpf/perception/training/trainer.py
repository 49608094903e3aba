"""The training loop of the sim_reid descriptor: identity + batch-hard triplet loss, CPU.

Both losses act on the BN-neck embedding, the triplet on its L2-normalised rows (the
cosine geometry the descriptor is queried in). The pre-BN projection is no place for
the triplet: it carries a large shared component (row norms near 800, cosine about
0.997 between any two crops in a trial run), so unit rows of it were all alike and
the loss sat at its margin.

Resumable: a checkpoint (weights, optimiser, step, sampler and augmentation generator
states, seconds spent) is written atomically every ``checkpoint_every`` steps and at
the end; ``train`` picks it up from the output folder and goes on from its step, so a
run cut short and restarted ends where an uncut one would.
"""
from __future__ import annotations

import dataclasses
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch import nn

from mpf.configio import ConfigError
from mpf.perception.boxes import imagenet_normalise
from mpf.perception.sim_reid_net import EMBEDDING_DIM, WIDTHS, SimReidNet
from mpf.perception.training.augment import augment
from mpf.perception.training.data import Crops, GroupBatches
from mpf.perception.training.losses import batch_hard_triplet, identity_loss

CHECKPOINT = "checkpoint.pt"
LOG = "train_log.csv"


@dataclass(frozen=True)
class TrainConfig:
    """Settings of one training run (all of them stored in its checkpoint)."""

    steps: int = field(default=8000, metadata=dict(doc="optimiser steps"))
    p: int = field(default=16, metadata=dict(doc="identities per batch"))
    k: int = field(default=4, metadata=dict(doc="crops per identity in a batch"))
    lr: float = field(default=3e-3, metadata=dict(doc="peak learning rate (AdamW)"))
    weight_decay: float = 5e-4
    warmup: int = field(default=300, metadata=dict(doc="linear warm-up steps, then cosine decay"))
    margin: float = field(default=0.3, metadata=dict(doc="triplet margin (distance of unit rows)"))
    smoothing: float = field(default=0.1, metadata=dict(doc="label smoothing of the identity loss"))
    dim: int = field(default=EMBEDDING_DIM, metadata=dict(doc="embedding length"))
    widths: tuple[int, ...] = field(default=WIDTHS, metadata=dict(
        doc="channels after the stem and after each of the three downsampling stages"))
    seed: int = 0
    checkpoint_every: int = 250
    threads: int = field(default=1, metadata=dict(doc="torch CPU threads"))


def learning_rate(cfg: TrainConfig, step: int) -> float:
    """Linear warm-up to ``cfg.lr``, then cosine decay to 1 % of it at ``cfg.steps``."""
    if step < cfg.warmup:
        return cfg.lr * (step + 1) / cfg.warmup
    t = (step - cfg.warmup) / max(1, cfg.steps - cfg.warmup)
    return cfg.lr * (0.01 + 0.99 * 0.5 * (1.0 + math.cos(math.pi * min(t, 1.0))))


@dataclass
class TrainResult:
    """The trained net (eval mode) and how the run went."""

    net: SimReidNet
    steps: int
    seconds: float
    final_loss: float
    final_accuracy: float


def _save(path: Path, state: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    torch.save(state, tmp)
    os.replace(tmp, path)


def _batch(data: Crops, idx: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
    x = torch.from_numpy(imagenet_normalise(data.crops[idx]))
    return x, torch.from_numpy(data.labels[idx])


def train(data: Crops, out: Path, cfg: TrainConfig, progress: bool = True,
          stop_after: int | None = None) -> TrainResult:
    """Train on ``data``, checkpointing into ``out`` (resuming a checkpoint found there);
    ``stop_after`` ends the run early at that step, with a checkpoint (as a kill would)."""
    from tqdm import tqdm

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    net = SimReidNet(cfg.dim, cfg.widths)
    head = nn.Linear(cfg.dim, data.classes, bias=False)
    params = list(net.parameters()) + list(head.parameters())
    opt = torch.optim.AdamW(params, lr=cfg.lr, weight_decay=cfg.weight_decay)
    batches = GroupBatches(data, cfg.p, cfg.k, cfg.seed)
    gen = torch.Generator().manual_seed(cfg.seed)
    step, seconds = 0, 0.0
    loss_avg, acc_avg = math.nan, math.nan
    ckpt_path = out / CHECKPOINT
    if ckpt_path.exists():
        state = torch.load(ckpt_path, map_location="cpu", weights_only=True)
        if state["config"] != dataclasses.asdict(cfg) or state["classes"] != data.classes:
            raise ConfigError(str(ckpt_path), "", "checkpoint of another run (config or data "
                              "differ); use another --out or remove it")
        net.load_state_dict(state["net"])
        head.load_state_dict(state["head"])
        opt.load_state_dict(state["optimizer"])
        batches.set_state(state["sampler"])
        gen.set_state(state["generator"])
        step, seconds = state["step"], state["seconds"]
        loss_avg, acc_avg = state.get("loss_avg", math.nan), state.get("accuracy_avg", math.nan)

    def checkpoint() -> None:
        _save(ckpt_path, dict(net=net.state_dict(), head=head.state_dict(), optimizer=opt.state_dict(),
                              sampler=batches.state(), generator=gen.get_state(), step=step,
                              seconds=seconds, loss_avg=loss_avg, accuracy_avg=acc_avg,
                              config=dataclasses.asdict(cfg), classes=data.classes))

    net.train()
    head.train()
    log = open(out / LOG, "a", buffering=1)
    if step == 0:
        log.write("step,loss,identity_loss,triplet_loss,accuracy,lr,seconds\n")
    bar = tqdm(total=cfg.steps, initial=step, unit="step", disable=not progress, desc="training")
    try:
        last = cfg.steps if stop_after is None else min(cfg.steps, stop_after)
        while step < last:
            start = time.perf_counter()
            lr = learning_rate(cfg, step)
            for group in opt.param_groups:
                group["lr"] = lr
            x, y = _batch(data, batches.next())
            emb = net(augment(x, gen))
            logits = head(emb)
            l_id = identity_loss(logits, y, cfg.smoothing)
            l_tri = batch_hard_triplet(emb, y, cfg.margin)
            loss = l_id + l_tri
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            step += 1
            seconds += time.perf_counter() - start
            acc = float((logits.argmax(1) == y).float().mean())
            value = loss.item()
            loss_avg = value if math.isnan(loss_avg) else 0.98 * loss_avg + 0.02 * value
            acc_avg = acc if math.isnan(acc_avg) else 0.98 * acc_avg + 0.02 * acc
            bar.update(1)
            bar.set_postfix(loss=f"{loss_avg:.3f}", acc=f"{acc_avg:.2f}", refresh=False)
            if step % 50 == 0 or step == cfg.steps:
                log.write(f"{step},{value:.4f},{l_id.item():.4f},{l_tri.item():.4f},"
                          f"{acc:.3f},{lr:.6f},{seconds:.1f}\n")
            if step % cfg.checkpoint_every == 0 or step == last:
                checkpoint()
    finally:
        bar.close()
        log.close()
    net.eval()
    return TrainResult(net, step, seconds, loss_avg, acc_avg)
