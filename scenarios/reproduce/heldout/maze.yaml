# HELD OUT (issue 15, item 5): never used to choose anything (no default, threshold, metric or
# world was picked on it); it only tests. A maze of thin walls, unlike the shipped corridors'
# thick blocks. Hues unlike the shipped pair: red-orange (0.1) repels, magenta (0.9) attracts.
# Curriculum for a fresh brain learning from scratch: explore the maze without targets (2 passes),
# the same maze with targets of several shapes (2), the maze without targets again (1). Obstacles and targets overlap in shape and size (a
# small square post repels, a square target attracts), so shape does not tell the classes apart.
name: heldout-maze
description: Held-out maze of thin walls; red-orange repels, magenta attracts.
classes:
  obstacle: {hue: 0.1, behaviour: repulsive}   # red-orange
  target: {hue: 0.9, behaviour: attractive}    # magenta
curriculum:
  - name: maze-explore
    iterations: 2000
    repeat: 2
    start: {x: 2.5, y: 2.5, heading: 0}
    world: &maze-world
      size: [30, 24]
      walls: obstacle
      objects:
        - {id: w1, class: obstacle, rect: {min: [6, 0], max: [6.3, 9]}}
        - {id: w2, class: obstacle, rect: {min: [6, 14], max: [6.3, 24]}}
        - {id: w3, class: obstacle, rect: {min: [12, 5], max: [12.3, 19]}}
        - {id: w4, class: obstacle, rect: {min: [12.3, 12], max: [20, 12.3]}}
        - {id: w5, class: obstacle, rect: {min: [18, 0], max: [18.3, 6]}}
        - {id: w6, class: obstacle, rect: {min: [18, 18], max: [18.3, 24]}}
        - {id: w7, class: obstacle, rect: {min: [24, 6], max: [24.3, 18]}}
        - {id: w8, class: obstacle, polygon: [[0, 18], [3.5, 18], [3.5, 18.3], [0, 18.3]]}
        - {id: post1, class: obstacle, rect: {min: [20.5, 20.5], max: [21.3, 21.3]}}
        - {id: post2, class: obstacle, circle: {center: [27, 3], radius: 0.6}}
  - include: maze-targets.yaml  # the same world with targets
  # back in the explore world: the last pass is in the world of the first (as the corridors'
  # hexagon ring, docs/model.md D21), so first against last compares like with like
  - name: maze-explore-final
    iterations: 2000
    repeat: 1
    start: {x: 2.5, y: 2.5, heading: 0}
    world: *maze-world
