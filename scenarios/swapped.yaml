# Colour meanings swapped: green (hue 0.333) is now repulsive and blue (hue 0.667) attractive. The
# brain sees only hues, so it must learn the opposite association from contacts; nothing in colornav
# is tied to a particular colour. Geometry as in corridors.yaml (wide ring) and targets.yaml.
name: swapped
seed: 1
description: The corridor and target worlds with the hue meanings swapped.
classes:
  obstacle: {hue: 0.333, behaviour: repulsive}   # green
  goal: {hue: 0.667, behaviour: attractive}      # blue
curriculum:
  - name: wide-ring
    iterations: 3000
    repeat: 2
    start: {x: 3, y: 15, heading: 90}
    world:
      size: [40, 30]
      walls: obstacle
      objects:
        - {id: island, class: obstacle, rect: {min: [6, 6], max: [34, 24]}}

  - name: targets
    iterations: 3000
    repeat: 3
    start: {x: 4, y: 4, heading: 45}
    world:
      size: [40, 30]
      walls: obstacle
      objects:
        - {id: b1, class: obstacle, rect: {min: [10, 8], max: [14, 22]}}
        - {id: b2, class: obstacle, rect: {min: [20, 0], max: [23, 10]}}
        - {id: b3, class: obstacle, rect: {min: [20, 20], max: [23, 30]}}
        - {id: b4, class: obstacle, rect: {min: [28, 10], max: [34, 14]}}
        - {id: b5, class: obstacle, polygon: [[30, 20], [36, 24], [30, 26]]}
        - {id: t1, class: goal, circle: {center: [6, 20], radius: 0.7}}
        - {id: t2, class: goal, circle: {center: [17, 4], radius: 0.7}}
        - {id: t3, class: goal, circle: {center: [17, 26], radius: 0.7}}
        - {id: t4, class: goal, circle: {center: [26, 15], radius: 0.7}}
        - {id: t5, class: goal, circle: {center: [37, 6], radius: 0.7}}
        - {id: t6, class: goal, circle: {center: [37, 27], radius: 0.7}}
        - {id: t7, class: goal, circle: {center: [31, 17], radius: 0.7}}
