"""Procedural 2-D textures for the people, painted in metric units.

A texture is an (H, W, 3) uint8 array whose row 0 is v = 0 (the bottom of the part, as
MuJoCo samples it) and whose columns run around the part (u = 0.5 is the front). It
is stacked from horizontal bands, each painted by a ``Painter`` that knows the band's
physical size so stripes and checks keep their size on every part.
"""
from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from sim.humans.config import Appearance, Colour, rgb

PX_PER_M = 128.0
MIN_ROWS = 64            # so half a texel stays below meshes.V_MARGIN
WIDTH_PX = 64
STRIPE_PERIOD = 0.08     # m
CHECK_SIZE = 0.07        # m
LOGO_RADIUS = 0.05       # m
ZIP_WIDTH = 0.012        # m
ZIP_DARKEN = 0.55
EYE_RADIUS = 0.009       # m
EYE_SPACING = 0.065      # m between eye centres

Painter = Callable[[int, int, float, float], np.ndarray]
"""(rows, cols, circumference m, band height m) -> (rows, cols, 3) float RGB."""


def _grid(rows: int, cols: int, circ: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Metric coordinates of pixel centres: (rows, cols) arc length from the front (m,
    signed) and height from the band's bottom (m)."""
    s = ((np.arange(cols) + 0.5) / cols - 0.5) * circ
    z = (np.arange(rows) + 0.5) / rows * height
    return np.broadcast_to(s[None, :], (rows, cols)), np.broadcast_to(z[:, None], (rows, cols))


def _mix(mask: np.ndarray, on: Colour, off: Colour) -> np.ndarray:
    return np.where(mask[..., None], rgb(on), rgb(off))


def solid(colour: Colour) -> Painter:
    """A plain colour."""
    return lambda rows, cols, circ, height: np.broadcast_to(rgb(colour), (rows, cols, 3))


def shirt(look: Appearance) -> Painter:
    """The shirt pattern of ``look`` (plain, horizontal stripes, checks, chest logo)."""
    def paint(rows: int, cols: int, circ: float, height: float) -> np.ndarray:
        s, z = _grid(rows, cols, circ, height)
        if look.top_pattern == "stripes":
            mask = (z // (STRIPE_PERIOD / 2)) % 2 == 1
        elif look.top_pattern == "checks":
            mask = ((s // CHECK_SIZE) + (z // CHECK_SIZE)) % 2 == 1
        elif look.top_pattern == "logo":
            mask = np.hypot(s, z - 0.65 * height) < min(LOGO_RADIUS, 0.3 * height)
        else:
            mask = np.zeros((rows, cols), dtype=bool)
        return _mix(mask, look.pattern_colour, look.top)
    return paint


def jacket(colour: Colour) -> Painter:
    """A jacket colour with a darker zip down the front."""
    def paint(rows: int, cols: int, circ: float, height: float) -> np.ndarray:
        s, _ = _grid(rows, cols, circ, height)
        img = np.broadcast_to(rgb(colour), (rows, cols, 3)).copy()
        img[np.abs(s) < ZIP_WIDTH / 2] *= ZIP_DARKEN
        return img
    return paint


def face(skin: Colour, hair: Colour | None = None, face_width: float = 0.0) -> Painter:
    """Skin with two eyes at mid height of the band, on the front; with ``hair``, the
    band is hair except a face window ``face_width`` (m) wide at the front."""
    def paint(rows: int, cols: int, circ: float, height: float) -> np.ndarray:
        s, z = _grid(rows, cols, circ, height)
        eye = np.minimum(np.hypot(s - EYE_SPACING / 2, z - height / 2),
                         np.hypot(s + EYE_SPACING / 2, z - height / 2))
        img = _mix(eye < EYE_RADIUS, "black", skin)
        if hair is not None:
            img = np.where((np.abs(s) > face_width / 2)[..., None], rgb(hair), img)
        return img
    return paint


def texture(circ: float, bands: Sequence[tuple[float, Painter]]) -> np.ndarray:
    """Stack ``bands`` (height m, painter) from the bottom up into one (H, W, 3) uint8
    texture for a part of circumference ``circ`` (m)."""
    px_per_m = max(PX_PER_M, MIN_ROWS / sum(height for height, _ in bands))
    pieces = []
    for height, painter in bands:
        rows = max(2, int(round(height * px_per_m)))
        pieces.append(painter(rows, WIDTH_PX, circ, height))
    return np.clip(np.round(np.vstack(pieces) * 255.0), 0, 255).astype(np.uint8)
