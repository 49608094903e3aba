# Regression suites of `mpf regress --suite NAME` (format: sim/regress/suites.py).
# Thresholds per (scenario, variant) live in baseline.yaml next to this file.
suites:
  default:
    description: >
      CI suite (<= 3 min wall on 2 cores): the paper's system through the look-alike
      crossing of `default` and at close range, plus the oracle follower as a check of
      the simulator and controller alone.
    episodes:
      - {scenario: default, variant: WIDTH_GRR, seeds: [0, 1], seconds: 22.0}
      - {scenario: close_range, variant: WIDTH_GRR, seeds: [0, 1], seconds: 18.0}
      - {scenario: default, variant: oracle, seeds: [0], seconds: 22.0}
  smoke:
    description: One short pipeline episode through the first look-alike crossing (for tests).
    episodes:
      - {scenario: default, variant: WIDTH_GRR, seeds: [0], seconds: 9.0}
