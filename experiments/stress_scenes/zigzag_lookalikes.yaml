description: open floor; the target walks a zigzag away from the robot (turns of about 90 deg every 3-4 m), two look-alikes (0.8, 0.6) cross behind her
duration: 30.0
arena: {type: open, open: {size: 40.0}}
follow: {target: ana, distance: 1.5}
people:
  - name: ana
    appearance: {top: green, bottom: black, hair: long}
    start: {x: 2.0, y: 0.0, yaw: 0.0}
    path:
      - {wait: 1.0}
      - {to: [5.0, 1.5], speed: 0.9}
      - {to: [8.0, -1.5], speed: 0.9}
      - {to: [11.0, 1.5], speed: 0.9}
      - {to: [14.0, -1.5], speed: 0.9}
      - {to: [17.0, 0.0], speed: 0.9}
  - name: ben
    like: ana
    similarity: 0.8
    start: {x: 9.0, y: 6.0, yaw: -1.57}
    path:
      - {wait: 6.0}
      - {to: [9.5, -6.0], speed: 1.1}
  - name: cy
    like: ana
    similarity: 0.6
    start: {x: 13.0, y: -6.0, yaw: 1.57}
    path:
      - {wait: 9.0}
      - {to: [13.5, 6.0], speed: 1.0}
