"""The search space of a tuning study: parameter paths into PipelineConfig with ranges.

A range file is YAML::

    parameters:                      # required: path -> range
      controller.distance_pid.kp: {low: 0.1, high: 3.0}            # float (log: false)
      controller.heading_pid.ki:  {low: 0.001, high: 1.0, log: true}
      some.int_field:             {low: 2, high: 8}                # int field: int bounds
      controller.lost_policy:     {choices: [stop, turn_to_last]}  # any scalar field
    state_noise: {position_std: 0.1}  # optional: sim.gym.observations.StateNoise
    objective: {collision: 100.0}     # optional: sim.tune.objective.ObjectiveWeights

Every bound and choice is validated like a config value of its field (type and the
field's metadata range); errors are one-line ConfigErrors naming the file, the
parameter and the value.
"""
from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Union

import optuna

from mpf.configio import ConfigError, load, read_yaml
from mpf.pipeline import PipelineConfig
from sim.gym.observations import StateNoise
from sim.tune.objective import ObjectiveWeights

UNTUNABLE = {"controller.distance": "set per scenario by its follow.distance"}
"""Fields the tuner overrides itself, with the reason."""
FILE_KEYS = ("parameters", "state_noise", "objective")


@dataclass(frozen=True)
class ParamRange:
    """One tuned parameter: ``kind`` float/int with [low, high] (optionally log-spaced),
    or categorical with ``choices``."""

    path: str
    kind: Literal["float", "int", "categorical"]
    low: float | int | None = None
    high: float | int | None = None
    log: bool = False
    choices: tuple = ()

    def suggest(self, trial: optuna.Trial) -> Any:
        if self.kind == "float":
            return trial.suggest_float(self.path, self.low, self.high, log=self.log)
        if self.kind == "int":
            return trial.suggest_int(self.path, self.low, self.high, log=self.log)
        return trial.suggest_categorical(self.path, list(self.choices))

    def contains(self, value: Any) -> bool:
        if self.kind == "categorical":
            return value in self.choices
        return value is not None and self.low <= value <= self.high

    def describe(self) -> str:
        if self.kind == "categorical":
            return f"{self.path}: one of {list(self.choices)}"
        return f"{self.path}: [{self.low}, {self.high}]{' log' if self.log else ''} ({self.kind})"


@dataclass(frozen=True)
class SearchSpace:
    """The parsed range file."""

    source: str
    params: tuple[ParamRange, ...]
    state_noise: StateNoise
    objective: ObjectiveWeights


def nested(values: dict[str, Any]) -> dict:
    """{"a.b.c": 1} -> {"a": {"b": {"c": 1}}} (the layout of a pipeline YAML file)."""
    out: dict = {}
    for path, value in values.items():
        node = out
        *parents, leaf = path.split(".")
        for name in parents:
            node = node.setdefault(name, {})
        node[leaf] = value
    return out


def apply(base: PipelineConfig, values: dict[str, Any], source: str = "tune") -> PipelineConfig:
    """``base`` with the parameters ``values`` (path -> value) set, validated."""
    return load(PipelineConfig, nested(values), source, base=base)


def load_space(path: str | Path) -> SearchSpace:
    """Parse and validate a range file; raises ConfigError (one line) on any problem."""
    source = str(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(source, "", f"expected a mapping with keys {', '.join(FILE_KEYS)}")
    for key in data:
        if key not in FILE_KEYS:
            raise ConfigError(source, str(key), f"unknown key; allowed: {', '.join(FILE_KEYS)}")
    entries = data.get("parameters")
    if not isinstance(entries, dict) or not entries:
        raise ConfigError(source, "parameters", "expected a non-empty mapping of parameter path -> range")
    params = tuple(_param(source, str(name), spec) for name, spec in entries.items())
    return SearchSpace(source, params, load(StateNoise, data.get("state_noise"), source, "state_noise"),
                       load(ObjectiveWeights, data.get("objective"), source, "objective"))


def _field_type(source: str, path: str) -> Any:
    """The type hint of the PipelineConfig field at dotted ``path``."""
    where = f"parameters.{path}"
    if path in UNTUNABLE:
        raise ConfigError(source, where, f"cannot be tuned: {UNTUNABLE[path]}")
    cls, tp = PipelineConfig, None
    parts = path.split(".")
    for i, name in enumerate(parts):
        if tp is not None:
            if not dataclasses.is_dataclass(tp):
                raise ConfigError(source, where, f"unknown parameter: {'.'.join(parts[:i])} has no fields")
            cls = tp
        names = [f.name for f in dataclasses.fields(cls) if f.init]
        if name not in names:
            owner = ".".join(parts[:i]) or "the pipeline config"
            raise ConfigError(source, where, f"unknown parameter: {owner} has no field {name!r}; "
                              f"allowed: {', '.join(names)}")
        tp = typing.get_type_hints(cls)[name]
    return tp


def _kind(tp: Any) -> str | None:
    """float, int, categorical, or None for a field that is not a scalar."""
    if tp is float:
        return "float"
    if tp is int:
        return "int"
    if tp in (bool, str) or typing.get_origin(tp) is Literal:
        return "categorical"
    if typing.get_origin(tp) in (Union, types.UnionType) and float in typing.get_args(tp):
        return "float"
    return None


def _check_value(source: str, path: str, what: str, value: Any) -> None:
    """Validate ``value`` as a config value of the field at ``path``."""
    try:
        apply(PipelineConfig(), {path: value}, source)
    except ConfigError as exc:
        message = str(exc)[len(f"{exc.source}: {exc.path}: "):] if exc.path else str(exc)
        raise ConfigError(source, f"parameters.{path}", f"{what} {message}") from None


def _param(source: str, path: str, spec: Any) -> ParamRange:
    where = f"parameters.{path}"
    kind = _kind(_field_type(source, path))
    if kind is None:
        raise ConfigError(source, where, "is not a scalar field; tune the fields inside it")
    if not isinstance(spec, dict):
        raise ConfigError(source, where, f"{spec!r} is not a range; expected {{low: L, high: H}} "
                          "or {choices: [...]}")
    if "choices" in spec:
        extra = set(spec) - {"choices"}
        if extra:
            raise ConfigError(source, where, f"choices exclude {', '.join(sorted(map(str, extra)))}")
        choices = spec["choices"]
        if not isinstance(choices, list) or not choices:
            raise ConfigError(source, where, f"choices {choices!r} is not a non-empty list")
        for choice in choices:
            _check_value(source, path, "choice", choice)
        return ParamRange(path, "categorical", choices=tuple(choices))
    if kind == "categorical":
        raise ConfigError(source, where, "this field takes no numeric range; give {choices: [...]}")
    unknown = set(spec) - {"low", "high", "log"}
    if unknown or not {"low", "high"} <= set(spec):
        raise ConfigError(source, where, f"range keys {sorted(map(str, spec))} are not allowed; "
                          "expected low, high and optional log")
    low, high, log = spec["low"], spec["high"], spec.get("log", False)
    for what, value in (("low", low), ("high", high)):
        _check_value(source, path, what, value)
    if not isinstance(log, bool):
        raise ConfigError(source, where, f"log {log!r} is not allowed; expected true or false")
    if low == high:
        raise ConfigError(source, where, f"range [{low}, {high}] is empty; need low < high")
    if low > high:
        raise ConfigError(source, where, f"range [{low}, {high}] is inverted; need low < high")
    if log and low <= 0:
        raise ConfigError(source, where, f"log range needs low > 0, got {low}")
    return ParamRange(path, kind, float(low) if kind == "float" else low,
                      float(high) if kind == "float" else high, log)
