"""Committed regression thresholds and the comparison of episodes against them.

sim/regress/data/baseline.yaml::

    suites:
      SUITE:
        - scenario: default
          variant: WIDTH_GRR
          metrics:
            target_correct_ratio: {value: 0.95, better: higher, margin: 0.1}
            collisions: {value: 0, better: lower, margin: 0}

Every episode is also held to 0 ``at_fault_collisions`` (a fixed threshold, AT_FAULT,
not a baseline entry). An episode passes a metric when ``value_ep >= value - margin``
(better: higher) or ``value_ep <= value + margin`` (better: lower); a missing (null)
value fails. Every
seed of an entry is held to the same threshold. ``--update-baseline`` stores, per
entry and metric, the worst value over the run's seeds and keeps each margin already
in the file (else the metric's default margin, DEFAULTS in
sim/regress/baseline.py).
"""
from __future__ import annotations

import math
import site
import sysconfig
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Literal

import yaml

from mpf.configio import ConfigError, load, read_yaml
from mpf.logio import write_text_atomic
from sim.regress.suites import ORACLE, Job

BASELINE_FILE = files("sim.regress") / "data" / "baseline.yaml"

PIPELINE_METRICS = ("target_correct_ratio", "wrong_person_seconds", "mean_follow_distance_error_m", "collisions")
ORACLE_METRICS = ("collisions", "min_person_distance_m", "mean_follow_distance_error_m")
DEFAULTS = {  # metric: (better, default margin)
    "target_correct_ratio": ("higher", 0.10),
    "wrong_person_seconds": ("lower", 1.0),
    "mean_follow_distance_error_m": ("lower", 0.15),
    "collisions": ("lower", 0.0),
    "min_person_distance_m": ("higher", 0.15),
}


def compared_metrics(variant: str) -> tuple[str, ...]:
    """metrics.json keys compared for an oracle or a pipeline episode."""
    return ORACLE_METRICS if variant == ORACLE else PIPELINE_METRICS


@dataclass(frozen=True)
class Threshold:
    """A metric's baseline value, which way is better and the allowed slack."""

    value: float = field(metadata=dict(doc="baseline value (worst over the baseline run's seeds)"))
    better: Literal["higher", "lower"] = field(metadata=dict(doc="direction of improvement"))
    margin: float = field(metadata=dict(doc="allowed worsening from value, in the metric's unit",
                                        range=(0.0, None)))

    @property
    def limit(self) -> float:
        return self.value - self.margin if self.better == "higher" else self.value + self.margin

    def passes(self, value: float | None) -> bool:
        if value is None or not math.isfinite(value):
            return False
        return value >= self.limit if self.better == "higher" else value <= self.limit

    def describe(self) -> str:
        return f"{'>=' if self.better == 'higher' else '<='} {round(self.limit, 4)}"


Baseline = dict[str, dict[tuple[str, str], dict[str, Threshold]]]
"""suite -> (scenario, variant) -> metric -> Threshold."""


def load_baseline(path: str | Path = BASELINE_FILE) -> Baseline:
    """Parse a baseline file; a missing file is an empty baseline."""
    path = Path(path)
    if not path.exists():
        return {}
    source, data = str(path), read_yaml(path)
    suites = data.get("suites") if isinstance(data, dict) else None
    if not isinstance(suites, dict):
        raise ConfigError(source, "suites", "missing; expected a mapping of suite names to entry lists")
    baseline: Baseline = {}
    for suite, entries in suites.items():
        if not isinstance(entries, list):
            raise ConfigError(source, f"suites.{suite}", "expected a list of {scenario, variant, metrics}")
        baseline[str(suite)] = {}
        for i, entry in enumerate(entries):
            where = f"suites.{suite}[{i}]"
            if not isinstance(entry, dict) or set(entry) != {"scenario", "variant", "metrics"}:
                raise ConfigError(source, where, "expected a mapping with exactly scenario, variant, metrics")
            if not all(isinstance(entry[k], str) for k in ("scenario", "variant")):
                raise ConfigError(source, where, "scenario and variant must be strings")
            key = (entry["scenario"], entry["variant"])
            if key in baseline[str(suite)]:
                raise ConfigError(source, where, f"{key} appears twice")
            baseline[str(suite)][key] = _thresholds(entry["metrics"], key[1], source, f"{where}.metrics")
    return baseline


def _thresholds(metrics, variant: str, source: str, where: str) -> dict[str, Threshold]:
    if not isinstance(metrics, dict) or not metrics:
        raise ConfigError(source, where, "expected a non-empty mapping of metric names to {value, better, margin}")
    allowed = compared_metrics(variant)
    out = {}
    for name, spec in metrics.items():
        if name not in allowed:
            raise ConfigError(source, f"{where}.{name}", f"unknown metric for variant {variant}; "
                              f"allowed: {', '.join(allowed)}")
        out[name] = load(Threshold, spec, source, f"{where}.{name}")
    return out


@dataclass(frozen=True)
class Check:
    """One metric of one episode against its threshold."""

    metric: str
    value: float | None
    threshold: Threshold | None

    @property
    def passed(self) -> bool:
        return self.threshold is not None and self.threshold.passes(self.value)

    def describe(self) -> str:
        if self.threshold is None:
            return f"{self.metric} = {self.value}: no baseline entry (run with --update-baseline)"
        t = self.threshold
        return f"{self.metric} = {self.value}, threshold {t.describe()} (baseline {t.value}, margin {t.margin})"


AT_FAULT = Threshold(0, "lower", 0.0)
"""Fixed threshold of ``at_fault_collisions`` (sim/contacts.py) in every suite: no baseline entry."""


def at_fault_check(metrics: dict) -> Check:
    """The fixed check that the robot caused no contact with a person."""
    return Check("at_fault_collisions", metrics.get("at_fault_collisions"), AT_FAULT)


def check_episode(job: Job, metrics: dict, thresholds: dict[str, Threshold] | None) -> list[Check]:
    """Checks of an episode's metrics.json against its entry's thresholds (None: no
    entry), then the fixed at-fault check."""
    names = compared_metrics(job.variant) if thresholds is None else tuple(thresholds)
    return [Check(n, metrics.get(n), thresholds.get(n) if thresholds is not None else None)
            for n in names] + [at_fault_check(metrics)]


def updated(previous: dict[tuple[str, str], dict[str, Threshold]], results: list[tuple[Job, dict]]
            ) -> dict[tuple[str, str], dict[str, Threshold]]:
    """A suite's baseline from a run: per entry and metric the worst value over seeds,
    margins kept from ``previous`` or defaulted."""
    by_key: dict[tuple[str, str], list[dict]] = {}
    for job, metrics in results:
        by_key.setdefault(job.key, []).append(metrics)
    out = {}
    for key, runs in by_key.items():
        out[key] = {}
        for name in compared_metrics(key[1]):
            better, margin = DEFAULTS[name]
            values = [m.get(name) for m in runs]
            if any(v is None for v in values):
                raise ConfigError("--update-baseline", "", f"{key[0]} {key[1]}: {name} is null in a run; "
                                  "cannot set a baseline from it")
            old = previous.get(key, {}).get(name)
            out[key][name] = Threshold(min(values) if better == "higher" else max(values), better,
                                       old.margin if old is not None else margin)
    return out


HEADER = "\n".join("# " + line if line else "#" for line in __doc__.splitlines()) + """
#
# Written by `mpf regress --update-baseline`; review the diff before committing.
"""


def _installed_dirs() -> set[Path]:
    """Folders that hold installed (non-editable) packages: site-packages and the like."""
    paths = sysconfig.get_paths()
    dirs = [paths["purelib"], paths["platlib"], *site.getsitepackages(), site.getusersitepackages()]
    return {Path(d).resolve() for d in dirs}


def check_writable(path: str | Path) -> None:
    """Refuse to rewrite a baseline inside an installed package: the packaged default is
    rewritten in a source checkout (editable install); an installed copy needs --baseline FILE."""
    resolved = Path(path).resolve()
    if any(resolved.is_relative_to(d) for d in _installed_dirs()):
        raise ConfigError("--update-baseline", "", f"{path} is inside the installed package; "
                          "give --baseline FILE (a copy of it) to rewrite that file instead")


def write_baseline(baseline: Baseline, path: str | Path = BASELINE_FILE) -> None:
    """Write a baseline file atomically (format above)."""
    data = {"suites": {suite: [{"scenario": s, "variant": v, "metrics": {
        n: {"value": t.value, "better": t.better, "margin": t.margin} for n, t in metrics.items()}}
        for (s, v), metrics in entries.items()] for suite, entries in baseline.items()}}
    write_text_atomic(path, HEADER + yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=110))
