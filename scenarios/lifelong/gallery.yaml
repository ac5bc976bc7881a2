# Lifelong learning, held-out world (issue 16): never used to choose anything. Red partitions
# and plinths repel, sky-blue exhibits attract; learnt from scratch.
name: gallery
description: A gallery of partitions and plinths; red repels, sky blue attracts.
classes:
  partition: {hue: 0.97, behaviour: repulsive}   # red
  exhibit: {hue: 0.55, behaviour: attractive}    # sky blue
curriculum:
  - name: gallery
    iterations: 3000
    repeat: 10
    start: {x: 3, y: 14, heading: -20}
    world:
      size: [30, 30]
      walls: partition
      objects:
        - {id: wall-a, class: partition, polygon: [[10, 0], [11, 0], [11, 11], [10, 11]]}
        - {id: wall-b, class: partition, polygon: [[19, 19], [20, 19], [20, 30], [19, 30]]}
        - {id: wall-c, class: partition, polygon: [[10, 18], [16, 22], [15.4, 22.8], [9.4, 18.8]]}
        - {id: plinth1, class: partition, rect: {min: [22, 6], max: [25, 9]}}
        - {id: plinth2, class: partition, circle: {center: [15, 14], radius: 1.8}}
        - {id: plinth3, class: partition, polygon: [[3, 24], [6, 23], [7, 26], [4, 27]]}
        - {id: e1, class: exhibit, circle: {center: [5, 4], radius: 0.7}}
        - {id: e2, class: exhibit, circle: {center: [26, 3], radius: 0.7}}
        - {id: e3, class: exhibit, circle: {center: [26, 26], radius: 0.7}}
        - {id: e4, class: exhibit, circle: {center: [14, 27], radius: 0.7}}
        - {id: e5, class: exhibit, circle: {center: [20, 14], radius: 0.7}}
        - {id: e6, class: exhibit, circle: {center: [6, 10], radius: 0.7}}
