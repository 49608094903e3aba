# Committed regression thresholds and the comparison of episodes against them.
#
# sim/regress/data/baseline.yaml::
#
#     suites:
#       SUITE:
#         - scenario: default
#           variant: WIDTH_GRR
#           metrics:
#             target_correct_ratio: {value: 0.95, better: higher, margin: 0.1}
#             collisions: {value: 0, better: lower, margin: 0}
#
# An episode passes a metric when ``value_ep >= value - margin`` (better: higher) or
# ``value_ep <= value + margin`` (better: lower); a missing (null) value fails. Every
# seed of an entry is held to the same threshold. ``--update-baseline`` stores, per
# entry and metric, the worst value over the run's seeds and keeps each margin already
# in the file (else the metric's default margin, DEFAULTS in
# sim/regress/baseline.py).
#
# Written by `mpf regress --update-baseline`; review the diff before committing.
suites:
  default:
  - scenario: default
    variant: WIDTH_GRR
    metrics:
      target_correct_ratio: {value: 0.9848, better: higher, margin: 0.1}
      wrong_person_seconds: {value: 0.0, better: lower, margin: 1.0}
      mean_follow_distance_error_m: {value: 0.1971, better: lower, margin: 0.15}
      collisions: {value: 0, better: lower, margin: 0.0}
  - scenario: close_range
    variant: WIDTH_GRR
    metrics:
      target_correct_ratio: {value: 0.9852, better: higher, margin: 0.1}
      wrong_person_seconds: {value: 0.0, better: lower, margin: 1.0}
      mean_follow_distance_error_m: {value: 1.0161, better: lower, margin: 0.15}
      collisions: {value: 0, better: lower, margin: 0.0}
  - scenario: default
    variant: oracle
    metrics:
      collisions: {value: 0, better: lower, margin: 0.0}
      min_person_distance_m: {value: 0.8433, better: higher, margin: 0.15}
      mean_follow_distance_error_m: {value: 0.0899, better: lower, margin: 0.15}
  smoke:
  - scenario: default
    variant: WIDTH_GRR
    metrics:
      target_correct_ratio: {value: 0.963, better: higher, margin: 0.1}
      wrong_person_seconds: {value: 0.0, better: lower, margin: 1.0}
      mean_follow_distance_error_m: {value: 0.1659, better: lower, margin: 0.15}
      collisions: {value: 0.0, better: lower, margin: 0.0}
  react:
  - scenario: crowd_react
    variant: oracle
    metrics:
      collisions: {value: 0, better: lower, margin: 0.0}
      min_person_distance_m: {value: 1.3791, better: higher, margin: 0.15}
      mean_follow_distance_error_m: {value: 0.0564, better: lower, margin: 0.15}
  - scenario: crowd_react
    variant: WIDTH_GRR
    metrics:
      target_correct_ratio: {value: 0.9933, better: higher, margin: 0.1}
      wrong_person_seconds: {value: 0.0, better: lower, margin: 1.0}
      mean_follow_distance_error_m: {value: 0.5783, better: lower, margin: 0.15}
      collisions: {value: 0, better: lower, margin: 0.0}
