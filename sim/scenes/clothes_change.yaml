description: >
  Clothes change on the open floor: the target (white T-shirt, denim) stops after
  10 s and puts on a dark red jacket, walks on round a corner with the robot following
  at 1.5 m, and takes the jacket off again at a second stop about 22 s later. A
  distractor in the same trousers and the same red jacket walks a parallel line 2.5 m
  away, so after the change the jacketed distractor matches the new look better than
  the target's old samples do. Random: lighting, the jacket times, the distractor's speed.
duration: 40.0
arena:
  type: open
  lighting: {intensity: {uniform: [0.85, 1.15]}}
follow:
  target: alice
  distance: 1.5
people:
  - name: alice
    body: mesh
    height: 1.70
    appearance: {top: white, top_pattern: plain, bottom: denim, hair: long, hair_colour: hair_brown,
                 jacket: [0.45, 0.05, 0.08], jacket_on: false}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    events:
      - {at: {uniform: [10.8, 11.4]}, jacket: true}
      - {at: {uniform: [33.4, 34.0]}, jacket: false}
    path:
      - {wait: 1.5}
      - {to: [8.0, 0.0], speed: 0.7}
      - {wait: 3.0}
      - {to: [12.0, 2.5], speed: 0.7}
      - {to: [12.0, 7.0], speed: 0.7}
      - {to: [9.0, 8.5], speed: 0.7}
      - {wait: 3.0}
      - {to: [4.0, 8.5], speed: 0.7}
  - name: ivy
    body: mesh
    height: 1.66
    appearance: {top: green, bottom: denim, hair: long, hair_colour: hair_black,
                 jacket: [0.45, 0.05, 0.08]}
    start: {x: 14.5, y: -2.0, yaw: 1.5708}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 8.0}
      - {to: [14.5, 9.0], speed: 0.6}
      - {to: [10.0, 11.0], speed: 0.6}
