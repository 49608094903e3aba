"""`mpf regress`: run a suite, compare with the committed baseline, report, exit code."""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from mpf.configio import ConfigError
from sim.regress.baseline import BASELINE_FILE, check_episode, check_writable, load_baseline, updated, write_baseline
from sim.regress.report import EpisodeResult, write_report
from sim.regress.engines import Engine, make_engine
from sim.regress.faults import fault_checks, load_faults
from sim.regress.suites import ORACLE, SUITES_FILE, load_suite, suite_jobs


@dataclass(frozen=True)
class RegressResult:
    """Every episode's result in suite order, and the run's wall time (s)."""

    results: list[EpisodeResult]
    wall_seconds: float

    @property
    def passed(self) -> bool:
        return all(r.passed for r in self.results)

    def failures(self) -> list[str]:
        return [line for r in self.results for line in r.failures()]


def run_suite(suite_name: str, out: str | Path, jobs: int = 2, seeds: int | None = None,
              baseline_file: str | Path = BASELINE_FILE, suites_file: str | Path = SUITES_FILE,
              update_baseline: bool = False, progress: bool = True, engine: Engine | None = None) -> RegressResult:
    """Run a suite's episodes on ``engine`` (default: ``jobs`` local processes; 1: in this
    process), compare them with the baseline (rewritten first from this run with
    ``update_baseline``) and write report.md and report.json into ``out``. Bad suite or
    baseline files raise ConfigError before any episode runs."""
    for flag, value in (("--jobs", jobs), ("--seeds", seeds)):
        if value is not None and value < 1:
            raise ConfigError(flag, "", f"{value} is not allowed; need at least 1")
    if update_baseline:
        check_writable(baseline_file)
    suite = load_suite(suite_name, suites_file)
    baseline = load_baseline(baseline_file)
    job_list = suite_jobs(suite, seeds)
    engine = engine or make_engine("local", jobs)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    outcomes = {}
    with tqdm(total=len(job_list), unit="episode", disable=not progress, desc=f"regress {suite_name}") as bar:
        for outcome in engine(job_list, out):
            outcomes[outcome.job] = outcome
            bar.set_postfix_str(f"{outcome.job.name} {'ok' if outcome.error is None else 'FAILED'}")
            bar.update()
    ordered = [outcomes[job] for job in job_list]
    failed = [o for o in ordered if o.error is not None]
    if update_baseline and not failed:
        baselined = [(o.job, o.metrics) for o in ordered if not o.job.fault]  # faults: fixed thresholds
        baseline[suite_name] = updated(baseline.get(suite_name, {}), baselined)
        write_baseline(baseline, baseline_file)
    entries = baseline.get(suite_name, {})
    faults = load_faults() if any(o.job.fault for o in ordered) else {}

    def checks(o) -> list:
        if o.error:
            return []
        if o.job.fault:
            return fault_checks(o.metrics, faults[o.job.fault], o.job.variant != ORACLE)
        return check_episode(o.job, o.metrics, entries.get(o.job.key))

    results = [EpisodeResult(o, checks(o)) for o in ordered]
    wall = time.perf_counter() - start
    write_report(out, suite_name, str(baseline_file), results, wall)
    return RegressResult(results, wall)
