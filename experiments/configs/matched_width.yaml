# The width model's body width matched to the simulator's people: `shoulder_width`, the
# outer width across the shoulders and upper arms, defaults to 0.45 m
# (sim/humans/config.py), where the width model assumes the reference code's 0.55 m. A
# person 0.45 m wide reads 0.55 / 0.45 = 1.22x her true range, so at the paper's 1.0 m
# following distance the robot follows her about 0.8 m behind. A diagnostic of what that
# mismatch does, not a default (docs/results.md has the table it made).
# Use: mpf run SCENARIO --pipeline WIDTH_GRR --config experiments/configs/matched_width.yaml
width_tracker:
  observation:
    real_width: 0.45
