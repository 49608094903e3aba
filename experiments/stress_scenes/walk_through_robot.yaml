description: a person walks straight through the robot while the target walks away; the target starts 1 m ahead
duration: 20.0
arena: {type: open}
follow: {target: tara, distance: 1.2}
people:
  - name: tara
    body: cylinder
    start: {x: 1.0, y: 0.0, yaw: 0.0}
    appearance: {top: yellow, bottom: black}
    path:
      - {to: [9.0, 0.0], speed: 1.4}
      - {to: [9.0, 4.0], speed: 1.4}
  - name: wally
    body: mesh
    start: {x: 6.0, y: 0.3, yaw: 3.1416}
    appearance: {top: blue, bottom: denim}
    path:
      - {wait: 1.0}
      - {to: [-6.0, 0.3], speed: 1.2}
