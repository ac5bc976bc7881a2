# D13 probe: a dead-end slot 1.6 wide (the robot is 1.0 across), the robot starting inside it.
name: d13-slot
seed: 1
description: A dead-end slot, to see whether the reflex's hysteresis (D13) matters.
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: wedge
    iterations: 3000
    repeat: 1
    start: {x: 22, y: 10, heading: 0}
    world:
      size: [30, 20]
      walls: wall
      objects:
        - {id: upper, class: wall, polygon: [[4, 20], [30, 20], [30, 10.8], [20, 10.8]]}
        - {id: lower, class: wall, polygon: [[4, 0], [20, 9.2], [30, 9.2], [30, 0]]}
