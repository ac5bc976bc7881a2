# HELD OUT (issue 15, item 5): never used to choose anything; it only tests. The target stage
# of octagon.yaml (that file's explore stage is this world without the targets), on its own so
# that a test can run it alone: the learning-off test of a brain that learnt octagon.yaml from
# scratch, and (through shipped-hues.yaml) the geometry-transfer test of the shipped brain.
name: heldout-octagon-targets
description: The target stage of octagon.yaml.
classes:
  obstacle: {hue: 0.3, behaviour: repulsive}   # yellow-green
  target: {hue: 0.4, behaviour: attractive}    # green-cyan
curriculum:
  - name: octagon-targets
    iterations: 2000
    repeat: 2
    start: {x: 15, y: 3, heading: 30}
    world:
      size: [32, 32]
      walls: obstacle
      objects:
        - {id: c1, class: obstacle, polygon: [[0, 0], [9, 0], [0, 9]]}
        - {id: c2, class: obstacle, polygon: [[32, 0], [32, 9], [23, 0]]}
        - {id: c3, class: obstacle, polygon: [[32, 32], [23, 32], [32, 23]]}
        - {id: c4, class: obstacle, polygon: [[0, 32], [0, 23], [9, 32]]}
        - id: island
          class: obstacle
          polygon: [[14, 11], [18, 11], [21, 14], [21, 18], [18, 21], [14, 21], [11, 18], [11, 14]]
        - {id: stub1, class: obstacle, rect: {min: [4, 15.5], max: [8, 16.5]}}
        - {id: stub2, class: obstacle, circle: {center: [26, 16], radius: 0.8}}
        - {id: t1, class: target, circle: {center: [6, 11], radius: 0.7}}
        - {id: t2, class: target, rect: {min: [25, 9], max: [26.2, 10.2]}}
        - {id: t3, class: target, polygon: [[15, 26], [17, 26], [16, 27.7]]}
        - {id: t4, class: target, circle: {center: [26, 22], radius: 1.0}}
        - {id: t5, class: target, rect: {min: [6, 20], max: [7.6, 20.6]}}
