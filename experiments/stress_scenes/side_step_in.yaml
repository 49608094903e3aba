description: >
  open floor; the robot follows her at 1.5 m at walking pace; a man standing to the right
  of its path walks straight across it and stops in it about 1 m ahead of the robot for
  3 s: he comes into the camera's view from its right side already in the robot's lane,
  his box cut by the image side
duration: 20.0
arena: {type: open}
follow: {target: amy, distance: 1.5}
people:
  - name: amy
    appearance: {top: teal, bottom: denim}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.0}
      - {to: [14.0, 0.0], speed: 0.7}
  - name: sid
    appearance: {top: grey, bottom: black}
    start: {x: 7.3, y: -1.6, yaw: 1.5708}
    path:
      - {wait: 8.0}
      - {to: [7.3, 0.0], speed: 1.2}
      - {wait: 3.0}
      - {to: [7.3, 1.8], speed: 1.2}
