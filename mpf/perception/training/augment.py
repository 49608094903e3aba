"""Batch augmentation of re-ID crops on the CPU (torch), applied after normalisation.

What a detector box and a camera vary and a person does not: mirror image, a box a
little off or of another size (small random affine), exposure (a global gain and
contrast), sensor noise, and occluders (random erasing). Hue is left alone: the
clothes' colours are the identity.
"""
from __future__ import annotations

import math

import torch
from torch.nn import functional as F

from mpf.perception.boxes import IMAGENET_MEAN, IMAGENET_STD

SHIFT = 0.08        # translation, fraction of the crop size
SCALE = (0.9, 1.1)  # zoom range
GAIN = (0.7, 1.3)   # global brightness factor
CONTRAST = 0.15     # contrast factor 1 +- this
NOISE_MAX = 0.03    # largest std of Gaussian noise, in 0..1 pixel units
P_ERASE = 0.4
ERASE_AREA = (0.05, 0.25)


def augment(batch: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
    """(B, 3, H, W) ImageNet-normalised crops -> augmented crops of the same shape."""
    b, _, h, w = batch.shape
    mean = torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD).view(1, 3, 1, 1)
    x = batch * std + mean  # back to 0..1 RGB
    flip = torch.rand(b, generator=gen) < 0.5
    x = torch.where(flip.view(b, 1, 1, 1), x.flip(3), x)
    x = _affine(x, gen)
    gain = torch.empty(b, 1, 1, 1).uniform_(*GAIN, generator=gen)
    contrast = 1.0 + torch.empty(b, 1, 1, 1).uniform_(-CONTRAST, CONTRAST, generator=gen)
    grey = x.mean(dim=(1, 2, 3), keepdim=True)
    x = (grey + (x - grey) * contrast) * gain
    noise = torch.rand(b, 1, 1, 1, generator=gen) * NOISE_MAX
    x = x + noise * torch.randn(x.shape, generator=gen)
    x = _erase(x.clamp(0.0, 1.0), gen)
    return (x - mean) / std


def _affine(x: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
    """Random zoom and shift per crop (border pixels repeated)."""
    b = x.shape[0]
    scale = torch.empty(b).uniform_(*SCALE, generator=gen)
    shift = torch.empty(b, 2).uniform_(-2 * SHIFT, 2 * SHIFT, generator=gen)
    theta = torch.zeros(b, 2, 3)
    theta[:, 0, 0] = 1.0 / scale
    theta[:, 1, 1] = 1.0 / scale
    theta[:, :, 2] = shift
    grid = F.affine_grid(theta, list(x.shape), align_corners=False)
    return F.grid_sample(x, grid, padding_mode="border", align_corners=False)


def _erase(x: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
    """With probability P_ERASE per crop, fill a random rectangle with noise."""
    b, _, h, w = x.shape
    out = x.clone()
    for i in range(b):
        if float(torch.rand(1, generator=gen)) >= P_ERASE:
            continue
        area = float(torch.empty(1).uniform_(*ERASE_AREA, generator=gen)) * h * w
        aspect = math.exp(float(torch.empty(1).uniform_(math.log(0.3), math.log(3.3), generator=gen)))
        eh = min(h, int(round(math.sqrt(area * aspect))))
        ew = min(w, int(round(math.sqrt(area / aspect))))
        top = int(torch.randint(0, h - eh + 1, (1,), generator=gen))
        left = int(torch.randint(0, w - ew + 1, (1,), generator=gen))
        out[i, :, top:top + eh, left:left + ew] = torch.rand(3, eh, ew, generator=gen)
    return out
