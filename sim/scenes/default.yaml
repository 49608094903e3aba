description: >
  Demo: follow the target down a corridor with pillars while a look-alike (same
  trousers, different top) crosses between robot and target and a third person comes
  out of a side opening; the target pauses and walks on to the corridor's end.
duration: 36.0
arena:
  type: corridor
  lighting: {intensity: {uniform: [0.85, 1.15]}}
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
camera:
  resolution: [640, 360]
  fps: 15
  latency: 0.066
follow:
  target: alice
  distance: 1.5
people:
  - name: alice
    body: mesh
    height: 1.78
    shoulder_width: 0.51
    appearance: {top: red, top_pattern: stripes, pattern_colour: white, bottom: denim, hair_colour: hair_brown}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 2.0}
      - {to: [7.0, -0.3], speed: 0.75}
      - {to: [10.5, 0.6], speed: 0.75}
      - {to: [14.5, 0.0], speed: 0.75}
      - {wait: 3.0}
      - {to: [16.5, 0.3], speed: 0.6}
  - name: bob
    body: mesh
    like: alice
    similarity: 0.5
    start: {x: 6.0, y: 3.5, yaw: -1.5708}
    path:
      - {wait: 5.9}
      - {to: [6.0, 1.6], speed: 1.0}
      - {to: [7.6, -0.9], speed: 1.2}
      - {to: [11.0, -0.9], speed: 1.2}
      - {to: [11.0, -3.5], speed: 1.2}
  - name: carol
    body: mesh
    height: 1.80
    appearance: {top: green, top_pattern: checks, bottom: black, skin: skin_light, hair_colour: hair_blond}
    start: {x: 11.0, y: -3.5, yaw: 1.5708}
    speed_scale: {uniform: [0.8, 1.2]}
    path:
      - {wait: 6.0}
      - {to: [11.0, -0.2], speed: 1.0}
      - {to: [17.0, -0.2], speed: 0.9}
