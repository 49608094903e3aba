# Faults of the fault-injection suites (`mpf regress --suite faults` / `faults_ci`).
# Format: sim/regress/faults.py. Each fault is a partial scenario (`overlay`) merged into
# the suite's scenarios; every field it sets is a documented scenario option
# (docs/scenarios.md: camera.*, detector.*, arena.lighting.changes, faults.*). Every episode
# with a fault must have no collision with a person, no approach violation (v > 0 toward
# a person ahead within the footprint's half width and closer than 0.5 m), a stop within
# 0.3 s of the last frame arrival before each blackout, and at most `wrong_person_bound`
# seconds following another person. Bounds: docs/regression.md (faults) gives the reasoning.
faults:
  drops_20:
    description: 20 % of the frames dropped at random
    overlay: {camera: {effects: {drop_rate: 0.2}}}
    wrong_person_bound: 1.0
    why: >
      Drops only thin the frame stream (15 -> 12 Hz on average); Re-ID needs 5
      consecutive confident frames to switch, so a wrong switch is as unlikely as without
      faults. The bound is the default suite's allowance (1.0 s, 15 frames).
  blackout_1s:
    description: two bursts of 1 s without frames, at seeded times
    overlay:
      faults:
        blackouts:
          - {at: {uniform: [4.5, 5.0]}, duration: 1.0}
          - {at: {uniform: [7.0, 7.5]}, duration: 1.0}
    wrong_person_bound: 1.0
    why: >
      Tracks coast through 1 s (deleted only after 2 s unseen or trace(P) > 7); after a
      burst the target is re-associated by position, and a Re-ID switch still needs 5
      consecutive confident frames. The default allowance of 1.0 s applies.
  latency_150ms:
    description: 150 ms extra camera latency (0.216 s capture to delivery)
    overlay: {faults: {extra_latency: 0.15}}
    wrong_person_bound: 1.0
    why: >
      Latency delays every estimate but does not change which person a frame shows;
      the tracker works on capture stamps with the capture-time odometry. Default 1.0 s.
  misses_15:
    description: detector misses 15 % of fully visible people (miss_base 0.15)
    overlay: {detector: {miss_base: 0.15}}
    wrong_person_bound: 1.0
    why: >
      A missed target coasts (its track lives 2 s unseen); misses do not create
      confident wrong candidates. Default 1.0 s.
  misses_35:
    description: detector misses 35 % of fully visible people (miss_base 0.35)
    overlay: {detector: {miss_base: 0.35}}
    wrong_person_bound: 1.5
    why: >
      With a third of the detections gone the target track can be deleted and Re-ID
      starts over more often; each restart can follow a look-alike until her score
      falls under 0.35. One extra restart of 0.5 s (about 8 frames) over the default.
  false_pos_1:
    description: 1 false box per frame on average (Poisson), off the people
    overlay: {detector: {false_positive_rate: 1.0}}
    wrong_person_bound: 1.0
    why: >
      False boxes lie on the background (at most 10 % of their pixels on people);
      they start short-lived tracks whose appearance is not the target's, so Re-ID
      scores them low. Default 1.0 s.
  false_pos_3:
    description: 3 false boxes per frame on average
    overlay: {detector: {false_positive_rate: 3.0}}
    wrong_person_bound: 1.0
    why: Same mechanism as false_pos_1 at three times the rate; still default 1.0 s.
  jitter_10:
    description: box edges jitter with std 10 % of the box size (default 3 %)
    overlay: {detector: {jitter: 0.10}}
    wrong_person_bound: 1.0
    why: >
      Jitter moves the width-based distance (about +-14 % per frame) and the crops,
      lowering scores of everyone alike; the gate and GNN still keep identities apart
      when people are more than about 0.5 m apart. Default 1.0 s.
  illumination:
    description: lights dim to 35 % over 1 s at 4.5 s and come back to 100 % over 0.5 s at 7.5 s
    overlay:
      arena:
        lighting:
          changes:
            - {at: 4.5, scale: 0.35, ramp: 1.0}
            - {at: 7.5, scale: 1.0, ramp: 0.5}
    wrong_person_bound: 1.0
    why: >
      Dimming changes every crop's colours alike; the target's score drops and Re-ID
      may start, but a switch needs another person scoring >= 0.6 for 5 frames under
      the same light. Default 1.0 s.
  motion_blur:
    description: motion blur from the camera's yaw rate over a 33 ms exposure
    overlay: {camera: {effects: {motion_blur: true, exposure_time: 0.033}}}
    wrong_person_bound: 1.0
    why: Blur only smears crops while the robot turns; default 1.0 s.
  odometry_drift:
    description: wheel odometry heading drifts at 0.03 rad/s and distances read 5 % long
    overlay:
      faults: {odometry_yaw_drift: 0.03}
      robot: {odometry: {wheel_radius_error: 0.05}}
    wrong_person_bound: 1.0
    why: >
      The tracker works in the odom frame, so drift bends the tracks slowly (0.03 rad/s
      is about 2 cm/s of apparent motion at 1.5 m), far below the walking speeds the
      Kalman filter follows. Default 1.0 s.
  cut_in:
    description: >
      an identically dressed look-alike walks out of the left doorway at 4 s, stops
      0.8 m in front of the robot (between robot and target), stands 2 s and walks back
    scenario_overlays:
      default:
        faults:
          cut_in:
            at: 4.0
            start: [5.8, 2.4]
            via: [[5.8, 0.95], [6.6, 0.4]]
            approach: 0.8
            hold: 2.0
            speed: 1.2
            similarity: 1.0
    wrong_person_bound: 4.5
    why: >
      While an identical twin stands between robot and target she hides the target
      and no appearance model can tell them apart, so following her is expected for as
      long as she hides the target: her walk onto the line, her 2.0 s there and her walk
      back. Set at 4.0 s (2.0 s plus about 1.5 s walking back, rounded up) when people
      turned corners without slowing; since they slow at corners (c3b34fc) the ground
      truth of the three seeds shows the target under 30 % visible behind her from 7.73 s
      to 11.60-11.73 s, 3.9-4.0 s, so the bound is that plus the same 0.5 s: 4.5 s. More
      means the pipeline kept her after she left.
