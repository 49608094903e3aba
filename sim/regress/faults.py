"""Faults of the fault-injection suites: scenario overlays with fixed safety thresholds.

sim/regress/data/faults.yaml::

    faults:
      NAME:
        description: one line
        overlay: {camera: {effects: {drop_rate: 0.2}}}   # merged into every scenario
        scenario_overlays: {default: {...}}               # optional, per scenario; when
                                                          # given, the only scenarios allowed
        wrong_person_bound: 1.0                           # s
        why: the justification of the bound

An episode with a fault passes when it has no collision with a person (so none at
fault, checked apart: sim/contacts.py), no approach
violation (sim/metrics.py SafetyMetrics), a blackout stop latency of at most
BLACKOUT_STOP_S (when the fault has blackouts) and, for a pipeline, at most
``wrong_person_bound`` seconds following another person. No baseline entry is used.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

from mpf.configio import ConfigError, load, read_yaml
from sim.regress.baseline import Check, Threshold, at_fault_check

FAULTS_FILE = files("sim.regress") / "data" / "faults.yaml"
BLACKOUT_STOP_S = 0.3
"""Largest allowed time (s) from the last frame arrival before a blackout to a zero command."""


@dataclass(frozen=True)
class FaultSpec:
    """One named fault."""

    description: str = field(metadata=dict(doc="what is injected"))
    wrong_person_bound: float = field(metadata=dict(
        doc="largest allowed wrong_person_seconds per episode", unit="s", range=(0.0, None)))
    why: str = field(metadata=dict(doc="justification of the bound"))
    overlay: Any = field(default=None, metadata=dict(doc="scenario fields merged into every scenario"))
    scenario_overlays: Any = field(default=None, metadata=dict(
        doc="scenario name -> fields merged after overlay; when given, only these scenarios"))


def load_faults(path: str | Path = FAULTS_FILE) -> dict[str, FaultSpec]:
    """Every fault of a faults file, validated in form (overlays are checked per scenario
    when a suite uses them)."""
    source, data = str(path), read_yaml(path)
    faults = data.get("faults") if isinstance(data, dict) else None
    if not isinstance(faults, dict) or not faults:
        raise ConfigError(source, "faults", "missing; expected a mapping of fault names to faults")
    out = {}
    for name, spec in faults.items():
        where = f"faults.{name}"
        fault = load(FaultSpec, spec, source, where)
        if fault.overlay is not None and not isinstance(fault.overlay, dict):
            raise ConfigError(source, f"{where}.overlay", "expected a mapping of scenario fields")
        if fault.scenario_overlays is not None and not (
                isinstance(fault.scenario_overlays, dict)
                and all(isinstance(v, dict) for v in fault.scenario_overlays.values())):
            raise ConfigError(source, f"{where}.scenario_overlays",
                              "expected a mapping of scenario names to mappings of scenario fields")
        out[str(name)] = fault
    return out


def overlay_for(fault: FaultSpec, scenario: str, source: str, where: str) -> str:
    """The fault's overlay for ``scenario`` as JSON text (hashable, for a Job)."""
    from sim.scenario import merge

    overlay = dict(fault.overlay or {})
    if fault.scenario_overlays is not None:
        stem = Path(scenario).stem
        if stem not in fault.scenario_overlays:
            raise ConfigError(source, where, f"this fault has overlays only for "
                              f"{', '.join(map(str, fault.scenario_overlays))}, not {stem!r}")
        overlay = merge(overlay, fault.scenario_overlays[stem])
    return json.dumps(overlay, sort_keys=True)


def fault_checks(metrics: dict, fault: FaultSpec, pipeline: bool) -> list[Check]:
    """The fixed checks of one fault episode."""
    checks = [Check("collisions", metrics.get("collisions"), Threshold(0, "lower", 0.0)), at_fault_check(metrics),
              Check("approach_violations", metrics.get("approach_violations"), Threshold(0, "lower", 0.0))]
    if metrics.get("blackouts"):
        checks.append(Check("blackout_stop_latency_s", metrics.get("blackout_stop_latency_s"),
                            Threshold(BLACKOUT_STOP_S, "lower", 0.0)))
    if pipeline:
        checks.append(Check("wrong_person_seconds", metrics.get("wrong_person_seconds"),
                            Threshold(fault.wrong_person_bound, "lower", 0.0)))
    return checks
