description: >
  Long-term samples (the paper's GRR_SLT sampling strategy and its explanation of
  corridor1: a long stretch in which only the undiscriminating lower body is seen fills
  the short-term samples, and the target must be recognised again later with her whole
  body in view). The target (1.82 m, orange top with navy stripes, dark grey trousers)
  stands 2.5 m ahead, whole body in view, while the robot waits 3 s; then she strolls
  down a wide corridor (4.6 m) at 0.45 m/s for about 25 s and the robot follows at
  0.8 m, so her box is cut by the top and bottom of the image (her trousers and the hem
  of her top only). Look-alikes wearing her trousers (similarity 0.47-0.5: a top of
  another colour and pattern; her trousers, shoes, skin and hair within 0.03 in RGB)
  are in view: two walk beside her, about 1 m ahead and 1 m to either side, and two
  come the other way along the walls. Then she hurries ahead at 1.3 m/s (faster than
  the robot's 0.8 m/s) to about 4.5 m; three look-alikes step out of the side doorways
  behind her, 2-3 m ahead of the robot, and stand in its lane, backs to it, for 6-8 s:
  the robot stops behind them (its speed cap for people in its lane) and she, waiting
  7 s behind them, is hidden (visible fraction at most 0.03 while they stand). They
  step aside (two into the doorways, one hurries on ahead on the right) and she
  reappears about 4.5 m away with her whole body in view, walking on at 0.75 m/s while
  the robot closes slowly (still about 4 m at the end), among look-alikes in view: the
  one hurrying ahead, one waiting by the wall who then walks beside her, one coming
  the other way who turns into a doorway. Random: lighting, distractor heights and
  similarity, how long the group stands.
duration: 62.0
arena:
  type: corridor
  corridor:
    length: 42.0
    width: 4.6
    openings:
      - {x: 8.0, side: right, width: 1.6, depth: 3.0}
      - {x: 14.0, side: left, width: 1.6, depth: 3.0}
      - {x: 15.2, side: right, width: 1.6, depth: 3.0}
      - {x: 22.2, side: left, width: 2.0, depth: 3.0}
      - {x: 22.2, side: right, width: 2.0, depth: 3.0}
      - {x: 33.5, side: right, width: 1.6, depth: 3.0}
    pillars: []
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: maya
  distance: 0.8
  start_after: 3.0
people:
  # the target: initial whole-body view, ~25 s close following, a hurry to ~4.5 m,
  # 7 s hidden behind the group, whole body in view from ~48 s on
  - name: maya
    body: mesh
    height: 1.82
    shoulder_width: 0.46
    appearance: {top: orange, top_pattern: stripes, pattern_colour: navy, bottom: dark_grey,
                 hair: long, hair_colour: hair_brown}
    start: {x: 2.5, y: 0.0, yaw: 0.0}
    path:
      - {wait: 5.0}
      - {to: [14.0, 0.0], speed: 0.45}
      - {to: [25.8, 0.0], speed: 1.3}
      - {wait: 7.0}
      - {to: [39.0, 0.0], speed: 0.75}
  # close stretch: two look-alikes walk beside her (left, right), two come the other way
  - name: d1
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 3.8, y: 1.05, yaw: 0.0}
    path:
      - {wait: 5.0}
      - {to: [13.5, 1.05], speed: 0.45}
      - {to: [14.0, 1.9], speed: 0.45}
      - {to: [14.0, 4.8], speed: 0.6}
  - name: d2
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 8.0, y: -3.6, yaw: 1.5708}
    path:
      - {wait: 12.0}
      - {to: [8.0, -0.95], speed: 1.0}
      - {to: [14.6, -0.95], speed: 0.45}
      - {to: [15.2, -1.9], speed: 0.45}
      - {to: [15.2, -4.8], speed: 0.6}
  - name: d3
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 38.0, y: -1.8, yaw: 3.1416}
    path:
      - {wait: 4.0}
      - {to: [-1.0, -1.8], speed: 1.0}
  - name: d4
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 38.0, y: 1.9, yaw: 3.1416}
    path:
      - {wait: 14.0}
      - {to: [-1.0, 1.9], speed: 1.0}
  # the occluding group: out of the 22.2 m doorways behind her, standing in the robot's
  # lane (g1, g3 in front, g2 behind the gap between them) until the reappearance
  - name: g1
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 22.0, y: 3.4, yaw: -1.5708}
    path:
      - {wait: 34.6}
      - {to: [22.0, 1.5], speed: 1.0}
      - {to: [21.8, 0.35], speed: 1.0}
      - {turn: 0.0}
      - {wait: {uniform: [6.0, 6.8]}}
      - {to: [22.0, 1.6], speed: 0.8}
      - {to: [22.0, 3.6], speed: 0.8}
  - name: g3
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 21.8, y: -3.4, yaw: 1.5708}
    path:
      - {wait: 34.6}
      - {to: [21.8, -1.5], speed: 1.0}
      - {to: [21.8, -0.35], speed: 1.0}
      - {turn: 0.0}
      - {wait: {uniform: [6.0, 6.8]}}
      - {to: [22.0, -1.6], speed: 0.8}
      - {to: [22.0, -3.6], speed: 0.8}
  - name: g2
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 22.6, y: -3.4, yaw: 1.5708}
    path:
      - {wait: 35.0}
      - {to: [22.6, -1.5], speed: 1.0}
      - {to: [22.3, 0.0], speed: 1.0}
      - {turn: 0.0}
      - {wait: {uniform: [7.2, 8.0]}}
      - {to: [22.7, -0.8], speed: 1.0}
      - {to: [29.0, -1.1], speed: 1.2}
      - {to: [39.5, -1.1], speed: 0.75}
  # reappearance: a look-alike waiting by the wall walks on beside her; another comes
  # the other way and turns into the 33.5 m doorway (g2 hurries on ahead on the right)
  - name: h1
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 29.3, y: 1.2, yaw: -1.5708}
    path:
      - {wait: 51.0}
      - {to: [39.5, 1.2], speed: 0.75}
  - name: h2
    like: maya
    similarity: {uniform: [0.47, 0.5]}
    height: {uniform: [1.60, 1.85]}
    start: {x: 39.5, y: -1.9, yaw: 3.1416}
    path:
      - {wait: 46.0}
      - {to: [34.0, -1.9], speed: 0.9}
      - {to: [33.5, -2.6], speed: 0.9}
      - {to: [33.5, -4.8], speed: 0.9}
