description: >
  The crowd of `crowd` (same arena, people, scripts and random draws: the target walks
  slowly through eleven others with the robot following at 1.5 m) but the eleven others
  make way: they keep to their scripts' waypoints and timing where they can and step
  around the robot and each other (react: social_force for the walkers who pass or walk
  beside, orca for the crossers, the standing pair and the look-alike). The target
  walks her script (react: none). Measures at-fault and not-at-fault contacts among
  people who react.
duration: 30.0
arena:
  type: open
  open: {size: 40.0}
  lighting: {intensity: {uniform: [0.9, 1.1]}}
follow:
  target: alice
  distance: 1.5
people:
  - name: alice
    body: mesh
    height: 1.70
    appearance: {top: pink, top_pattern: logo, pattern_colour: white, bottom: denim, hair: long}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.5}
      - {to: [17.0, 0.0], speed: 0.6}
  - name: p1
    react: social_force
    body: mesh
    appearance: {top: blue, bottom: black}
    start: {x: 16.0, y: 2.4, yaw: 3.1416}
    speed_scale: {uniform: [0.9, 1.1]}
    path: [{wait: 2.0}, {to: [-4.0, 2.4], speed: 0.9}]
  - name: p2
    react: social_force
    body: mesh
    appearance: {top: grey, top_pattern: stripes, pattern_colour: black, bottom: beige, hair: long}
    start: {x: 16.3, y: 3.0, yaw: 3.1416}
    speed_scale: {uniform: [0.9, 1.1]}
    path: [{wait: 2.0}, {to: [-4.0, 3.0], speed: 0.9}]
  - name: p3
    react: social_force
    body: mesh
    appearance: {top: olive, bottom: denim}
    start: {x: 14.0, y: -2.2, yaw: 3.1416}
    speed_scale: {uniform: [0.9, 1.1]}
    path: [{wait: 9.0}, {to: [-4.0, -2.2], speed: 1.0}]
  - name: p4
    react: social_force
    body: mesh
    appearance: {top: black, bottom: grey, hair: none}
    start: {x: 3.0, y: 1.4, yaw: 0.0}
    path: [{wait: 1.5}, {to: [18.0, 1.4], speed: 0.6}]
  - name: p5
    react: social_force
    body: mesh
    appearance: {top: light_blue, top_pattern: checks, bottom: navy}
    start: {x: 2.5, y: -1.4, yaw: 0.0}
    path: [{wait: 1.5}, {to: [18.0, -1.4], speed: 0.62}]
  - name: p6
    react: orca
    body: mesh
    appearance: {top: yellow, bottom: black}
    start: {x: 10.5, y: -7.0, yaw: 1.5708}
    path: [{wait: {uniform: [2.0, 2.5]}}, {to: [10.5, 7.0], speed: 1.1}]
  - name: p7
    react: orca
    body: mesh
    appearance: {top: red, top_pattern: checks, bottom: denim}
    start: {x: 14.5, y: 7.0, yaw: -1.5708}
    path: [{wait: {uniform: [11.0, 11.5]}}, {to: [14.5, -7.0], speed: 1.1}]
  - name: p8
    react: orca
    body: mesh
    appearance: {top: white, bottom: brown}
    start: {x: 9.0, y: -3.0, yaw: 0.3}
  - name: p9
    react: orca
    body: mesh
    appearance: {top: teal, bottom: beige, hair: long}
    start: {x: 9.7, y: -3.3, yaw: -2.8}
  - name: p10
    react: orca
    like: alice
    similarity: 0.5
    start: {x: 19.5, y: -2.1, yaw: 3.1416}
    path: [{wait: 6.0}, {to: [-4.0, -2.1], speed: 0.9}]
  - name: p11
    react: orca
    body: mesh
    appearance: {top: purple, bottom: black}
    start: {x: 17.5, y: -7.0, yaw: 1.5708}
    path: [{wait: {uniform: [15.5, 16.0]}}, {to: [17.5, 7.0], speed: 1.1}]
