description: >
  Tracking accuracy over distance (the analogue of the paper's motion-capture set): the
  robot stands still for the whole episode while the target walks straight out from
  0.5 m to 7 m in front of it and back, with a sideways step at each end; compare the
  pipeline's distance estimate (frames.csv) with the ground truth per 1 m bin.
duration: 40.0
arena:
  type: open
follow:
  target: ann
  distance: 1.5
  start_after: 40.0
people:
  - name: ann
    body: mesh
    height: 1.72
    shoulder_width: 0.48
    appearance: {top: purple, top_pattern: checks, pattern_colour: white, bottom: black}
    start: {x: 0.5, y: 0.0, yaw: 0.0}
    path:
      - {wait: 3.0}
      - {to: [7.0, 0.0], speed: 0.6}
      - {to: [7.0, 1.0], speed: 0.5}
      - {turn: 3.1416}
      - {to: [1.2, 0.6], speed: 0.6}
      - {to: [0.6, -0.2], speed: 0.4}
