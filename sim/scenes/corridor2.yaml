description: >
  Analogue of the paper's corridor2 (similarity +, long-term occlusion +, short-term
  occlusion ++, distance change ++): distractors with different tops and the target's
  trousers. While the robot waits, the target walks away to about 8 m and a distractor
  steps in between and stands there for about 4 s (the long occlusion); then she turns
  and walks back up to 1.2 m from the robot, and walks away again with the robot
  following. People cross the corridor from doorway to doorway between robot and target
  and behind her (short occlusions, mutual crossings). Random: lighting, distractor
  heights and similarity, the walking speed of the people crossing behind the target.
duration: 40.0
arena:
  type: corridor
  corridor:
    length: 30.0
    width: 3.0
    openings:
      - {x: 4.0, side: right, width: 1.6, depth: 3.0}
      - {x: 6.5, side: left, width: 1.6, depth: 3.0}
      - {x: 6.5, side: right, width: 1.6, depth: 3.0}
      - {x: 11.0, side: left, width: 1.6, depth: 3.0}
      - {x: 11.0, side: right, width: 1.6, depth: 3.0}
      - {x: 19.0, side: left, width: 1.6, depth: 3.0}
      - {x: 19.0, side: right, width: 1.6, depth: 3.0}
    pillars: [[9.0, 1.2], [15.0, -1.2], [23.0, 1.2]]
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: alice
  distance: 1.5
  start_after: 9.0
people:
  - name: alice
    body: mesh
    height: 1.70
    shoulder_width: 0.46
    appearance: {top: light_blue, top_pattern: checks, pattern_colour: navy, bottom: black, hair: long}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 2.0}
      - {to: [8.5, 0.0], speed: 1.0}
      - {wait: 1.0}
      - {turn: 3.1416}
      - {approach_robot: 1.2, speed: 0.8}
      - {wait: 1.5}
      - {turn: 0.0}
      - {to: [26.0, 0.0], speed: 0.7}
  - name: bob
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.70, 1.85]}
    start: {x: 4.0, y: -2.2, yaw: 1.5708}
    path:
      - {wait: 5.0}
      - {to: [4.0, 0.0], speed: 0.9}
      - {turn: 0.0}
      - {wait: 3.0}
      - {to: [4.0, -3.5], speed: 0.9}
  - name: cara
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.60, 1.75]}
    start: {x: 6.5, y: 2.4, yaw: -1.5708}
    path:
      - {wait: 6.0}
      - {to: [6.5, -3.4], speed: 1.1}
  - name: dave
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 11.0, y: -2.4, yaw: 1.5708}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 8.0}
      - {to: [11.0, 3.4], speed: 1.1}
  - name: erin
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 6.5, y: 3.4, yaw: -1.5708}
    path:
      - {wait: 8.6}
      - {to: [6.5, -2.4], speed: 1.1}
  - name: finn
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 19.3, y: 2.4, yaw: -1.5708}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 34.0}
      - {to: [19.3, -3.4], speed: 1.1}
  - name: gina
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 18.7, y: -2.4, yaw: 1.5708}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 30.5}
      - {to: [18.7, 3.4], speed: 1.1}
