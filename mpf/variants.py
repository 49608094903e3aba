"""Named pipeline variants of the paper and YAML pipeline configs.

WIDTH_GRR (= GRR_SLT_64, the paper's system), GRR_ST_<N>, GRR_SLT_<N>: width-based
tracking + the default descriptor (sim_reid, ``mpf.perception.features``) + ridge
regression with the named sample set.
WIDTH_CCF (= CCF_64), CCF_<N>: width-based tracking + CCF online boosting with Koide's
Re-ID logic. HEIGHT_CCF: height-based tracking + CCF (Koide et al.'s system).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

from mpf.configio import ConfigError, load, read_yaml
from mpf.pipeline import PipelineConfig
from mpf.reid.variants import VARIANT_FORMS, reid_config_for

ALIASES = {"WIDTH_GRR": ("width", "GRR_SLT_64"), "WIDTH_CCF": ("width", "CCF_64"),
           "HEIGHT_CCF": ("height", "CCF_64")}
VARIANT_NAMES = "WIDTH_GRR, WIDTH_CCF, HEIGHT_CCF, " + VARIANT_FORMS


def variant_config(name: str) -> PipelineConfig:
    """The PipelineConfig of a named variant; unknown names raise ConfigError."""
    tracker, reid_name = ALIASES.get(name, ("width", name))
    try:
        reid = reid_config_for(reid_name)
    except ValueError:
        raise ConfigError("--pipeline", "", f"unknown variant {name!r}; allowed: {VARIANT_NAMES}") from None
    return dataclasses.replace(PipelineConfig(), tracker=tracker, reid=reid)


def load_pipeline_config(variant: str, path: str | Path | None = None) -> PipelineConfig:
    """``variant``'s config, with the fields a YAML file sets replaced.

    The file may name its own starting point with a top-level ``variant:`` key.
    """
    if path is None:
        return variant_config(variant)
    data = read_yaml(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(str(path), "", f"expected a mapping at the top level, got {type(data).__name__}")
    data = dict(data)
    base_name = data.pop("variant", variant)
    if not isinstance(base_name, str):
        raise ConfigError(str(path), "variant", f"{base_name!r} is not allowed; expected one of {VARIANT_NAMES}")
    try:
        base = variant_config(base_name)
    except ConfigError as exc:
        raise ConfigError(str(path), "variant", str(exc).split(": ", 1)[1]) from None
    return load(PipelineConfig, data, str(path), base=base)
