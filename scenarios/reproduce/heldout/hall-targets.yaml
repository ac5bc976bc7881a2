# HELD OUT (issue 15, item 5): never used to choose anything; it only tests. The target stage
# of hall.yaml (that file's explore stage is this world without the targets), on its own so
# that a test can run it alone: the learning-off test of a brain that learnt hall.yaml from
# scratch, and (through shipped-hues.yaml) the geometry-transfer test of the shipped brain.
name: heldout-hall-targets
description: The target stage of hall.yaml.
classes:
  obstacle: {hue: 0.8, behaviour: repulsive}   # purple
  target: {hue: 0.5, behaviour: attractive}    # teal
curriculum:
  - name: hall-targets
    iterations: 2000
    repeat: 2
    start: {x: 3, y: 15, heading: 0}
    world:
      size: [40, 30]
      walls: obstacle
      objects:
        - {id: p1, class: obstacle, circle: {center: [9, 6], radius: 1.5}}
        - {id: p2, class: obstacle, circle: {center: [10, 22], radius: 0.5}}
        - {id: p3, class: obstacle, rect: {min: [16, 12], max: [19, 15]}}
        - {id: p4, class: obstacle, polygon: [[24, 4], [26, 3], [28, 4], [28, 6], [26, 7], [24, 6]]}
        - {id: p5, class: obstacle, circle: {center: [25, 24], radius: 1.0}}
        - {id: p6, class: obstacle, rect: {min: [31, 14], max: [31.8, 14.8]}}
        - {id: p7, class: obstacle, polygon: [[33, 22], [36, 22], [34.5, 26]]}
        - {id: p8, class: obstacle, circle: {center: [5, 26], radius: 0.7}}
        - {id: t1, class: target, circle: {center: [14, 3], radius: 1.2}}
        - {id: t2, class: target, rect: {min: [17, 23], max: [18.5, 24.5]}}
        - {id: t3, class: target, polygon: [[21, 16], [23, 16], [22, 18]]}
        - {id: t4, class: target, circle: {center: [36, 5], radius: 0.6}}
        - {id: t5, class: target, rect: {min: [30, 27], max: [32.5, 27.6]}}
        - {id: t6, class: target, circle: {center: [4, 10], radius: 0.9}}
