description: >
  Close range: the target stands 3 m ahead, back to the robot, while the robot waits
  4 s (feet in view, for Koide's initial-target rule); then she walks slowly down the
  floor with stops and the robot follows at 0.8 m, so her feet (and within about 1.4 m
  her neck) are out of view. A second person stands to the side. Width-based tracking
  keeps the target; height-based tracking cannot (the paper's close-range failure).
duration: 32.0
arena:
  type: open
follow:
  target: tom
  distance: 0.8
  start_after: 4.0
people:
  - name: tom
    body: mesh
    height: 1.78
    shoulder_width: 0.51
    appearance: {top: navy, top_pattern: stripes, pattern_colour: white, bottom: beige}
    start: {x: 3.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 4.0}
      - {to: [6.0, 0.2], speed: 0.4}
      - {wait: 2.0}
      - {to: [9.0, -0.2], speed: 0.4}
      - {wait: 2.0}
      - {to: [12.0, 0.0], speed: 0.4}
  - name: sam
    body: mesh
    appearance: {top: green, bottom: black, hair_colour: hair_blond}
    start: {x: 4.5, y: 2.2, yaw: -1.5708}
