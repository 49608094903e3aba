"""Procedural arena textures as (H, W, 3) uint8 RGB arrays, and the material table.

Row 0 of every image is texture coordinate v = 0, which the arena meshes put at the
bottom of a face (floor level on walls). All images tile seamlessly.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy import ndimage

Colour = tuple[int, int, int]


def _smooth_noise(rng: np.random.Generator, shape: tuple[int, int], cells: int) -> np.ndarray:
    """(H, W) periodic low-frequency noise, zero mean, unit-ish amplitude, `cells` blobs across."""
    coarse = rng.standard_normal((cells, cells))
    zoomed = ndimage.zoom(coarse, (shape[0] / cells, shape[1] / cells), order=3, mode="grid-wrap")
    return zoomed[: shape[0], : shape[1]]


def _finish(img: np.ndarray) -> np.ndarray:
    return np.clip(img, 0, 255).astype(np.uint8)


def tiles(rng: np.random.Generator, px: int, n: int, palette: tuple[Colour, ...],
          grout: Colour, checker: bool, tint: float = 0.06, speckle: float = 6.0,
          grout_px: int = 3) -> np.ndarray:
    """(px, px, 3) square floor or ceiling tiles: an n x n grid with grout lines.

    Tiles alternate through `palette` in a checkerboard (`checker`) or pick from it at
    random; each tile gets a random brightness tint (fraction) and pixel speckle (0-255).
    """
    cell = px // n
    idx = np.indices((n, n)).sum(axis=0) % len(palette) if checker else rng.integers(0, len(palette), (n, n))
    colours = np.asarray(palette, float)[idx] * (1.0 + tint * rng.standard_normal((n, n, 1)))
    img = np.repeat(np.repeat(colours, cell, axis=0), cell, axis=1)
    img += speckle * rng.standard_normal(img.shape[:2])[..., None]
    img *= 1.0 + 0.04 * _smooth_noise(rng, img.shape[:2], 8)[..., None]
    line = (np.arange(n * cell) % cell) < grout_px
    img[line, :] = grout
    img[:, line] = grout
    return _finish(img)


def planks(rng: np.random.Generator, px: int, n: int, base: Colour, tint: float = 0.12,
           grain: float = 0.10) -> np.ndarray:
    """(px, px, 3) wood: n planks running along u (columns) with staggered joints and grain."""
    h = px // n
    rows, cols = np.indices((n * h, px))
    plank = rows // h
    joint = (rng.integers(0, px, n)[plank] + cols) % px
    segment = joint // (px // 2)  # two boards per plank row, staggered per row
    shade = 1.0 + tint * rng.standard_normal((n, 2))[plank, segment]
    wobble = 6.0 * _smooth_noise(rng, (n * h, px), 6)
    streaks = np.sin(2 * np.pi * (rows + wobble) / (h / 3.5) + rng.uniform(0, 6.3, n)[plank])
    img = np.asarray(base, float) * (shade * (1.0 + grain * streaks))[..., None]
    img += 4.0 * rng.standard_normal(img.shape[:2])[..., None]
    edge = ((rows % h) < 2) | ((joint % (px // 2)) < 2)
    img[edge] *= 0.55
    return _finish(img)


def veneer(rng: np.random.Generator, px: int, base: Colour, grain: float = 0.08) -> np.ndarray:
    """(px, px, 3) jointless wood veneer: wavy grain along u with colour mottling."""
    rows, cols = np.indices((px, px))
    wobble = 10.0 * _smooth_noise(rng, (px, px), 5)
    streaks = np.sin(2 * np.pi * (rows + wobble) / (px / 24))
    img = np.asarray(base, float) * (1.0 + grain * streaks)[..., None]
    img *= 1.0 + 0.06 * _smooth_noise(rng, (px, px), 4)[..., None]
    img += 3.0 * rng.standard_normal((px, px))[..., None]
    return _finish(img)


def paint(rng: np.random.Generator, px: tuple[int, int], base: Colour, skirting: Colour,
          skirting_frac: float, panels: int, mottle: float = 0.035) -> np.ndarray:
    """(px[0], px[1], 3) painted wall, rows from the floor up: a skirting board at the bottom
    `skirting_frac` of the height, mottled paint, faint panel seams (`panels` across u)."""
    hgt, wid = px
    img = np.empty((hgt, wid, 3))
    img[:] = base
    img *= 1.0 + mottle * _smooth_noise(rng, (hgt, wid), 10)[..., None]
    img += 3.0 * rng.standard_normal((hgt, wid))[..., None]
    seam = (np.arange(wid) % (wid // panels)) < 2
    img[:, seam] *= 0.9
    k = max(2, int(skirting_frac * hgt))
    img[:k] = np.asarray(skirting, float) * (1.0 + 0.05 * rng.standard_normal((k, wid, 1)))
    img[k: k + 2] *= 0.6  # shadow line above the skirting
    return _finish(img)


def fabric(rng: np.random.Generator, px: int, base: Colour) -> np.ndarray:
    """(px, px, 3) woven upholstery: a fine two-thread weave with colour mottling."""
    rows, cols = np.indices((px, px))
    weave = np.where(((rows // 2) + (cols // 2)) % 2 == 0, 1.06, 0.94)
    img = np.asarray(base, float) * weave[..., None]
    img *= 1.0 + 0.08 * _smooth_noise(rng, (px, px), 6)[..., None]
    img += 5.0 * rng.standard_normal((px, px))[..., None]
    return _finish(img)


def concrete(rng: np.random.Generator, px: int, base: Colour, courses: int = 0) -> np.ndarray:
    """(px, px, 3) cast concrete (or, with `courses` > 0, block courses with mortar lines)."""
    img = np.empty((px, px, 3))
    img[:] = base
    img *= 1.0 + 0.07 * _smooth_noise(rng, (px, px), 12)[..., None]
    img *= 1.0 + 0.03 * _smooth_noise(rng, (px, px), 48)[..., None]
    img += 7.0 * rng.standard_normal((px, px))[..., None]
    if courses:
        rows, cols = np.indices((px, px))
        h = px // courses
        offset = (rows // h) % 2 * (h)
        mortar = ((rows % h) < 3) | (((cols + offset) % (2 * h)) < 3)
        img[mortar] *= 0.7
    return _finish(img)


@dataclass(frozen=True)
class MaterialDef:
    """A named arena material: its texture generator and the texture's size on the surface.

    size     : (u, v) metres covered by one copy of the image.
    make     : rng -> (H, W, 3) uint8 image.
    """

    size: tuple[float, float]
    make: Callable[[np.random.Generator], np.ndarray]
    specular: float = 0.1
    shininess: float = 0.2


WALL_HEIGHT = 2.6
"""Height of indoor walls and ceilings (m); painted-wall textures span it once."""

MATERIALS: dict[str, MaterialDef] = {
    "floor_tiles": MaterialDef((2.4, 2.4), lambda r: tiles(
        r, 512, 4, ((214, 204, 182), (150, 164, 176)), (110, 104, 96), checker=True), 0.3, 0.4),
    "floor_lino": MaterialDef((2.4, 2.4), lambda r: tiles(
        r, 512, 4, ((176, 196, 170), (168, 188, 176), (184, 198, 164)), (120, 130, 118),
        checker=False, tint=0.03, speckle=14.0, grout_px=1), 0.25, 0.3),
    "floor_wood": MaterialDef((2.0, 2.0), lambda r: planks(r, 512, 10, (176, 124, 78)), 0.25, 0.4),
    "floor_paving": MaterialDef((4.0, 4.0), lambda r: tiles(
        r, 512, 8, ((170, 112, 86), (186, 140, 102), (150, 98, 80), (196, 166, 124)),
        (92, 84, 76), checker=False, tint=0.08, speckle=10.0, grout_px=4)),
    "ceiling": MaterialDef((2.4, 2.4), lambda r: tiles(
        r, 256, 4, ((236, 234, 226),), (150, 150, 146), checker=False, tint=0.02,
        speckle=10.0, grout_px=3), 0.05),
    "wall_corridor": MaterialDef((4.8, WALL_HEIGHT), lambda r: paint(
        r, (256, 512), (232, 224, 204), (70, 92, 120), 0.06, 4)),
    "wall_lab": MaterialDef((4.8, WALL_HEIGHT), lambda r: paint(
        r, (256, 512), (204, 226, 218), (96, 100, 104), 0.05, 4)),
    "wall_room": MaterialDef((4.8, WALL_HEIGHT), lambda r: paint(
        r, (256, 512), (236, 222, 184), (244, 242, 236), 0.06, 8, mottle=0.05)),
    "wall_low": MaterialDef((2.0, 2.0), lambda r: concrete(r, 256, (178, 170, 150), courses=8)),
    "pillar": MaterialDef((1.2, 1.2), lambda r: concrete(r, 256, (196, 170, 140))),
    "wood_light": MaterialDef((1.2, 1.2), lambda r: veneer(r, 256, (204, 166, 118)), 0.3, 0.5),
    "wood_dark": MaterialDef((1.2, 1.2), lambda r: veneer(r, 256, (112, 74, 50), grain=0.12), 0.2, 0.3),
    "door": MaterialDef((1.0, 2.0), lambda r: veneer(r, 256, (150, 96, 60)), 0.3, 0.4),
    "fabric": MaterialDef((0.5, 0.5), lambda r: fabric(r, 128, (52, 96, 130)), 0.02, 0.1),
}
"""Arena materials by short name; geoms use them as "arena/<name>"."""
