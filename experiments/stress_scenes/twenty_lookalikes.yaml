description: twenty look-alikes around the target in an open space
duration: 25.0
arena:
  type: open
follow:
  target: tara
  distance: 1.5
people:
- name: tara
  body: mesh
  start:
    x: 2.0
    y: 0.0
    yaw: 0.0
  appearance:
    top: orange
    bottom: navy
  path:
  - wait: 2.0
  - to:
    - 12.0
    - 0.5
    speed: 0.7
- name: p0
  body: cylinder
  like: tara
  similarity: 0.5
  start:
    x: 3.0
    y: -2.0
    yaw: 0.0
  path:
  - wait: 1.0
  - to:
    - 10.0
    - -2.0
    speed: 0.6
- name: p1
  body: mesh
  like: tara
  similarity: 0.52
  start:
    x: 4.2
    y: -2.0
    yaw: 0.0
  path:
  - wait: 1.3
  - to:
    - 11.0
    - -2.0
    speed: 0.63
- name: p2
  body: mesh
  like: tara
  similarity: 0.54
  start:
    x: 5.4
    y: -2.0
    yaw: 0.0
  path:
  - wait: 1.6
  - to:
    - 12.0
    - -2.0
    speed: 0.6599999999999999
- name: p3
  body: cylinder
  like: tara
  similarity: 0.56
  start:
    x: 6.6
    y: -2.0
    yaw: 0.0
  path:
  - wait: 1.9
  - to:
    - 13.0
    - -2.0
    speed: 0.69
- name: p4
  body: mesh
  like: tara
  similarity: 0.58
  start:
    x: 7.8
    y: -2.0
    yaw: 0.0
  path:
  - wait: 2.2
  - to:
    - 14.0
    - -2.0
    speed: 0.72
- name: p5
  body: mesh
  like: tara
  similarity: 0.6
  start:
    x: 3.0
    y: -0.8999999999999999
    yaw: 0.0
  path:
  - wait: 2.5
  - to:
    - 10.0
    - -0.8999999999999999
    speed: 0.75
- name: p6
  body: cylinder
  like: tara
  similarity: 0.62
  start:
    x: 4.2
    y: -0.8999999999999999
    yaw: 0.0
  path:
  - wait: 2.8
  - to:
    - 11.0
    - -0.8999999999999999
    speed: 0.78
- name: p7
  body: mesh
  like: tara
  similarity: 0.64
  start:
    x: 5.4
    y: -0.8999999999999999
    yaw: 0.0
  path:
  - wait: 3.1
  - to:
    - 12.0
    - -0.8999999999999999
    speed: 0.8099999999999999
- name: p8
  body: mesh
  like: tara
  similarity: 0.66
  start:
    x: 6.6
    y: -0.8999999999999999
    yaw: 0.0
  path:
  - wait: 3.4
  - to:
    - 13.0
    - -0.8999999999999999
    speed: 0.84
- name: p9
  body: cylinder
  like: tara
  similarity: 0.6799999999999999
  start:
    x: 7.8
    y: -0.8999999999999999
    yaw: 0.0
  path:
  - wait: 3.6999999999999997
  - to:
    - 14.0
    - -0.8999999999999999
    speed: 0.87
- name: p10
  body: mesh
  like: tara
  similarity: 0.7
  start:
    x: 3.0
    y: 0.20000000000000018
    yaw: 0.0
  path:
  - wait: 4.0
  - to:
    - 10.0
    - 0.20000000000000018
    speed: 0.8999999999999999
- name: p11
  body: mesh
  like: tara
  similarity: 0.72
  start:
    x: 4.2
    y: 0.20000000000000018
    yaw: 0.0
  path:
  - wait: 4.3
  - to:
    - 11.0
    - 0.20000000000000018
    speed: 0.9299999999999999
- name: p12
  body: cylinder
  like: tara
  similarity: 0.74
  start:
    x: 5.4
    y: 0.20000000000000018
    yaw: 0.0
  path:
  - wait: 4.6
  - to:
    - 12.0
    - 0.20000000000000018
    speed: 0.96
- name: p13
  body: mesh
  like: tara
  similarity: 0.76
  start:
    x: 6.6
    y: 0.20000000000000018
    yaw: 0.0
  path:
  - wait: 4.9
  - to:
    - 13.0
    - 0.20000000000000018
    speed: 0.99
- name: p14
  body: mesh
  like: tara
  similarity: 0.78
  start:
    x: 7.8
    y: 0.20000000000000018
    yaw: 0.0
  path:
  - wait: 5.2
  - to:
    - 14.0
    - 0.20000000000000018
    speed: 1.02
- name: p15
  body: cylinder
  like: tara
  similarity: 0.8
  start:
    x: 3.0
    y: 1.3000000000000003
    yaw: 0.0
  path:
  - wait: 5.5
  - to:
    - 10.0
    - 1.3000000000000003
    speed: 1.0499999999999998
- name: p16
  body: mesh
  like: tara
  similarity: 0.8200000000000001
  start:
    x: 4.2
    y: 1.3000000000000003
    yaw: 0.0
  path:
  - wait: 5.8
  - to:
    - 11.0
    - 1.3000000000000003
    speed: 1.08
- name: p17
  body: mesh
  like: tara
  similarity: 0.8400000000000001
  start:
    x: 5.4
    y: 1.3000000000000003
    yaw: 0.0
  path:
  - wait: 6.1
  - to:
    - 12.0
    - 1.3000000000000003
    speed: 1.1099999999999999
- name: p18
  body: cylinder
  like: tara
  similarity: 0.86
  start:
    x: 6.6
    y: 1.3000000000000003
    yaw: 0.0
  path:
  - wait: 6.3999999999999995
  - to:
    - 13.0
    - 1.3000000000000003
    speed: 1.1400000000000001
- name: p19
  body: mesh
  like: tara
  similarity: 0.88
  start:
    x: 7.8
    y: 1.3000000000000003
    yaw: 0.0
  path:
  - wait: 6.7
  - to:
    - 14.0
    - 1.3000000000000003
    speed: 1.17
