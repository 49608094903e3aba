description: >
  Analogue of the paper's lab_corridor (similarity +, long-term occlusion +, short-term
  occlusion ++, distance change +) in the lab_corridor arena: distractors with different
  tops and the target's trousers. While the robot waits, the target walks ahead and a
  colleague steps out of the lab and stands in the corridor between them for about 3 s
  (the long occlusion); then the robot follows her down the corridor while a man walks
  toward the robot on the other side of the corridor and back into the lab, and two
  people cross the junction just ahead of her (short crossings). Random: lighting, the
  distractors' heights and similarity, the passer-by's speed.
duration: 30.0
arena:
  type: lab_corridor
  lighting: {intensity: {uniform: [0.85, 1.15]}}
robot:
  start: {x: 0.0, y: -0.3, yaw: 0.0}
follow:
  target: alice
  distance: 1.5
  start_after: 9.5
people:
  - name: alice
    body: mesh
    height: 1.68
    appearance: {top: green, top_pattern: logo, pattern_colour: white, bottom: denim, hair: long, hair_colour: hair_blond}
    start: {x: 2.0, y: -0.3, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [8.0, -0.3], speed: 0.9}
      - {wait: 2.0}
      - {to: [16.8, -0.3], speed: 0.7}
      - {wait: 3.0}
  - name: lee
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.70, 1.85]}
    start: {x: 3.6, y: 2.0, yaw: -1.5708}
    path:
      - {wait: 3.0}
      - {to: [3.6, -0.3], speed: 0.9}
      - {turn: 0.0}
      - {wait: 2.5}
      - {to: [3.6, 2.0], speed: 0.9}
  - name: max
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.70, 1.90]}
    start: {x: 17.0, y: 0.8, yaw: 3.1416}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 10.0}
      - {to: [9.0, 0.8], speed: 1.0}
      - {to: [6.0, 1.8], speed: 1.0}
      - {to: [5.2, 1.8], speed: 1.0}
  - name: nina
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 14.0, y: 3.5, yaw: -1.5708}
    path:
      - {wait: 13.3}
      - {to: [14.0, -3.5], speed: 1.1}
  - name: oscar
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 15.5, y: -3.5, yaw: 1.5708}
    path:
      - {wait: 16.5}
      - {to: [15.5, 3.5], speed: 1.1}
