description: following at 1.5 m across an open hall; people stop and stand in the robot's lane, the target walks round them
duration: 40.0
arena: {type: open}
follow: {target: tara, distance: 1.5}
people:
  - name: tara
    body: mesh
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    appearance: {top: purple, bottom: grey}
    path:
      - {wait: 2.0}
      - {to: [6.0, 0.0], speed: 0.8}
      - {to: [7.5, 1.2], speed: 0.8}
      - {to: [11.0, 1.2], speed: 0.8}
      - {to: [12.5, -0.5], speed: 0.8}
      - {to: [13.5, -3.0], speed: 0.8}
      - {to: [13.5, -8.0], speed: 0.8}
  - name: s1
    body: cylinder
    start: {x: 6.0, y: -4.0, yaw: 1.5708}
    appearance: {top: red, bottom: black}
    path:
      - {wait: 4.0}
      - {to: [6.5, -0.1], speed: 1.0}
      - {wait: 30.0}
  - name: s2
    body: mesh
    start: {x: 12.0, y: 4.0, yaw: -1.5708}
    appearance: {top: white, bottom: denim}
    path:
      - {wait: 14.0}
      - {to: [11.5, 0.2], speed: 1.0}
      - {wait: 30.0}
