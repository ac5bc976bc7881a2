# D13 probe: a 45-degree wedge the robot drives into (the walls meet at x = 28).
name: d13-wedge
seed: 1
description: An acute wedge, to see whether the reflex's hysteresis (D13) matters.
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: wedge
    iterations: 3000
    repeat: 1
    start: {x: 6, y: 10, heading: 0}
    world:
      size: [30, 20]
      walls: wall
      objects:
        - {id: upper, class: wall, polygon: [[4, 20], [30, 20], [30, 10.6], [28, 10.6]]}
        - {id: lower, class: wall, polygon: [[4, 0], [28, 9.4], [30, 9.4], [30, 0]]}
