description: >
  Furnished room, everyone alike: the target has an identical twin (similarity 1.0)
  who crosses the room, and a cylinder person paces at the far end. The target walks
  round a bookcase, then comes back and walks up to 0.5 m from the robot.
duration: 35.0
arena:
  type: room
robot:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
follow:
  target: alice
  distance: 1.0
people:
  - name: alice
    body: mesh
    height: 1.72
    appearance: {top: teal, top_pattern: plain, bottom: black, hair: long, hair_colour: hair_black}
    start: {x: {uniform: [1.8, 2.2]}, y: {uniform: [-0.2, 0.2]}, yaw: 0.0}
    speed_scale: {uniform: [0.9, 1.1]}
    path:
      - {wait: 2.0}
      - {to: [4.8, 0.3], speed: 0.7}
      - {to: [4.8, 2.4], speed: 0.7}
      - {to: [1.0, 2.4], speed: 0.7}
      - {to: [0.5, 0.6], speed: 0.7}
      - {wait: 1.0}
      - {approach_robot: 0.5, speed: 0.6}
      - {wait: 3.0}
      - {to: [3.0, -0.3], speed: 0.7}
  - name: twin
    body: mesh
    like: alice
    similarity: 1.0
    start: {x: -0.8, y: -2.0, yaw: 0.0}
    path:
      - {wait: 8.0}
      - {to: [0.5, -0.8], speed: 1.0}
      - {to: [4.0, -0.2], speed: 1.0}
      - {wait: 3.0}
      - {to: [1.0, -0.6], speed: 1.0}
      - {to: [-0.6, -2.2], speed: 1.0}
  - name: carl
    body: cylinder
    shoulder_width: 0.5
    appearance: {top: orange, bottom: beige}
    start: {x: 5.95, y: 1.05, yaw: 1.5708}
    loop: true
    path:
      - {to: [5.95, 1.7], speed: 0.5}
      - {wait: 2.0}
      - {to: [5.95, 1.05], speed: 0.5}
      - {wait: 2.0}
