# Generalisation: a room the curriculum never showed, cluttered with blocks of several shapes,
# pillars and a few targets. Run it after training (evaluate) to see whether what was learnt
# transfers to unseen geometry.
name: transfer
seed: 2
description: Unseen cluttered rooms for generalisation tests.
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green
curriculum:
  - name: cluttered-room
    iterations: 3000
    start: {x: 3, y: 3, heading: 30}
    world:
      size: [36, 28]
      walls: wall
      objects:
        - {id: desk, class: wall, rect: {min: [8, 6], max: [14, 9]}}
        - {id: shelf, class: wall, rect: {min: [24, 0], max: [26, 8]}}
        - {id: sofa, class: wall, polygon: [[6, 16], [12, 14], [13, 18], [7, 20]]}
        - {id: table, class: wall, circle: {center: [20, 14], radius: 2.5}}
        - {id: cabinet, class: wall, polygon: [[28, 18], [32, 16], [34, 20], [31, 24], [27, 22]]}
        - {id: pillar1, class: wall, circle: {center: [16, 22], radius: 1}}
        - {id: pillar2, class: wall, circle: {center: [30, 11], radius: 1}}
        - {id: t1, class: food, circle: {center: [4, 24], radius: 0.7}}
        - {id: t2, class: food, circle: {center: [19, 4], radius: 0.7}}
        - {id: t3, class: food, circle: {center: [33, 5], radius: 0.7}}
        - {id: t4, class: food, circle: {center: [23, 25], radius: 0.7}}

  - name: pillar-forest
    iterations: 2000
    start: {x: 2, y: 14, heading: 0}
    world:
      size: [30, 28]
      walls: wall
      objects:
        - {id: p1, class: wall, circle: {center: [7, 7], radius: 1.2}}
        - {id: p2, class: wall, circle: {center: [7, 20], radius: 1.2}}
        - {id: p3, class: wall, circle: {center: [12, 13], radius: 1.2}}
        - {id: p4, class: wall, circle: {center: [17, 6], radius: 1.2}}
        - {id: p5, class: wall, circle: {center: [17, 21], radius: 1.2}}
        - {id: p6, class: wall, circle: {center: [22, 13], radius: 1.2}}
        - {id: t1, class: food, circle: {center: [26, 4], radius: 0.7}}
        - {id: t2, class: food, circle: {center: [26, 24], radius: 0.7}}
        - {id: t3, class: food, circle: {center: [14, 26], radius: 0.7}}
