"""The regression report: a console table, report.md and report.json."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mpf.logio import write_json_atomic
from sim.regress.baseline import Check
from mpf.logio import write_text_atomic
from sim.regress.runner import Outcome

COLUMNS = ("target_correct_ratio", "wrong_person_seconds", "mean_follow_distance_error_m", "collisions",
           "at_fault_collisions", "min_person_distance_m", "wall_seconds")
FAULT_COLUMNS = ("collisions", "at_fault_collisions", "approach_violations", "min_person_distance_m", "blackout_stop_latency_s",
                 "blackout_stop_latency_from_start_s", "wrong_person_seconds", "target_correct_ratio",
                 "mean_follow_distance_error_m", "wall_seconds")
"""Columns of a suite with faults (the fault is a column of its own)."""
TIMED = ("wall_seconds",)
"""Columns read from the episode's timing.json (wall clock; never checked or baselined)."""
SHORT = {"target_correct_ratio": "correct", "wrong_person_seconds": "wrong_s",
         "mean_follow_distance_error_m": "dist_err_m", "collisions": "collisions",
         "at_fault_collisions": "at_fault",         "min_person_distance_m": "min_dist_m", "wall_seconds": "wall_s",
         "approach_violations": "approach_viol", "blackout_stop_latency_s": "stop_after_dark_s",
         "blackout_stop_latency_from_start_s": "stop_after_start_s"}


@dataclass(frozen=True)
class EpisodeResult:
    """An episode's outcome and its checks (empty when it raised)."""

    outcome: Outcome
    checks: list[Check]

    @property
    def passed(self) -> bool:
        return self.outcome.error is None and all(c.passed for c in self.checks)

    def failures(self) -> list[str]:
        """One line per failure: scenario, variant, seed, then the metric or the error."""
        job = self.outcome.job
        head = f"{job.scenario} {job.variant}{f' fault {job.fault}' if job.fault else ''} seed {job.seed}: "
        if self.outcome.error is not None:
            return [head + "episode failed: " + self.outcome.error]
        return [head + c.describe() for c in self.checks if not c.passed]


def _cell(result: EpisodeResult, column: str) -> str:
    outcome = result.outcome
    source = outcome.timing if column in TIMED else outcome.metrics
    if source is None:
        return "-"
    value = source.get(column)
    failed = any(c.metric == column and not c.passed for c in result.checks)
    return ("" if value is None else str(value)) + (" !" if failed else "")


def table_rows(results: list[EpisodeResult]) -> list[list[str]]:
    """Header and one row per episode; suites with faults get a fault column and FAULT_COLUMNS."""
    faults = any(r.outcome.job.fault for r in results)
    columns = FAULT_COLUMNS if faults else COLUMNS
    header = ["scenario", "variant"] + (["fault"] if faults else []) + ["seed"] + [SHORT[c] for c in columns] + ["result"]
    rows = [[r.outcome.job.scenario, r.outcome.job.variant] + ([r.outcome.job.fault or "-"] if faults else [])
            + [str(r.outcome.job.seed)] + [_cell(r, c) for c in columns] + ["PASS" if r.passed else "FAIL"]
            for r in results]
    return [header] + rows


def console_table(results: list[EpisodeResult]) -> str:
    """Aligned text table; a failing metric's cell ends in ' !'."""
    rows = table_rows(results)
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows)


def plot_link(result: EpisodeResult) -> str:
    """A markdown link to the episode's plot.png (relative to report.md), or "-"."""
    if result.outcome.error is not None:
        return "-"
    return f"[plot](episodes/{result.outcome.job.name}/plot.png)"


def markdown(suite: str, results: list[EpisodeResult], wall: float) -> str:
    """report.md: the table (with each episode's plot linked) and the failures."""
    rows = table_rows(results)
    rows = [rows[0] + ["plot"]] + [row + [plot_link(r)] for row, r in zip(rows[1:], results)]
    failures = [line for r in results for line in r.failures()]
    lines = [f"# Regression report: suite `{suite}`", "",
             f"{sum(r.passed for r in results)}/{len(results)} episodes pass; wall time {wall:.1f} s.", "",
             "| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
    lines += ["| " + " | ".join(row) + " |" for row in rows[1:]]
    retried = [f"{r.outcome.job.name} ({r.outcome.attempts} attempts)" for r in results if r.outcome.attempts > 1]
    if retried:
        lines += ["", "Retried after a lost worker: " + ", ".join(retried) + "."]
    if failures:
        lines += ["", "## Failures", ""] + [f"- {line}" for line in failures]
    return "\n".join(lines) + "\n"


def as_json(suite: str, baseline: str, results: list[EpisodeResult], wall: float) -> dict:
    def check(c: Check) -> dict:
        t = c.threshold
        return {"metric": c.metric, "value": c.value, "passed": c.passed,
                "baseline": t.value if t else None, "better": t.better if t else None,
                "margin": t.margin if t else None, "threshold": t.limit if t else None}

    return {"suite": suite, "baseline_file": baseline, "passed": all(r.passed for r in results),
            "wall_seconds": round(wall, 3),
            "failures": [line for r in results for line in r.failures()],
            "episodes": [{"scenario": r.outcome.job.scenario, "variant": r.outcome.job.variant,
                          "fault": r.outcome.job.fault, "seed": r.outcome.job.seed, "seconds": r.outcome.job.seconds,
                          "passed": r.passed, "error": r.outcome.error, "attempts": r.outcome.attempts,
                          "checks": [check(c) for c in r.checks], "metrics": r.outcome.metrics,
                          "timing": r.outcome.timing}
                         for r in results]}


def write_report(out: Path, suite: str, baseline: str, results: list[EpisodeResult], wall: float) -> None:
    """report.md and report.json in ``out``, each written atomically."""
    write_text_atomic(out / "report.md", markdown(suite, results, wall))
    write_json_atomic(out / "report.json", as_json(suite, baseline, results, wall))
