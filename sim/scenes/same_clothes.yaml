description: >
  ICVS same_clothes analogue: two people dressed exactly like the target (similarity
  1.0) walk near her down a wide corridor. One walks beside her, about 1.2 m to her
  left, for 10 s, then pulls ahead, walks on about 2 m in front of her in the same
  line and turns off into a side doorway; the other walks toward the robot along the
  left side and passes it. Appearance alone
  cannot tell them apart: position and motion must. Random: lighting, the twins'
  walking speeds.
duration: 36.0
arena:
  type: corridor
  corridor:
    length: 30.0
    width: 3.0
    openings:
      - {x: 19.0, side: left, width: 1.6, depth: 3.0}
    pillars: [[7.0, -1.2], [16.0, -1.2], [23.0, -1.2]]
  lighting: {intensity: {uniform: [0.85, 1.15]}}
robot:
  start: {x: 0.0, y: -0.5, yaw: 0.0}
follow:
  target: alice
  distance: 1.5
people:
  - name: alice
    body: mesh
    height: 1.72
    appearance: {top: navy, top_pattern: plain, bottom: beige, hair: short, hair_colour: hair_black}
    start: {x: 2.0, y: -0.5, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [26.0, -0.5], speed: 0.7}
  - name: tina
    like: alice
    similarity: 1.0
    start: {x: 3.0, y: 0.7, yaw: 0.0}
    speed_scale: {uniform: [0.97, 1.03]}
    path:
      - {wait: 1.5}
      - {to: [10.0, 0.7], speed: 0.7}
      - {to: [13.0, 0.7], speed: 1.0}
      - {to: [15.0, -0.3], speed: 0.8}
      - {to: [18.4, -0.3], speed: 0.7}
      - {to: [19.0, 1.0], speed: 0.7}
      - {to: [19.0, 3.6], speed: 0.7}
  - name: tara
    like: alice
    similarity: 1.0
    start: {x: 25.0, y: 0.85, yaw: 3.1416}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 4.0}
      - {to: [0.5, 0.85], speed: 0.8}
