description: close following; the target stops short, turns round to face the robot, waits, turns back and walks on, three times
duration: 40.0
arena: {type: corridor, corridor: {length: 40.0, width: 4.0}}
follow: {target: tara, distance: 0.8, start_after: 2.0}
people:
  - name: tara
    body: mesh
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    appearance: {top: green, bottom: beige}
    path:
      - {wait: 2.0}
      - {to: [8.0, 0.0], speed: 0.9}
      - {turn: 3.1416}
      - {wait: {uniform: [1.0, 2.0]}}
      - {turn: 0.0}
      - {to: [14.0, 0.2], speed: 1.0}
      - {turn: 1.5708}
      - {wait: {uniform: [1.0, 2.0]}}
      - {turn: 0.0}
      - {to: [20.0, 0.0], speed: 1.1}
      - {turn: -2.5}
      - {wait: 2.0}
      - {turn: 0.0}
      - {to: [30.0, 0.0], speed: 0.8}
  - name: other
    like: tara
    similarity: 0.6
    start: {x: 24.0, y: 1.5, yaw: 3.1416}
    path:
      - {wait: 10.0}
      - {to: [-1.0, 1.5], speed: 0.9}
