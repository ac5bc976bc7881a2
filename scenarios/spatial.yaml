# Spatial concept tests (paper section IV): from the middle of the bottom edge, heading up, a target
# 4 units away 30 degrees to one side and one 9 units away 30 degrees to the other side. A robot
# that has learnt to seek targets should go for the near one first; alone, the far one is sought.
# Target centres: start (15, 2) + distance * (cos, sin)(90 +/- 30 degrees), to 3 decimals.
name: spatial
seed: 1
description: Near and far targets on either side of the heading (spatial concept acquisition).
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green
curriculum:
  - name: near-left
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [13.0, 5.464], radius: 0.7}}   # 4 at +30
        - {id: far, class: food, circle: {center: [19.5, 9.794], radius: 0.7}}    # 9 at -30

  - name: near-right
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [17.0, 5.464], radius: 0.7}}   # 4 at -30
        - {id: far, class: food, circle: {center: [10.5, 9.794], radius: 0.7}}    # 9 at +30

  - name: far-left-alone
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: far, class: food, circle: {center: [10.5, 9.794], radius: 0.7}}    # 9 at +30

  - name: far-right-alone
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: far, class: food, circle: {center: [19.5, 9.794], radius: 0.7}}    # 9 at -30
