description: >
  Corridor, robot waiting for 20 s: the target starts in front of the robot, steps to
  the left and walks ahead behind a pillar (hidden for a moment), turns into a side doorway (out of
  view) and comes back into the corridor, where a look-alike with a similar top (0.8)
  crosses between her and the robot; the robot then follows her. At the end she turns
  round and walks up to 0.8 m from the robot.
duration: 40.0
arena:
  type: corridor
  corridor:
    pillars: [[2.5, 0.57], [13.0, -0.8]]
    pillar_radius: 0.15
  lighting: {intensity: {uniform: [0.9, 1.1]}}
robot:
  start: {x: 0.0, y: -0.3, yaw: 0.0}
follow:
  target: alice
  distance: 1.5
  start_after: 20.0
people:
  - name: alice
    body: mesh
    appearance: {top: yellow, top_pattern: logo, pattern_colour: navy, bottom: grey}
    start: {x: 1.8, y: -0.3, yaw: 0.0}
    path:
      - {wait: 3.0}
      - {to: [1.8, 0.98], speed: 0.6}
      - {to: [6.0, 0.98], speed: 1.0}
      - {to: [6.0, 3.4], speed: 1.0}
      - {wait: 2.0}
      - {to: [6.0, 0.6], speed: 1.0}
      - {to: [11.0, 0.0], speed: 1.0}
      - {to: [14.5, 0.3], speed: 0.8}
      - {wait: 1.0}
      - {turn: 3.1416}
      - {wait: 1.0}
      - {approach_robot: 0.8, speed: 0.8}
      - {wait: 3.0}
  - name: dora
    body: mesh
    like: alice
    similarity: 0.8
    start: {x: 4.0, y: -0.95, yaw: 1.5708}
    path:
      - {wait: 16.0}
      - {to: [4.0, 0.9], speed: 0.9}
      - {to: [6.0, 0.95], speed: 0.9}
      - {to: [6.0, 3.4], speed: 0.9}
