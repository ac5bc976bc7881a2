# Repulsive blocks and seven attractive targets, as in the paper's Fig. 6 (d): the robot must learn
# to seek what it can capture while still avoiding the blocks. Captured targets return every pass.
name: targets
seed: 1
description: Target seeking among repulsive blocks (paper Fig. 6 d).
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green
curriculum:
  - name: targets
    iterations: 3000
    repeat: 3
    start: {x: 4, y: 4, heading: 45}
    world:
      size: [40, 30]
      walls: wall
      objects:
        - {id: b1, class: wall, rect: {min: [10, 8], max: [14, 22]}}
        - {id: b2, class: wall, rect: {min: [20, 0], max: [23, 10]}}
        - {id: b3, class: wall, rect: {min: [20, 20], max: [23, 30]}}
        - {id: b4, class: wall, rect: {min: [28, 10], max: [34, 14]}}
        - {id: b5, class: wall, polygon: [[30, 20], [36, 24], [30, 26]]}
        - {id: t1, class: food, circle: {center: [6, 20], radius: 0.7}}
        - {id: t2, class: food, circle: {center: [17, 4], radius: 0.7}}
        - {id: t3, class: food, circle: {center: [17, 26], radius: 0.7}}
        - {id: t4, class: food, circle: {center: [26, 15], radius: 0.7}}
        - {id: t5, class: food, circle: {center: [37, 6], radius: 0.7}}
        - {id: t6, class: food, circle: {center: [37, 27], radius: 0.7}}
        - {id: t7, class: food, circle: {center: [31, 17], radius: 0.7}}
