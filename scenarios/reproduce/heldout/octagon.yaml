# HELD OUT (issue 15, item 5): never used to choose anything (no default, threshold, metric or
# world was picked on it); it only tests. An octagonal room (the square arena's corners cut off
# by slanted walls) around a central octagonal island, unlike the shipped rectangular rooms. The
# two hues are close: yellow-green (0.3) repels, green-cyan (0.4) attracts. Curriculum for a
# fresh brain learning from scratch: explore the room without targets (2 passes), then with
# targets (2), then without again (1).
name: heldout-octagon
description: Held-out octagonal room with a central island; close hues 0.3 repels, 0.4 attracts.
classes:
  obstacle: {hue: 0.3, behaviour: repulsive}   # yellow-green
  target: {hue: 0.4, behaviour: attractive}    # green-cyan
curriculum:
  - name: octagon-explore
    iterations: 2000
    repeat: 2
    start: {x: 15, y: 3, heading: 30}
    world: &octagon-world
      size: [32, 32]
      walls: obstacle
      objects:
        - {id: c1, class: obstacle, polygon: [[0, 0], [9, 0], [0, 9]]}
        - {id: c2, class: obstacle, polygon: [[32, 0], [32, 9], [23, 0]]}
        - {id: c3, class: obstacle, polygon: [[32, 32], [23, 32], [32, 23]]}
        - {id: c4, class: obstacle, polygon: [[0, 32], [0, 23], [9, 32]]}
        - id: island
          class: obstacle
          polygon: [[14, 11], [18, 11], [21, 14], [21, 18], [18, 21], [14, 21], [11, 18], [11, 14]]
        - {id: stub1, class: obstacle, rect: {min: [4, 15.5], max: [8, 16.5]}}
        - {id: stub2, class: obstacle, circle: {center: [26, 16], radius: 0.8}}
  - include: octagon-targets.yaml  # the same world with targets
  # back in the explore world: the last pass is in the world of the first (as the corridors'
  # hexagon ring, docs/model.md D21), so first against last compares like with like
  - name: octagon-explore-final
    iterations: 2000
    repeat: 1
    start: {x: 15, y: 3, heading: 30}
    world: *octagon-world
