"""``mpf regress``: run a scenario suite, compare it with the committed baseline, report,
exit 1 on any regression (sim/regress/)."""
from __future__ import annotations

import argparse

HELP = "run a scenario suite in parallel and compare it with the committed baseline (exit 1 on any regression)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--suite", default="default", help="suite name in the suites file (default: default)")
    parser.add_argument("--seeds", type=int, default=None, help="run seeds 0..K-1 of every entry instead of its list")
    parser.add_argument("--jobs", type=int, default=2,
                        help="worker processes (default 2); 1 runs the episodes in this process")
    parser.add_argument("--engine", default="local",
                        help="local: --jobs processes here (default); dask: one Dask task per episode ([cluster] extra)")
    parser.add_argument("--address", default=None,
                        help="Dask scheduler tcp://HOST:PORT for --engine dask (default: a local cluster of --jobs workers)")
    parser.add_argument("--out", default="runs/regress",
                        help="folder of report.md, report.json and the episodes' runs (default runs/regress)")
    parser.add_argument("--baseline", default=None,
                        help="thresholds file (default: the packaged sim/regress/data/baseline.yaml)")
    parser.add_argument("--suites-file", default=None,
                        help="suite definitions (default: the packaged sim/regress/data/suites.yaml)")
    parser.add_argument("--update-baseline", action="store_true",
                        help="rewrite the suite's baseline entries from this run (margins kept), for a reviewed change; "
                             "rewrites the checkout's file in an editable install, and needs --baseline FILE when "
                             "the package is installed")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """0 when every episode passes, 1 otherwise (ConfigError propagates)."""
    from pathlib import Path

    from sim.regress.baseline import BASELINE_FILE
    from sim.regress.command import run_suite
    from sim.regress.engines import make_engine
    from sim.regress.report import console_table
    from sim.regress.suites import SUITES_FILE

    baseline = args.baseline or str(BASELINE_FILE)
    engine = make_engine(args.engine, args.jobs, args.address)
    result = run_suite(args.suite, args.out, args.jobs, args.seeds, baseline, args.suites_file or str(SUITES_FILE),
                       args.update_baseline, progress=not args.quiet, engine=engine)
    print(console_table(result.results))
    if args.update_baseline:
        done = not any(r.outcome.error for r in result.results)
        print(f"{'rewrote' if done else 'did NOT rewrite (an episode failed)'} {baseline} "
              f"for suite {args.suite}")
    print(f"wrote {Path(args.out) / 'report.md'}, {Path(args.out) / 'report.json'} "
          f"({result.wall_seconds:.1f} s wall)")
    if result.passed:
        print(f"PASS: all {len(result.results)} episodes of suite {args.suite}")
        return 0
    print(f"FAIL: {len(result.failures())} failure(s) in suite {args.suite}:")
    for line in result.failures():
        print("  " + line)
    return 1
