"""Identities of the re-ID data sets: body, size and clothes drawn from the scenes' model.

An identity is one person as ``sim.humans`` builds it (cylinder or mesh body, height,
shoulder width, an ``Appearance``). Identities come in groups: a base drawn with
``random_appearance`` and, for look-alike groups, look-alikes derived from it with
``derive_lookalike`` at a similarity (0 = independent, 1 = identical clothes). Every
draw is a pure function of the seed.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.humans.config import Appearance
from sim.humans.lookalike import derive_lookalike, random_appearance

HEIGHT_RANGE = (1.50, 1.95)
"""Body height (m), uniform; the scenes use 1.60-1.90."""
SHOULDER_RANGE = (0.38, 0.55)
"""Shoulder width (m; the cylinder's diameter), uniform; the scenes use 0.45-0.51."""
MESH_SHARE = 0.8
"""Share of groups with the articulated mesh body (the rest: the paper's cylinder)."""
LOOKALIKE_HEIGHT_STD = 0.05
"""Std (m) of a look-alike's height and shoulder width around the base's."""
HELDOUT_BANDS = (0.5, 0.8, 0.9)
"""Look-alike similarities of the held-out evaluation bands (besides independent)."""


@dataclass(frozen=True)
class Identity:
    """One person of a data set.

    label : index of the identity in its data set (0..N-1).
    group : label of the group's base identity (its own label for a base).
    similarity : look-alike similarity to the base (0 for a base).
    """

    label: int
    group: int
    similarity: float
    body: str
    height: float
    shoulder_width: float
    appearance: Appearance


def _body_size(rng: np.random.Generator) -> tuple[float, float]:
    return float(rng.uniform(*HEIGHT_RANGE)), float(rng.uniform(*SHOULDER_RANGE))


def _near(value: float, bounds: tuple[float, float], rng: np.random.Generator) -> float:
    return float(np.clip(value + LOOKALIKE_HEIGHT_STD * rng.normal(), *bounds))


def draw_group(first_label: int, similarities: list[float],
               rng: np.random.Generator) -> list[Identity]:
    """A base identity and one look-alike of it per entry of ``similarities`` (labels
    ``first_label``, ``first_label + 1``, ...); all share the base's body kind."""
    body = "mesh" if rng.random() < MESH_SHARE else "cylinder"
    height, shoulder = _body_size(rng)
    base = random_appearance(rng)
    out = [Identity(first_label, first_label, 0.0, body, height, shoulder, base)]
    for k, s in enumerate(similarities, start=1):
        look = derive_lookalike(base, float(s), rng)
        out.append(Identity(first_label + k, first_label, float(s), body,
                            _near(height, HEIGHT_RANGE, rng), _near(shoulder, SHOULDER_RANGE, rng),
                            look))
    return out


def training_identities(n: int, seed: int, lookalike_share: float = 0.6,
                        similarity_range: tuple[float, float] = (0.5, 0.95)) -> list[Identity]:
    """``n`` identities in groups: with probability ``lookalike_share`` a group holds a
    base and one or two look-alikes at similarities uniform in ``similarity_range``
    (the hard negatives), else a base alone."""
    rng = np.random.default_rng([seed, 0x1D5])
    out: list[Identity] = []
    while len(out) < n:
        extra = 0
        if rng.random() < lookalike_share:
            extra = 1 + int(rng.random() < 0.35)
        extra = min(extra, n - len(out) - 1)
        sims = [float(rng.uniform(*similarity_range)) for _ in range(extra)]
        out += draw_group(len(out), sims, rng)
    return out


def heldout_identities(n_base: int, seed: int,
                       bands: tuple[float, ...] = HELDOUT_BANDS) -> list[Identity]:
    """``n_base`` groups of a base and one look-alike per similarity of ``bands``
    (``n_base * (1 + len(bands))`` identities), for the per-band evaluation."""
    rng = np.random.default_rng([seed, 0xE7A1])
    out: list[Identity] = []
    for _ in range(n_base):
        out += draw_group(len(out), list(bands), rng)
    return out
