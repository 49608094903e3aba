"""Random appearances and look-alike derivation (pure functions of an rng).

Similarity s in [0, 1] sets how far each garment group drifts from the original:
the upper body (shirt, pattern, jacket, bag) drifts by ``min(1, 2 (1 - s))`` and the
lower body and person (trousers, shoes, skin, hair) by ``max(0, 1 - 2 s)``. So s = 1
is identical, s = 0.5 keeps the lower body and replaces the top, s = 0 is independent,
and in between colours are perturbed by an amount growing with 1 - s.
"""
from __future__ import annotations

import dataclasses
import typing

import numpy as np

from sim.humans.config import (CLOTH_COLOURS, HAIR_COLOURS, SKIN_COLOURS, Appearance,
                               Colour, HairStyle, TopPattern, rgb)

MAX_SHIFT = 0.5
"""RGB distance of a colour perturbation at drift just below 1."""
MIN_CHANGE = 0.3
"""Least RGB distance of a replaced colour from the one it replaces."""
P_JACKET = 0.3
P_BAG = 0.25
PATTERNS: tuple[str, ...] = typing.get_args(TopPattern)
HAIR_STYLES: tuple[str, ...] = typing.get_args(HairStyle)


def _pick(names: tuple[str, ...], rng: np.random.Generator) -> str:
    return names[int(rng.integers(len(names)))]


def _optional(p: float, names: tuple[str, ...], rng: np.random.Generator) -> str | None:
    return _pick(names, rng) if rng.random() < p else None


def random_appearance(rng: np.random.Generator) -> Appearance:
    """An appearance drawn independently from the palette."""
    return Appearance(
        top=_pick(CLOTH_COLOURS, rng), top_pattern=_pick(PATTERNS, rng),
        pattern_colour=_pick(CLOTH_COLOURS, rng), bottom=_pick(CLOTH_COLOURS, rng),
        shoes=_pick(CLOTH_COLOURS, rng), skin=_pick(SKIN_COLOURS, rng),
        hair=_pick(HAIR_STYLES, rng), hair_colour=_pick(HAIR_COLOURS, rng),
        jacket=_optional(P_JACKET, CLOTH_COLOURS, rng), bag=_optional(P_BAG, CLOTH_COLOURS, rng))


def _drift(colour: Colour, amount: float, names: tuple[str, ...],
           rng: np.random.Generator) -> Colour:
    """``colour`` unchanged (amount 0), shifted by exactly ``MAX_SHIFT * amount`` in a random
    RGB direction (0 < amount < 1), or replaced by a clearly different palette colour (1).

    A component that would leave the RGB cube is shifted the other way instead: each is
    under MAX_SHIFT = 0.5, so one side always has room and the shift keeps its length
    (clipped at the cube's faces, a drift from a saturated colour came out shorter)."""
    if amount <= 0.0:
        return colour
    base = rgb(colour)
    if amount >= 1.0:
        far = [n for n in names if np.linalg.norm(rgb(n) - base) >= MIN_CHANGE]
        return _pick(tuple(far), rng)
    direction = rng.normal(size=3)
    shift = MAX_SHIFT * amount * direction / np.linalg.norm(direction)
    moved = base + shift
    shifted = np.where((moved < 0.0) | (moved > 1.0), base - shift, moved)
    return tuple(float(c) for c in shifted)


def derive_lookalike(original: Appearance, similarity: float,
                     rng: np.random.Generator) -> Appearance:
    """The appearance of a look-alike of ``original`` at ``similarity`` in [0, 1]."""
    if not 0.0 <= similarity <= 1.0:
        raise ValueError(f"similarity {similarity} is outside [0, 1]")
    if similarity == 0.0:
        return random_appearance(rng)
    upper = min(1.0, 2.0 * (1.0 - similarity))
    lower = max(0.0, 1.0 - 2.0 * similarity)
    fresh = upper >= 1.0
    return dataclasses.replace(
        original,
        top=_drift(original.top, upper, CLOTH_COLOURS, rng),
        top_pattern=_pick(PATTERNS, rng) if fresh else original.top_pattern,
        pattern_colour=_drift(original.pattern_colour, upper, CLOTH_COLOURS, rng),
        jacket=None if original.jacket is None else _drift(original.jacket, upper,
                                                           CLOTH_COLOURS, rng),
        bag=None if original.bag is None else _drift(original.bag, upper, CLOTH_COLOURS, rng),
        bottom=_drift(original.bottom, lower, CLOTH_COLOURS, rng),
        shoes=_drift(original.shoes, lower, CLOTH_COLOURS, rng),
        skin=_drift(original.skin, lower, SKIN_COLOURS, rng),
        hair_colour=_drift(original.hair_colour, lower, HAIR_COLOURS, rng),
    )
