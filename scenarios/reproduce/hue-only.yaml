# Test world of claims 4 and 6b (issue 15): identical discs (same shape, same size, same places)
# that differ only in hue. From the middle of the bottom edge, heading up, the discs lie off the
# heading, mirrored about it, so the robot touches one only by turning to it. Each layout is run
# once with attractive discs only and once with repulsive discs only: with both hues in one
# stage, turning away from a repulsive disc steers into the other hue's disc, and a pure avoider
# looked like a seeker (tuning seeds 2-3 of the corridors-only brain).
#
# The hues below are placeholders: the protocol recolours this world from the brain's training
# scenario (`recolour` in protocol.yaml; colornav/reproduce/hueworld.py): `attractive` takes the
# trained attractive hue, `repulsive` and the walls the trained repulsive hue; with `swap: true`
# the two disc classes exchange hues (the meanings swapped at test time), the walls keep theirs.
# Disc centres: start (15, 2) + distance * (cos, sin)(90 +/- bearing), to 3 decimals.
# A test world only: never trained on, never used to choose a default.
name: hue-only
seed: 1
description: Identical discs that differ only in hue (claims 4 and 6b; test world only).
classes:
  wall: {hue: 0.0, behaviour: repulsive}
  attractive: {hue: 0.5, behaviour: attractive}
  repulsive: {hue: 0.0, behaviour: repulsive}
curriculum:
  - name: pair-attractive
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: d1, class: attractive, circle: {center: [12.132, 6.096], radius: 0.7}}  # 5 at +35
        - {id: d2, class: attractive, circle: {center: [17.868, 6.096], radius: 0.7}}  # 5 at -35

  - name: pair-repulsive
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: d1, class: repulsive, circle: {center: [12.132, 6.096], radius: 0.7}}  # 5 at +35
        - {id: d2, class: repulsive, circle: {center: [17.868, 6.096], radius: 0.7}}  # 5 at -35

  - name: row-attractive
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: d1, class: attractive, circle: {center: [9.804, 5.0], radius: 0.7}}  # 6 at +60
        - {id: d2, class: attractive, circle: {center: [12.948, 7.638], radius: 0.7}}  # 6 at +20
        - {id: d3, class: attractive, circle: {center: [17.052, 7.638], radius: 0.7}}  # 6 at -20
        - {id: d4, class: attractive, circle: {center: [20.196, 5.0], radius: 0.7}}  # 6 at -60

  - name: row-repulsive
    iterations: 300
    start: {x: 15, y: 2, heading: 90}
    world:
      size: [30, 24]
      walls: wall
      objects:
        - {id: d1, class: repulsive, circle: {center: [9.804, 5.0], radius: 0.7}}  # 6 at +60
        - {id: d2, class: repulsive, circle: {center: [12.948, 7.638], radius: 0.7}}  # 6 at +20
        - {id: d3, class: repulsive, circle: {center: [17.052, 7.638], radius: 0.7}}  # 6 at -20
        - {id: d4, class: repulsive, circle: {center: [20.196, 5.0], radius: 0.7}}  # 6 at -60
