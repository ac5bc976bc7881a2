# HELD OUT (issue 15, item 5): never used to choose anything; it only tests. The three held-out
# geometries (the target stages maze-targets.yaml, hall-targets.yaml, octagon-targets.yaml, each
# included) with the SHIPPED hue meanings (blue 0.667 repels, green 0.333 attracts), for the brain trained on the shipped
# curriculum, tested with learning off: a brain trained on hues X cannot know that hues Y attract
# without learning, so the transfer of geometry is tested with the trained hues (this file's
# classes win over the included files'), and the held-out hue pairs are tested by brains that
# learn them from scratch (maze.yaml, hall.yaml, octagon.yaml themselves).
name: heldout-shipped-hues
description: The held-out geometries with the shipped hue meanings (learning-off transfer test).
classes:
  obstacle: {hue: 0.667, behaviour: repulsive}   # blue, as the shipped wall
  target: {hue: 0.333, behaviour: attractive}    # green, as the shipped food
curriculum:
  - include: maze-targets.yaml
  - include: hall-targets.yaml
  - include: octagon-targets.yaml
