description: dim light; the target walks toward the robot, past it and away; a look-alike stands near
duration: 22.0
arena: {type: corridor, lighting: {intensity: 0.3}}
follow: {target: tara, distance: 1.0}
people:
  - name: tara
    body: mesh
    start: {x: 3.0, y: 0.0, yaw: 0.0}
    appearance: {top: navy, bottom: black}
    path:
      - {wait: 3.0}
      - {turn: 3.1416}
      - {to: [1.2, 0.0], speed: 0.8}
      - {wait: 2.0}
      - {turn: 0.0}
      - {to: [12.0, 0.0], speed: 1.0}
  - name: twin
    like: tara
    similarity: 1.0
    start: {x: 5.0, y: 1.0, yaw: 3.1416}
    path:
      - {wait: 22.0}
