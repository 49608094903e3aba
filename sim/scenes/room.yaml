description: >
  Analogue of the paper's room (similarity ++, long-term occlusion ++, short-term
  occlusion -, distance change +) in the furnished room: everyone is dressed alike (two
  identical twins of the target, similarity 1.0) and the target is hidden twice for
  several seconds. While the robot waits, she walks to the far end and one twin steps
  in between and stands there; the robot then follows her (2.0 m following distance)
  and, while she stands by the sofa, the other twin comes round the bookcase and
  stands between them; at the end she walks up to the robot and back. Random: start
  pose of the target, lighting, her final wait.
duration: 36.0
arena:
  type: room
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: alice
  distance: 2.0
  start_after: 11.0
people:
  - name: alice
    body: mesh
    height: 1.72
    appearance: {top: teal, top_pattern: plain, bottom: black, hair: long, hair_colour: hair_black}
    start: {x: {uniform: [1.9, 2.1]}, y: {uniform: [-0.1, 0.1]}, yaw: 0.0}
    path:
      - {wait: 2.0}
      - {to: [4.8, 0.0], speed: 0.6}
      - {wait: 17.5}
      - {turn: 3.1416}
      - {approach_robot: 1.2, speed: 0.6}
      - {wait: {uniform: [1.5, 2.5]}}
      - {turn: 0.0}
      - {to: [4.8, 0.0], speed: 0.6}
  - name: twin
    like: alice
    similarity: 1.0
    start: {x: 0.6, y: 2.3, yaw: -0.9}
    path:
      - {wait: 2.5}
      - {to: [2.2, 0.1], speed: 0.8}
      - {turn: 0.0}
      - {wait: 3.5}
      - {to: [2.2, 2.2], speed: 0.8}
      - {to: [-0.5, 2.2], speed: 0.8}
  - name: tess
    like: alice
    similarity: 1.0
    start: {x: 4.4, y: 2.4, yaw: 3.1416}
    path:
      - {wait: 16.0}
      - {to: [4.1, 1.0], speed: 0.6}
      - {to: [3.8, 0.05], speed: 0.6}
      - {turn: 0.0}
      - {wait: 4.0}
      - {to: [4.1, 1.0], speed: 0.6}
      - {to: [4.4, 2.4], speed: 0.6}
