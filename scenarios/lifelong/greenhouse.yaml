# Lifelong learning, held-out world (issue 16): never used to choose anything. Rows of teal
# planters repel, yellow fruit attracts; learnt from scratch.
name: greenhouse
description: Rows of planters with fruit between them; teal repels, yellow attracts.
classes:
  planter: {hue: 0.5, behaviour: repulsive}    # teal
  fruit: {hue: 0.15, behaviour: attractive}    # yellow
curriculum:
  - name: greenhouse
    iterations: 3000
    repeat: 10
    start: {x: 2, y: 2, heading: 0}
    world:
      size: [34, 26]
      walls: planter
      objects:
        - {id: row1, class: planter, rect: {min: [6, 5], max: [28, 6.5]}}
        - {id: row2, class: planter, rect: {min: [6, 12], max: [14, 13.5]}}
        - {id: row3, class: planter, rect: {min: [19, 12], max: [28, 13.5]}}
        - {id: row4, class: planter, rect: {min: [6, 19], max: [28, 20.5]}}
        - {id: tank, class: planter, circle: {center: [31, 22], radius: 1.2}}
        - {id: f1, class: fruit, circle: {center: [10, 9], radius: 0.6}}
        - {id: f2, class: fruit, circle: {center: [24, 9], radius: 0.6}}
        - {id: f3, class: fruit, circle: {center: [16.5, 13], radius: 0.6}}
        - {id: f4, class: fruit, circle: {center: [10, 16], radius: 0.6}}
        - {id: f5, class: fruit, circle: {center: [25, 16.5], radius: 0.6}}
        - {id: f6, class: fruit, circle: {center: [17, 23], radius: 0.6}}
