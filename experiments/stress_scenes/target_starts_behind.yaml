description: the target starts behind the robot and walks past it; two people in view ahead
duration: 20.0
arena: {type: open}
follow: {target: tara, distance: 1.5}
people:
  - name: tara
    body: mesh
    start: {x: -2.0, y: 0.8, yaw: 0.0}
    appearance: {top: red, bottom: denim}
    path:
      - {to: [6.0, 0.8], speed: 1.0}
      - {to: [10.0, -2.0], speed: 1.0}
  - name: sam
    body: mesh
    like: tara
    similarity: 0.9
    start: {x: 3.0, y: -1.0, yaw: 0.0}
    path:
      - {wait: 3.0}
      - {to: [8.0, -1.0], speed: 0.8}
  - name: ann
    body: cylinder
    start: {x: 2.5, y: 1.5, yaw: 0.0}
    appearance: {top: white, bottom: white}
    path:
      - {wait: 20.0}
