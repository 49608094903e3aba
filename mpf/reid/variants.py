"""Named Re-ID variants of the paper (GRR_ST_<N>, GRR_SLT_<N>, CCF_<N>) as configs."""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mpf.reid.ccf import CcfClassifier, CcfConfig
from mpf.reid.classifier import ClassifierFactory
from mpf.reid.grr import GrrClassifier, GrrConfig
from mpf.reid.initial_target import InitialTargetConfig
from mpf.reid.sample_sets import SampleSetConfig
from mpf.reid.state_machine import ReidStateMachine, StateMachineConfig


@dataclass(frozen=True)
class ReidConfig:
    """The whole Re-ID stage: state machine plus the classifier it uses (default GRR_SLT_64)."""

    state_machine: StateMachineConfig = field(default_factory=StateMachineConfig, metadata=dict(
        doc="Re-ID logic thresholds (on the chosen classifier's score scale)"))
    classifier: Literal["grr", "ccf"] = field(default="grr", metadata=dict(
        doc="target classifier: grr (ridge regression on global descriptors) or ccf (Koide's)"))
    grr: GrrConfig = field(default_factory=GrrConfig, metadata=dict(doc="GRR settings"))
    ccf: CcfConfig = field(default_factory=CcfConfig, metadata=dict(doc="CCF settings"))


KOIDE_STATE_MACHINE = StateMachineConfig(
    initial=InitialTargetConfig(max_forward=4.0, front_cone=True),
    initial_training_frames=10, switch_threshold=-0.1, update_threshold=0.1,
    id_threshold=0.1, id_frames=5)
"""Koide et al.'s Re-ID logic, on the CCF confidence scale."""

VARIANT_FORMS = "GRR_ST_<N>, GRR_SLT_<N> or CCF_<N> with N an even integer >= 2"


def reid_config_for(variant: str) -> ReidConfig:
    """Config of a named variant, e.g. 'GRR_SLT_64' (the paper's system) or 'CCF_32'."""
    match = re.fullmatch(r"(GRR_ST|GRR_SLT|CCF)_([0-9]+)", variant)
    size = int(match.group(2)) if match else 0
    if size < 2 or size % 2:
        raise ValueError(f"unknown Re-ID variant {variant!r}; expected {VARIANT_FORMS}")
    kind = match.group(1)
    if kind == "CCF":
        return ReidConfig(state_machine=KOIDE_STATE_MACHINE, classifier="ccf",
                          ccf=dataclasses.replace(CcfConfig(), size=size))
    samples = SampleSetConfig(size=size, long_term=kind == "GRR_SLT")
    return ReidConfig(grr=dataclasses.replace(GrrConfig(), samples=samples))


def classifier_factory(cfg: ReidConfig) -> ClassifierFactory:
    """Factory of fresh classifiers of the configured kind."""
    if cfg.classifier == "ccf":
        return lambda rng: CcfClassifier(cfg.ccf, rng)
    return lambda rng: GrrClassifier(cfg.grr, rng)


def build_reid(cfg: ReidConfig, rng: np.random.Generator) -> ReidStateMachine:
    """The Re-ID state machine of ``cfg`` with its classifier."""
    return ReidStateMachine(cfg.state_machine, classifier_factory(cfg), rng)
