# Default parameter ranges of `mpf tune`: the following controller's gains.
# Keys are PipelineConfig paths; {low, high[, log]} for numbers, {choices: [...]} for any
# scalar. controller.distance is set per scenario (follow.distance) and cannot be tuned.
parameters:
  controller.distance_pid.kp: {low: 0.1, high: 3.0}
  controller.distance_pid.ki: {low: 0.0, high: 0.5}
  controller.distance_pid.kd: {low: 0.0, high: 0.5}
  controller.heading_pid.kp: {low: 0.3, high: 4.0}
  controller.heading_pid.ki: {low: 0.0, high: 0.5}
  controller.heading_pid.kd: {low: 0.0, high: 0.3}
  controller.feedforward: {low: 0.0, high: 1.5}
  controller.max_acc_v: {low: 0.2, high: 1.0}
# Perception noise of state mode (an assumption standing in for the tracker's error:
# the paper's width-based distance error stays below 0.5 m; the Kalman-filtered velocity
# is noisier than the position). hide_out_of_view: no estimate once she leaves the view.
state_noise:
  position_std: 0.1
  velocity_std: 0.15
  dropout: 0.05
  hide_out_of_view: true
# Weights of the episode cost J (sim/tune/objective.py); these are the defaults.
objective:
  distance_error: 1.0
  outside_band: 1.0
  band: 0.5
  lost: 1.0
  wrong_person: 1.0
  smoothness: 0.1
  collision: 100.0
