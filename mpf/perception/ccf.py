"""CCF channel maps for the Koide et al. baseline (HEIGHT_CCF / WIDTH_CCF).

Layout of the original: the first two conv layers of a small person re-id CNN,
10 filters 5x5 -> ReLU -> 2x2 max-pool -> 10 filters 5x5, on a fixed-size crop,
maps quantised to 8 bits (then integral images, see ``mpf.reid.ccf_features``).

THE FILTERS ARE NOT THE ORIGINAL TRAINED WEIGHTS: none are published for offline
use. This is an honest, deterministic substitute with the same shapes:

- layer 1 (10 x 3 x 5 x 5, on RGB scaled to [0, 1]): one Gaussian-blurred luminance
  filter; four Gaussian colour-opponent filters (R-G, G-R, B-Y, Y-B with Y = (R+G)/2);
  five first-derivative-of-Gaussian luminance edge filters at 0, 72, 144, 216 and
  288 deg (both edge polarities survive the ReLU). Each is scaled so its response lies
  in [-1, 1], so after ReLU and pooling the maps lie in [0, 1].
- layer 2 (10 x 10 x 5 x 5): a random projection, weights drawn from N(0, 1) with
  ``numpy.random.default_rng(seed)`` and each filter scaled to unit L1 norm (response
  in [-1, 1]); no ReLU after it.
- 8-bit code: ``clip(round(128 + 127 * gain * response), 0, 255)``.

Convolutions are cross-correlations with 'same' size and reflected borders.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from mpf.perception.boxes import as_boxes, crop_resize

CHANNELS = 10
KERNEL = 5
SIGMA = 1.0
"""Gaussian width of the layer-1 filters (px)."""
EDGE_ANGLES = np.deg2rad([0.0, 72.0, 144.0, 216.0, 288.0])


@dataclass(frozen=True)
class CcfConfig:
    """Crop size, layer-2 seed and 8-bit gain of the substitute CCF filter bank."""

    crop_size: tuple[int, int] = field(default=(64, 128), metadata=dict(
        doc="crop (width, height) before layer 1; maps are half of it", unit="px", range=(8, 512)))
    seed: int = field(default=0, metadata=dict(doc="seed of the layer-2 random projection", range=(0, None)))
    gain: float = field(default=16.0, metadata=dict(
        doc="layer-2 response gain before the 8-bit code 128 + 127 * gain * response", range=(0.1, 100.0)))

    def __post_init__(self):
        if any(side % 2 for side in self.crop_size):
            raise ValueError(f"crop_size {self.crop_size} must be even (2x2 max-pool)")


def _frozen(array: np.ndarray) -> np.ndarray:
    """float32 read-only copy, safe to share from a cache."""
    out = array.astype(np.float32)
    out.flags.writeable = False
    return out


def _gaussian() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r = np.arange(KERNEL) - KERNEL // 2
    x, y = np.meshgrid(r, r)
    g = np.exp(-(x ** 2 + y ** 2) / (2.0 * SIGMA ** 2))
    return g / g.sum(), x.astype(float), y.astype(float)


@functools.cache
def layer1_filters() -> np.ndarray:
    """(10, 3, 5, 5) float32 layer-1 bank (RGB input): luminance, 4 opponent, 5 edges."""
    g, x, y = _gaussian()
    luminance = np.ones(3) / 3.0
    colour = [np.array([1.0, -1.0, 0.0]), np.array([-1.0, 1.0, 0.0]),
              np.array([-0.5, -0.5, 1.0]), np.array([0.5, 0.5, -1.0])]
    bank = [luminance[:, None, None] * g] + [c[:, None, None] * g for c in colour]
    for angle in EDGE_ANGLES:
        d = (x * np.cos(angle) + y * np.sin(angle)) * g
        bank.append(luminance[:, None, None] * (d / d[d > 0].sum()))
    return _frozen(np.stack(bank))


@functools.lru_cache(maxsize=4)
def layer2_filters(seed: int) -> np.ndarray:
    """(10, 10, 5, 5) float32 seeded random projection, each filter of unit L1 norm."""
    w = np.random.default_rng(seed).standard_normal((CHANNELS, CHANNELS, KERNEL, KERNEL))
    return _frozen(w / np.abs(w).sum(axis=(1, 2, 3), keepdims=True))


def _correlate(maps: np.ndarray, filters: np.ndarray) -> np.ndarray:
    """(K, C, H, W) maps, (F, C, 5, 5) filters -> (K, F, H, W), 'same' size, reflected borders."""
    pad = KERNEL // 2
    padded = np.pad(maps, ((0, 0), (0, 0), (pad, pad), (pad, pad)), mode="reflect")
    windows = np.lib.stride_tricks.sliding_window_view(padded, (KERNEL, KERNEL), axis=(2, 3))
    return np.einsum("kchwij,fcij->kfhw", windows, filters, optimize=True)


def ccf_maps(image: np.ndarray, boxes: np.ndarray, cfg: CcfConfig = CcfConfig()) -> list[np.ndarray]:
    """(H, W, 3) uint8 RGB image, (K, 4) boxes px -> K maps, each (10, h/2, w/2) uint8.

    (w, h) is ``cfg.crop_size``; the default 64 x 128 crop gives (10, 64, 32) maps.
    """
    crops = crop_resize(image, as_boxes(boxes), cfg.crop_size)
    if len(crops) == 0:
        return []
    x = crops.transpose(0, 3, 1, 2).astype(np.float32) / 255.0
    x = np.maximum(_correlate(x, layer1_filters()), 0.0)
    x = np.maximum(np.maximum(x[:, :, 0::2, 0::2], x[:, :, 0::2, 1::2]),
                   np.maximum(x[:, :, 1::2, 0::2], x[:, :, 1::2, 1::2]))
    response = _correlate(x, layer2_filters(cfg.seed))
    codes = np.clip(np.rint(128.0 + 127.0 * cfg.gain * response), 0, 255).astype(np.uint8)
    return list(codes)
