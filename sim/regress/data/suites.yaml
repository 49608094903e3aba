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
  faults_ci:
    description: >
      CI fault-injection suite: every fault of faults.yaml once (seed 0) on `default`,
      10 s each, held to the faults' fixed safety thresholds.
    episodes:
      - {scenario: default, variant: WIDTH_GRR, seeds: [0], seconds: 10.0,
         faults: [drops_20, blackout_1s, latency_150ms, misses_15, misses_35, false_pos_1,
                  false_pos_3, jitter_10, illumination, motion_blur, odometry_drift, cut_in]}
  faults:
    description: >
      Full fault-injection suite, 102 episodes: 11 faults x 3 scenarios x 3 seeds (10 s
      each), plus the cut-in on `default` (the only one of them that follows at 1.5 m,
      with room for a person between robot and target) x 3 seeds (12 s). Its report is
      committed under experiments/results/faults/.
    episodes:
      - {scenario: default, variant: WIDTH_GRR, seeds: [0, 1, 2], seconds: 10.0,
         faults: [drops_20, blackout_1s, latency_150ms, misses_15, misses_35, false_pos_1,
                  false_pos_3, jitter_10, illumination, motion_blur, odometry_drift]}
      - {scenario: default, variant: WIDTH_GRR, seeds: [0, 1, 2], seconds: 12.0, faults: [cut_in]}
      - {scenario: close_range, variant: WIDTH_GRR, seeds: [0, 1, 2], seconds: 10.0,
         faults: [drops_20, blackout_1s, latency_150ms, misses_15, misses_35, false_pos_1,
                  false_pos_3, jitter_10, illumination, motion_blur, odometry_drift]}
      - {scenario: room_lookalike, variant: WIDTH_GRR, seeds: [0, 1, 2], seconds: 10.0,
         faults: [drops_20, blackout_1s, latency_150ms, misses_15, misses_35, false_pos_1,
                  false_pos_3, jitter_10, illumination, motion_blur, odometry_drift]}
  react:
    description: >
      People who make way (sim/scenes/crowd_react.yaml: eleven people with react on around
      the target): the oracle and the paper's system, 30 s each; any contact with a person
      fails (collisions baselined at 0), at-fault ones by the fixed check.
    episodes:
      - {scenario: crowd_react, variant: oracle, seeds: [0]}
      - {scenario: crowd_react, variant: WIDTH_GRR, seeds: [0]}
