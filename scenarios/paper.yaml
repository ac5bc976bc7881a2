# The paper's whole curriculum in order: corridors (Fig. 6 a-c), targets (Fig. 6 d), then the
# spatial tests. The stages come from the other files through `include` (paths relative to this
# file); the robot, brain and seed are this file's.
name: paper
seed: 1
description: The full curriculum of the paper, corridors then targets then spatial tests.
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green
curriculum:
  - include: corridors.yaml
  - include: targets.yaml
  - include: spatial.yaml
