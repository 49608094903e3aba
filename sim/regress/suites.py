"""Regression suites: which (scenario, variant) episodes run over which seeds.

sim/regress/data/suites.yaml::

    suites:
      NAME:
        description: one line
        episodes:
          - {scenario: default, variant: WIDTH_GRR, seeds: [0, 1], seconds: 24.0}
          - {scenario: default, variant: oracle, seeds: [0]}   # seconds: the scenario's
          - {scenario: default, variant: WIDTH_GRR, seeds: [0], faults: [drops_20, cut_in]}

``variant`` is ``oracle`` (the ground-truth follower) or a pipeline variant name
(mpf.variants). A (scenario, variant) pair appears at most once per suite (per fault,
for entries with faults): it is the key of the suite's baseline entry. An entry with ``faults`` (names in
sim/regress/data/faults.yaml, sim/regress/faults.py) runs once per fault and seed
with that fault's overlay and is held to the fault's fixed thresholds instead.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path

from mpf.configio import ConfigError, load, read_yaml

SUITES_FILE = files("sim.regress") / "data" / "suites.yaml"
ORACLE = "oracle"


@dataclass(frozen=True)
class SuiteEpisode:
    """One (scenario, variant) of a suite, run once per seed."""

    scenario: str = field(metadata=dict(doc="built-in scenario name or scenario YAML path"))
    variant: str = field(metadata=dict(doc="'oracle' or a pipeline variant (WIDTH_GRR, GRR_ST_64, ...)"))
    seeds: tuple[int, ...] = field(metadata=dict(doc="episode seeds", range=(0, None)))
    seconds: float | None = field(default=None, metadata=dict(
        doc="sim seconds per episode (null: the scenario's duration)", unit="s", range=(0.0, None)))
    faults: tuple[str, ...] = field(default=(), metadata=dict(
        doc="fault names (sim/regress/data/faults.yaml); each runs over every seed"))

    @property
    def key(self) -> tuple[str, str]:
        return self.scenario, self.variant


@dataclass(frozen=True)
class Suite:
    """A named list of episodes."""

    episodes: tuple[SuiteEpisode, ...] = field(metadata=dict(doc="the suite's (scenario, variant) entries"))
    description: str = field(default="", metadata=dict(doc="what the suite is for"))


@dataclass(frozen=True)
class Job:
    """One episode to run: a suite entry at one seed."""

    scenario: str
    variant: str
    seed: int
    seconds: float | None
    fault: str | None = None
    overlay: str | None = None
    """The fault's scenario overlay as JSON text."""

    @property
    def key(self) -> tuple[str, str]:
        return self.scenario, self.variant

    @property
    def name(self) -> str:
        fault = f"_{self.fault}" if self.fault else ""
        return f"{Path(self.scenario).stem}_{self.variant}{fault}_s{self.seed}"


def load_suite(name: str, path: str | Path = SUITES_FILE) -> Suite:
    """Suite ``name`` of a suites file, validated (scenarios load with each of their
    faults, variants exist)."""
    source = str(path)
    data = read_yaml(path)
    suites = data.get("suites") if isinstance(data, dict) else None
    if not isinstance(suites, dict):
        raise ConfigError(source, "suites", "missing; expected a mapping of suite names to suites")
    if name not in suites:
        raise ConfigError(source, "suites", f"no suite {name!r}; suites: {', '.join(map(str, suites))}")
    suite = load(Suite, suites[name], source, f"suites.{name}")
    _check_episodes(suite, source, f"suites.{name}.episodes")
    return suite


def _check_episodes(suite: Suite, source: str, path: str) -> None:
    from mpf.variants import variant_config
    from sim.scenario import load_scenario

    if not suite.episodes:
        raise ConfigError(source, path, "is empty; need at least one episode")
    seen = set()
    for i, episode in enumerate(suite.episodes):
        where = f"{path}[{i}]"
        keys = {episode.key + (f,) for f in episode.faults or (None,)}
        if keys & seen:
            raise ConfigError(source, where, f"{episode.key} appears twice; one entry per (scenario, variant)"
                              " (and fault)")
        seen |= keys
        if not episode.seeds:
            raise ConfigError(source, f"{where}.seeds", "is empty; need at least one seed")
        try:
            scenario = load_scenario(episode.scenario)[0]
            if episode.variant != ORACLE:
                variant_config(episode.variant)
            for j, fault in enumerate(episode.faults):
                load_scenario(episode.scenario, *fault_overlay(episode, j, source, where))
        except ConfigError as exc:
            if exc.source == source:  # about this entry's own fields: already says where
                raise
            raise ConfigError(source, where, str(exc)) from None
        if episode.seconds is not None and episode.seconds <= scenario.follow.start_after:
            raise ConfigError(source, f"{where}.seconds", f"{episode.seconds} is not allowed; the scenario "
                              f"holds the robot for its first {scenario.follow.start_after} s")


def fault_overlay(episode: SuiteEpisode, index: int, source: str, where: str) -> tuple[dict, str]:
    """(overlay mapping, overlay name) of an entry's ``index``-th fault."""
    import json

    from sim.regress.faults import load_faults, overlay_for

    name = episode.faults[index]
    faults = load_faults()
    if name not in faults:
        raise ConfigError(source, f"{where}.faults[{index}]", f"unknown fault {name!r}; faults: {', '.join(faults)}")
    return json.loads(overlay_for(faults[name], episode.scenario, source, f"{where}.faults[{index}]")), f"fault {name}"


def suite_jobs(suite: Suite, seeds: int | None = None) -> list[Job]:
    """The suite's episodes x faults x seeds, breadth first: every entry and fault at its
    first seed, then at its second, ... (so an interrupted run has covered the most);
    ``seeds`` = K replaces every list by 0..K-1."""
    from sim.regress.faults import load_faults, overlay_for

    faults = load_faults() if any(e.faults for e in suite.episodes) else {}
    jobs = []
    for e in suite.episodes:
        for fault in e.faults or (None,):
            overlay = overlay_for(faults[fault], e.scenario, "suite", fault) if fault else None
            jobs += [(rank, Job(e.scenario, e.variant, seed, e.seconds, fault, overlay))
                     for rank, seed in enumerate(range(seeds) if seeds is not None else e.seeds)]
    return [job for _, job in sorted(jobs, key=lambda pair: pair[0])]
