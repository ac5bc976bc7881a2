# Test world of claims 5 and 6a (issue 15): near and far targets where the far one's image is NOT
# smaller. From the middle of the bottom edge, heading up, a target 4 units away 30 degrees to one
# side (radius 0.7, half-angle asin(0.7 / 4) = 10.08 degrees from the start) and one 9 units away
# 30 degrees to the other side, either at the same visual angle (radius 9 * 0.7 / 4 = 1.575:
# "equal") or at 1.5 times it (radius 9 * sin(15.12 deg) = 2.348: "larger"). A robot that takes
# the near one first here uses distance, not image size (tests/reproduce/test_hue.py checks the
# angles). Both sides. Target centres as in ../spatial.yaml.
#
# Hues are placeholders, recoloured from the brain's training scenario (see hue-only.yaml).
# A test world only: never trained on, never used to choose a default.
name: spatial-angle
seed: 1
description: Near and far targets at equal (and larger) visual angle (claims 5, 6a; test only).
classes:
  wall: {hue: 0.0, behaviour: repulsive}
  food: {hue: 0.5, behaviour: attractive}
curriculum:
  - name: equal-left
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [13.0, 5.464], radius: 0.7}}    # 4 at +30
        - {id: far, class: food, circle: {center: [19.5, 9.794], radius: 1.575}}   # 9 at -30

  - name: equal-right
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [17.0, 5.464], radius: 0.7}}    # 4 at -30
        - {id: far, class: food, circle: {center: [10.5, 9.794], radius: 1.575}}   # 9 at +30

  - name: larger-left
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [13.0, 5.464], radius: 0.7}}    # 4 at +30
        - {id: far, class: food, circle: {center: [19.5, 9.794], radius: 2.348}}   # 9 at -30

  - name: larger-right
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: near, class: food, circle: {center: [17.0, 5.464], radius: 0.7}}    # 4 at -30
        - {id: far, class: food, circle: {center: [10.5, 9.794], radius: 2.348}}   # 9 at +30
