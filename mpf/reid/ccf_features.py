"""Rectangle-mean features of CCF channel maps, computed from integral images.

A weak classifier of the CCF baseline looks at one channel and one axis-aligned
rectangle given as fractions of the map, ``[x0, y0, w, h]`` (x right, y down), so the
same rectangle applies to maps of any size.
"""
from __future__ import annotations

import numpy as np


def integral_images(maps: np.ndarray) -> np.ndarray:
    """(K, C, H, W) float or uint8 maps -> (K, C, H + 1, W + 1) float64 integral images.

    ``I[k, c, y, x]`` is the sum of ``maps[k, c, :y, :x]``.
    """
    maps = np.asarray(maps, dtype=np.float64)
    if maps.ndim != 4:
        raise ValueError(f"need (K, C, H, W) channel maps, got shape {maps.shape}")
    out = np.zeros(maps.shape[:2] + (maps.shape[2] + 1, maps.shape[3] + 1))
    out[:, :, 1:, 1:] = maps.cumsum(axis=2).cumsum(axis=3)
    return out


def random_rectangles(rng: np.random.Generator, count: int,
                      min_side: float, max_side: float) -> np.ndarray:
    """(count, 4) rectangles [x0, y0, w, h] with sides uniform in [min_side, max_side]
    (fractions of the map) and a uniform position keeping them inside the map."""
    sides = rng.uniform(min_side, max_side, size=(count, 2))
    corners = rng.uniform(0.0, 1.0, size=(count, 2)) * (1.0 - sides)
    return np.concatenate([corners, sides], axis=1)


def pixel_bounds(rects: np.ndarray, height: int, width: int) -> np.ndarray:
    """(n, 4) fractional rectangles -> (n, 4) int bounds [x0, y0, x1, y1], >= 1 px each side."""
    rects = np.atleast_2d(rects)
    x0 = np.minimum(np.floor(rects[:, 0] * width).astype(int), width - 1)
    y0 = np.minimum(np.floor(rects[:, 1] * height).astype(int), height - 1)
    x1 = np.clip(x0 + np.maximum(np.rint(rects[:, 2] * width).astype(int), 1), None, width)
    y1 = np.clip(y0 + np.maximum(np.rint(rects[:, 3] * height).astype(int), 1), None, height)
    return np.stack([x0, y0, x1, y1], axis=1)


def box_means(integrals: np.ndarray, channels, x0, y0, x1, y1) -> np.ndarray | float:
    """Mean of ``channels`` inside the pixel box [x0, x1) x [y0, y1) from integral images.

    Works on (K, C, H + 1, W + 1) integrals with (n,) int arrays -> (K, n), and on one
    (C, H + 1, W + 1) integral with Python ints -> a float (fast for single boxes).
    """
    sums = (integrals[..., channels, y1, x1] - integrals[..., channels, y0, x1]
            - integrals[..., channels, y1, x0] + integrals[..., channels, y0, x0])
    return sums / ((x1 - x0) * (y1 - y0))


def rectangle_means(integrals: np.ndarray, channels: np.ndarray, rects: np.ndarray) -> np.ndarray:
    """Means of n (channel, rectangle) pairs over K maps.

    integrals : (K, C, H + 1, W + 1) from ``integral_images``.
    channels  : (n,) int; rects : (n, 4) fractional [x0, y0, w, h].
    Returns (K, n).
    """
    bounds = pixel_bounds(rects, integrals.shape[2] - 1, integrals.shape[3] - 1)
    return box_means(integrals, np.asarray(channels), *bounds.T)
