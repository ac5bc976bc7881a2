# HELD OUT (issue 15, item 5): never used to choose anything (no default, threshold, metric or
# world was picked on it); it only tests. An open hall with scattered pillars of several shapes
# and sizes, unlike the shipped corridors. Hues unlike the shipped pair: purple (0.8) repels,
# teal (0.5) attracts. Curriculum for a fresh brain learning from scratch: explore the hall
# without targets (2 passes), the hall with targets, some larger than the smallest pillars (2),
# the hall without targets again (1).
name: heldout-hall
description: Held-out open hall with scattered pillars; purple repels, teal attracts.
classes:
  obstacle: {hue: 0.8, behaviour: repulsive}   # purple
  target: {hue: 0.5, behaviour: attractive}    # teal
curriculum:
  - name: hall-explore
    iterations: 2000
    repeat: 2
    start: {x: 3, y: 15, heading: 0}
    world: &hall-world
      size: [40, 30]
      walls: obstacle
      objects:
        - {id: p1, class: obstacle, circle: {center: [9, 6], radius: 1.5}}
        - {id: p2, class: obstacle, circle: {center: [10, 22], radius: 0.5}}
        - {id: p3, class: obstacle, rect: {min: [16, 12], max: [19, 15]}}
        - {id: p4, class: obstacle, polygon: [[24, 4], [26, 3], [28, 4], [28, 6], [26, 7], [24, 6]]}
        - {id: p5, class: obstacle, circle: {center: [25, 24], radius: 1.0}}
        - {id: p6, class: obstacle, rect: {min: [31, 14], max: [31.8, 14.8]}}
        - {id: p7, class: obstacle, polygon: [[33, 22], [36, 22], [34.5, 26]]}
        - {id: p8, class: obstacle, circle: {center: [5, 26], radius: 0.7}}
  - include: hall-targets.yaml  # the same world with targets
  # back in the explore world: the last pass is in the world of the first (as the corridors'
  # hexagon ring, docs/model.md D21), so first against last compares like with like
  - name: hall-explore-final
    iterations: 2000
    repeat: 1
    start: {x: 3, y: 15, heading: 0}
    world: *hall-world
