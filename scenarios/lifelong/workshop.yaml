# Lifelong learning, tuning world (issue 16): an unfamiliar room with unfamiliar hues, learnt from
# scratch. Orange benches and walls repel, purple parts attract. Used to choose the lifelong
# learning rule together with scenarios/paper.yaml; the other worlds of this folder are not.
name: workshop
description: A workshop with benches, a pillar and a partition; orange repels, purple attracts.
classes:
  wall: {hue: 0.08, behaviour: repulsive}     # orange
  part: {hue: 0.78, behaviour: attractive}    # purple
curriculum:
  - name: workshop
    iterations: 3000
    repeat: 10
    start: {x: 3, y: 3, heading: 45}
    world:
      size: [32, 24]
      walls: wall
      objects:
        - {id: bench1, class: wall, rect: {min: [8, 4], max: [16, 6]}}
        - {id: bench2, class: wall, rect: {min: [20, 10], max: [22, 20]}}
        - {id: partition, class: wall, polygon: [[4, 12], [12, 12], [12, 13], [4, 13]]}
        - {id: pillar, class: wall, circle: {center: [26, 5], radius: 1.5}}
        - {id: crate, class: wall, polygon: [[12, 17], [15, 16], [16, 19], [13, 20]]}
        - {id: p1, class: part, circle: {center: [3, 20], radius: 0.7}}
        - {id: p2, class: part, circle: {center: [18, 3], radius: 0.7}}
        - {id: p3, class: part, circle: {center: [29, 20], radius: 0.7}}
        - {id: p4, class: part, circle: {center: [16, 10], radius: 0.7}}
        - {id: p5, class: part, circle: {center: [8, 8], radius: 0.7}}
        - {id: p6, class: part, circle: {center: [25, 14], radius: 0.7}}
