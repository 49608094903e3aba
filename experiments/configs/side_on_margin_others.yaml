# The side-on range margin of side_on_margin.yaml for the other people in the robot's
# lane only: the target's own cap trusts her estimate, so the robot still follows as
# close as `distance`. The default since 4dcd0e2 (this file measured it before); see
# docs/pipeline.md.
# Use: mpf run SCENARIO --pipeline WIDTH_GRR --config experiments/configs/side_on_margin_others.yaml
controller:
  others_range_margin: 1.1
