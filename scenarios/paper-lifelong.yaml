# The paper's whole curriculum (as paper.yaml) with the opt-in `preset: lifelong`: the lifelong
# study's brain for learning left on (issue 16; docs/notebook/lifelong-learning.md). Not the
# default: it holds this curriculum for 300,000 iterations on fresh seeds, not every unfamiliar
# world, and it lowers claims learnt within the reproduction's short training.
name: paper-lifelong
seed: 1
description: The full curriculum of the paper with the lifelong preset (learning left on).
brain: {preset: lifelong}
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green
curriculum:
  - include: corridors.yaml
  - include: targets.yaml
  - include: spatial.yaml
