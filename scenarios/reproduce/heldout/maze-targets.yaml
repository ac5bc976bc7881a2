# HELD OUT (issue 15, item 5): never used to choose anything; it only tests. The target stage
# of maze.yaml (that file's explore stage is this world without the targets), on its own so
# that a test can run it alone: the learning-off test of a brain that learnt maze.yaml from
# scratch, and (through shipped-hues.yaml) the geometry-transfer test of the shipped brain.
name: heldout-maze-targets
description: The target stage of maze.yaml.
classes:
  obstacle: {hue: 0.1, behaviour: repulsive}   # red-orange
  target: {hue: 0.9, behaviour: attractive}    # magenta
curriculum:
  - name: maze-targets
    iterations: 2000
    repeat: 2
    start: {x: 2.5, y: 2.5, heading: 0}
    world:
      size: [30, 24]
      walls: obstacle
      objects:
        - {id: w1, class: obstacle, rect: {min: [6, 0], max: [6.3, 9]}}
        - {id: w2, class: obstacle, rect: {min: [6, 14], max: [6.3, 24]}}
        - {id: w3, class: obstacle, rect: {min: [12, 5], max: [12.3, 19]}}
        - {id: w4, class: obstacle, rect: {min: [12.3, 12], max: [20, 12.3]}}
        - {id: w5, class: obstacle, rect: {min: [18, 0], max: [18.3, 6]}}
        - {id: w6, class: obstacle, rect: {min: [18, 18], max: [18.3, 24]}}
        - {id: w7, class: obstacle, rect: {min: [24, 6], max: [24.3, 18]}}
        - {id: w8, class: obstacle, polygon: [[0, 18], [3.5, 18], [3.5, 18.3], [0, 18.3]]}
        - {id: post1, class: obstacle, rect: {min: [20.5, 20.5], max: [21.3, 21.3]}}
        - {id: post2, class: obstacle, circle: {center: [27, 3], radius: 0.6}}
        - {id: t1, class: target, circle: {center: [3, 10], radius: 0.8}}
        - {id: t2, class: target, rect: {min: [8.6, 20.6], max: [9.4, 21.4]}}
        - {id: t3, class: target, polygon: [[14.5, 2.5], [16, 2.5], [15.25, 3.8]]}
        - {id: t4, class: target, circle: {center: [15, 16], radius: 0.5}}
        - {id: t5, class: target, rect: {min: [21, 9], max: [22.5, 9.6]}}
        - {id: t6, class: target, circle: {center: [27, 21], radius: 1.0}}
