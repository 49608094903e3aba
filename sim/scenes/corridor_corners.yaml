description: >
  ICVS corridor_corners analogue in an L-shaped corridor (the far end turns left into a
  3.4 m wide passage). The target walks down the corridor and round the corner into the
  passage with the robot following at 1.2 m, where a look-alike (similarity 0.8)
  stands; there she turns back, walks past the robot on its left (out of the camera's
  view for a few seconds) and back round the corner into the main corridor, so the
  robot has to turn round and find her again; the look-alike walks off up the passage.
  Random: lighting, the target's walking speed, the look-alike's wait.
duration: 40.0
arena:
  type: corridor
  corridor:
    length: 18.0
    width: 2.5
    openings:
      - {x: 6.0, side: right, width: 1.2, depth: 3.0}
      - {x: 14.0, side: left, width: 3.4, depth: 8.0}
    pillars: [[4.0, -0.9], [9.0, 0.9]]
    pillar_radius: 0.15
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: alice
  distance: 1.2
people:
  - name: alice
    body: mesh
    height: 1.75
    appearance: {top: orange, top_pattern: plain, bottom: grey, hair_colour: hair_brown}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    speed_scale: {uniform: [0.95, 1.05]}
    path:
      - {wait: 2.0}
      - {to: [14.8, -0.3], speed: 0.75}
      - {to: [14.8, 5.5], speed: 0.8}
      - {wait: 1.0}
      - {to: [13.7, 5.2], speed: 1.4}
      - {to: [13.7, 1.0], speed: 1.4}
      - {to: [12.8, -0.5], speed: 0.8}
      - {to: [4.0, -0.3], speed: 0.7}
  - name: bea
    like: alice
    similarity: 0.8
    start: {x: 13.2, y: 7.8, yaw: -1.5708}
    path:
      - {wait: {uniform: [26.0, 27.0]}}
      - {turn: 1.5708}
      - {to: [13.2, 8.9], speed: 0.5}
