description: >
  ICVS multi_crossings analogue on the open floor: the target walks slowly (0.5 m/s)
  straight ahead with the robot following at 2.5 m, and four people (one of them a
  look-alike, similarity about 0.8) cross between robot and target, each twice, eight
  crossings (at about 6-14 s and 21-29 s), at about 1.2 m in front of the robot. Random: the
  look-alike's similarity, lighting.
duration: 30.0
arena:
  type: open
  open: {size: 40.0}
  lighting: {intensity: {uniform: [0.9, 1.1]}}
follow:
  target: alice
  distance: 2.5
people:
  - name: alice
    body: mesh
    height: 1.7
    appearance: {top: yellow, top_pattern: stripes, pattern_colour: navy, bottom: black}
    start: {x: 3.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [18.0, 0.0], speed: 0.5}
  - name: ben
    body: mesh
    start: {x: 4.05, y: -4.0, yaw: 1.5708}
    appearance: {top: blue, bottom: beige}
    path:
      - {wait: 2.48}
      - {to: [4.05, 4.0], speed: 1.3}
      - {to: [11.69, 4.0], speed: 1.0}
      - {turn: -1.5708}
      - {to: [11.69, -4.0], speed: 1.3}
  - name: cleo
    body: mesh
    start: {x: 5.3, y: 4.0, yaw: -1.5708}
    appearance: {top: white, top_pattern: checks, pattern_colour: red, bottom: denim}
    path:
      - {wait: 4.98}
      - {to: [5.3, -4.0], speed: 1.3}
      - {to: [12.94, -4.0], speed: 1.0}
      - {turn: 1.5708}
      - {to: [12.94, 4.0], speed: 1.3}
  - name: dan
    body: mesh
    start: {x: 6.55, y: -4.0, yaw: 1.5708}
    appearance: {top: dark_grey, bottom: black, hair: long}
    path:
      - {wait: 7.48}
      - {to: [6.55, 4.0], speed: 1.3}
      - {to: [14.19, 4.0], speed: 1.0}
      - {turn: -1.5708}
      - {to: [14.19, -4.0], speed: 1.3}
  - name: eva
    body: mesh
    start: {x: 7.8, y: 4.0, yaw: -1.5708}
    like: alice
    similarity: {uniform: [0.7, 0.9]}
    path:
      - {wait: 9.98}
      - {to: [7.8, -4.0], speed: 1.3}
      - {to: [15.44, -4.0], speed: 1.0}
      - {turn: 1.5708}
      - {to: [15.44, 4.0], speed: 1.3}
