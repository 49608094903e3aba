"""Regression suites (`mpf regress`): seeded episodes in parallel workers compared with
committed thresholds (experiments/regression/)."""
from sim.regress.command import RegressResult, regress_command, run_suite

__all__ = ["RegressResult", "regress_command", "run_suite"]

