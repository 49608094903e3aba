"""Regression suites (`mpf regress`): seeded episodes in parallel workers compared with
committed thresholds (sim/regress/data/)."""
from sim.regress.command import RegressResult, run_suite

__all__ = ["RegressResult", "run_suite"]
