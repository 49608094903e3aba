description: >
  Analogue of the paper's corridor1 (similarity +, long-term occlusion +++, short-term
  occlusion -, distance change +): two long, severe occlusions of the target by groups of
  distractors with different tops and the target's trousers (look-alikes at similarity
  about 0.5). The target starts alone in front of the robot; a group of three steps out
  of two side doorways behind her and walks down the corridor between her and the robot
  for about 7 s before turning off into further doorways; later, while the target waits
  by a doorway, three people step in between and stand there, backs to the robot, for about 4 s. The robot
  follows at 2.5 m (room for the groups in between; the followers do no obstacle
  avoidance). Random: lighting, distractor heights and similarity, the target's last wait.
duration: 44.0
arena:
  type: corridor
  corridor:
    length: 30.0
    width: 3.0
    openings:
      - {x: 2.5, side: left, width: 1.6, depth: 3.0}
      - {x: 2.5, side: right, width: 1.6, depth: 3.0}
      - {x: 11.0, side: left, width: 2.0, depth: 3.0}
      - {x: 11.0, side: right, width: 2.0, depth: 3.0}
      - {x: 21.0, side: left, width: 1.6, depth: 3.0}
      - {x: 21.0, side: right, width: 1.6, depth: 3.0}
    pillars: [[6.0, -1.2], [15.0, 1.2], [25.0, -1.2]]
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: alice
  distance: 2.5
  start_after: 6.0
people:
  - name: alice
    body: mesh
    height: 1.74
    shoulder_width: 0.48
    appearance: {top: red, top_pattern: stripes, pattern_colour: white, bottom: denim}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [22.4, 0.0], speed: 0.7}
      - {wait: {uniform: [8.0, 9.0]}}
      - {to: [27.0, 0.0], speed: 0.7}
  - name: bob
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.70, 1.85]}
    start: {x: 2.5, y: 2.0, yaw: -1.5708}
    path:
      - {wait: 3.5}
      - {to: [2.5, 0.0], speed: 0.8}
      - {turn: 0.0}
      - {to: [9.0, 0.0], speed: 0.75}
      - {to: [11.4, 1.0], speed: 0.75}
      - {to: [11.4, 3.6], speed: 0.75}
  - name: cara
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.60, 1.75]}
    start: {x: 2.5, y: 2.6, yaw: -1.5708}
    path:
      - {wait: 3.9}
      - {to: [2.5, 0.45], speed: 0.8}
      - {turn: 0.0}
      - {to: [9.0, 0.45], speed: 0.75}
      - {to: [10.4, 1.4], speed: 0.75}
      - {to: [10.4, 3.8], speed: 0.75}
  - name: dave
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    height: {uniform: [1.70, 1.90]}
    start: {x: 2.5, y: -2.6, yaw: 1.5708}
    path:
      - {wait: 3.0}
      - {to: [2.5, -0.45], speed: 0.8}
      - {turn: 0.0}
      - {to: [9.0, -0.45], speed: 0.75}
      - {to: [11.0, -1.2], speed: 0.75}
      - {to: [11.0, -3.8], speed: 0.75}
  - name: erin
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 21.0, y: -2.2, yaw: 1.5708}
    path:
      - {wait: 28.5}
      - {to: [21.0, -0.23], speed: 0.8}
      - {turn: 0.0}
      - {wait: 4.0}
      - {to: [21.0, -3.6], speed: 0.8}
  - name: finn
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 21.0, y: 2.2, yaw: -1.5708}
    path:
      - {wait: 28.5}
      - {to: [21.0, 0.23], speed: 0.8}
      - {turn: 0.0}
      - {wait: 4.0}
      - {to: [21.0, 3.6], speed: 0.8}
  - name: gus
    like: alice
    similarity: {uniform: [0.4, 0.6]}
    start: {x: 21.4, y: 2.6, yaw: -1.5708}
    path:
      - {wait: 29.0}
      - {to: [21.4, 0.0], speed: 0.8}
      - {turn: 0.0}
      - {wait: 3.5}
      - {to: [21.4, 2.6], speed: 0.8}
