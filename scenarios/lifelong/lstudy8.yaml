# Lifelong learning, held-out world (issue 16, round 8): never used to choose anything. Slate-blue
# rocks and a ridge repel, amber lamps attract; learnt from scratch. Written before any run of
# round 8; first run only at a confirmation (docs/notebook/lifelong-learning.md, round 8).
name: quarry
description: A quarry floor of broken rocks and a broken diagonal ridge; slate blue repels, amber attracts.
classes:
  rock: {hue: 0.64, behaviour: repulsive}     # slate blue
  lamp: {hue: 0.11, behaviour: attractive}    # amber
curriculum:
  - name: quarry
    iterations: 3000
    repeat: 10
    start: {x: 3, y: 3, heading: 45}
    world:
      size: [24, 24]
      walls: rock
      objects:
        - {id: ridge-a, class: rock, polygon: [[6, 14], [12, 9], [13, 10.2], [7, 15.2]]}
        - {id: ridge-b, class: rock, polygon: [[14.5, 7.5], [18, 4.5], [19, 5.6], [15.5, 8.6]]}
        - {id: rock1, class: rock, polygon: [[17, 15], [20, 14], [21, 17], [18.5, 18.5]]}
        - {id: rock2, class: rock, polygon: [[3, 19], [5.5, 18.5], [6, 21], [3.5, 21.5]]}
        - {id: rock3, class: rock, circle: {center: [10, 4], radius: 1.1}}
        - {id: rock4, class: rock, circle: {center: [20, 10], radius: 0.7}}
        - {id: block, class: rock, rect: {min: [11, 18], max: [13.5, 19.5]}}
        - {id: l1, class: lamp, circle: {center: [21.5, 2.5], radius: 0.5}}
        - {id: l2, class: lamp, circle: {center: [21.5, 21.5], radius: 0.5}}
        - {id: l3, class: lamp, circle: {center: [2.5, 12], radius: 0.5}}
        - {id: l4, class: lamp, circle: {center: [14, 13.5], radius: 0.5}}
        - {id: l5, class: lamp, circle: {center: [8.5, 21], radius: 0.5}}
