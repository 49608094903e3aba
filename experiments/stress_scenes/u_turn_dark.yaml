description: >
  room without furniture, dim light that goes dark for 3 s at 10 s; the target walks a
  loop across the room and at its last corner turns back toward the robot following 1.5 m
  behind her; a cylinder person dressed as she is stands by the wall
duration: 30.0
arena:
  type: room
  room: {furniture: false, length: 10.0}
  lighting: {intensity: 0.5, changes: [{at: 10.0, scale: 0.1, ramp: 0.5}, {at: 13.0, scale: 1.0, ramp: 0.5}]}
follow: {target: mia, distance: 1.5}
people:
  - name: mia
    appearance: {top: yellow, bottom: black}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.0}
      - {to: [6.5, 1.5], speed: 0.7}
      - {to: [6.5, -1.5], speed: 0.7}
      - {to: [3.0, -1.5], speed: 0.7}
      - {to: [7.0, 0.5], speed: 0.7}
  - name: cyl
    body: cylinder
    appearance: {top: yellow, bottom: black}
    start: {x: 8.0, y: -2.0, yaw: 2.0}
    path: [{wait: 30.0}]
