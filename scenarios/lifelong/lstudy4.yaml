# Lifelong learning, held-out world (issue 16, round 4): never used to choose anything. Magenta
# piers, bollards and a hull repel, lime buoys attract; learnt from scratch. Written before any
# run of round 4; first run at its confirmation.
name: harbour
description: A small harbour of slanted piers, bollards and a moored hull; magenta repels, lime attracts.
classes:
  pier: {hue: 0.87, behaviour: repulsive}     # magenta
  buoy: {hue: 0.25, behaviour: attractive}    # lime
curriculum:
  - name: harbour
    iterations: 3000
    repeat: 10
    start: {x: 13, y: 2, heading: 90}
    world:
      size: [26, 22]
      walls: pier
      objects:
        - {id: pier-w, class: pier, polygon: [[0, 8], [7, 11], [6.6, 11.9], [0, 9.1]]}
        - {id: pier-e, class: pier, polygon: [[26, 13], [19, 15.5], [18.7, 14.6], [26, 11.9]]}
        - {id: hull, class: pier, polygon: [[9, 16], [14, 15], [16, 16.5], [14, 18], [9, 17.2]]}
        - {id: bollard1, class: pier, circle: {center: [18, 6], radius: 0.9}}
        - {id: bollard2, class: pier, circle: {center: [8, 4], radius: 0.6}}
        - {id: crane, class: pier, rect: {min: [12, 9], max: [14.5, 10.5]}}
        - {id: b1, class: buoy, circle: {center: [3, 3], radius: 0.5}}
        - {id: b2, class: buoy, circle: {center: [23, 3], radius: 0.5}}
        - {id: b3, class: buoy, circle: {center: [22, 19], radius: 0.5}}
        - {id: b4, class: buoy, circle: {center: [4, 18], radius: 0.5}}
        - {id: b5, class: buoy, circle: {center: [11, 12.5], radius: 0.5}}
