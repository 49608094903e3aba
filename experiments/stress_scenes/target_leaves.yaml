description: the target walks out of view to the side at once and never comes back
duration: 12.0
arena: {type: room}
follow: {target: tara, distance: 1.0}
people:
  - name: tara
    body: mesh
    start: {x: 2.0, y: 0.0, yaw: 1.5708}
    appearance: {top: black, bottom: black}
    path:
      - {to: [2.0, 2.5], speed: 1.5}
      - {wait: 20.0}
