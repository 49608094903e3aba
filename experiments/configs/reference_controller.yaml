# The released reference code's following controller, as a pipeline config:
#   w = clip(0.1 * atan2(y, x), +-0.1 rad/s)
#   v = clip(0.1 * (x - 1.0), 0, 0.1 m/s), only while |bearing| < 45 deg; no reversing;
#   zero command when no target estimate for 0.5 s.
# Use: mpf run SCENARIO --pipeline WIDTH_GRR --config experiments/configs/reference_controller.yaml
controller:
  distance: 1.0
  distance_pid: {kp: 0.1, ki: 0.0, kd: 0.0, i_clamp: 0.0}
  heading_pid: {kp: 0.1, ki: 0.0, kd: 0.0, i_clamp: 0.0}
  feedforward: 0.0
  max_v: 0.1
  max_w: 0.1
  drive_bearing: 0.7853981633974483
  stale_after: 0.5
  stop_distance: 0.2
  reverse: false
