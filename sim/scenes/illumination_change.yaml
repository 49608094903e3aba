description: >
  Illumination change: following the target down the corridor, the lights dim to 0.3
  of their level over 2 s at about 10 s and come back over 2 s at about 20 s (the
  camera's gain is fixed, so the images darken and colours flatten), while a look-alike
  with a similar top (similarity 0.8) comes out of the far side passage and walks
  toward the robot along the other side of the corridor, and a third person steps out
  of a doorway ahead of her and crosses into the far side passage. Random: the times of both changes, the base lighting, the look-alike's wait.
duration: 32.0
arena:
  type: corridor
  corridor:
    pillars: [[4.0, -1.0], [9.0, -1.0]]
    pillar_radius: 0.15
  lighting:
    intensity: {uniform: [0.9, 1.1]}
    changes:
      - {at: {uniform: [9.0, 11.0]}, scale: 0.3, ramp: 2.0}
      - {at: {uniform: [19.0, 21.0]}, scale: 1.0, ramp: 2.0}
robot:
  start: {x: 0.0, y: -0.4, yaw: 0.0}
follow:
  target: alice
  distance: 1.5
people:
  - name: alice
    body: mesh
    height: 1.76
    appearance: {top: purple, top_pattern: stripes, pattern_colour: white, bottom: black}
    start: {x: 2.0, y: -0.4, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [16.5, -0.4], speed: 0.6}
      - {wait: 3.0}
  - name: lia
    like: alice
    similarity: 0.8
    start: {x: 15.5, y: 2.5, yaw: -1.5708}
    path:
      - {wait: {uniform: [7.0, 8.0]}}
      - {to: [14.5, 0.8], speed: 0.8}
      - {to: [6.0, 0.8], speed: 0.8}
      - {to: [6.0, 3.4], speed: 0.8}
  - name: omar
    body: mesh
    appearance: {top: orange, bottom: brown}
    start: {x: 11.0, y: -3.5, yaw: 1.5708}
    path:
      - {wait: 11.0}
      - {to: [11.0, -0.7], speed: 1.0}
      - {to: [14.0, -0.5], speed: 1.0}
      - {to: [15.5, 3.0], speed: 1.0}
