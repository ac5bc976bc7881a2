# Obstacle-only curriculum, as in the paper's Fig. 6 (a)-(c): corridor worlds with wide (6 units)
# and narrow (3 units) passages. Every world is a loop, so the robot always has somewhere to go.
# Only repulsive objects: the robot learns to avoid what it touches.
#
# The curriculum starts and ends in the same world (D21 of docs/model.md): Fig. 6 (a)-(c) shows
# progressive stages of the navigation, and "fewer collisions after learning" (claim 1 of the
# reproduction: last corridor pass against the first) only means something in one world. That
# world is the hexagon ring, the one that holds everything the curriculum teaches: 6-wide
# corridors, a 3-wide pinch, right-angle and slanted corners. In between, the robot visits the
# other worlds (a plain wide ring, a ring with a long narrow side, city blocks).
name: corridors
seed: 1
description: Obstacle avoidance in wide and narrow corridors (paper Fig. 6 a-c).
classes:
  wall: {hue: 0.667, behaviour: repulsive}     # blue
  food: {hue: 0.333, behaviour: attractive}    # green (not used here; shared with targets.yaml)
curriculum:
  # A ring around a hexagonal island (slanted walls), with a 3-wide pinch in the bottom corridor:
  # the first world (its first pass is the untrained robot's first experience).
  - name: hexagon-ring
    iterations: 3000
    repeat: 1
    start: &hexagon-start {x: 3, y: 15, heading: 90}
    world: &hexagon-world
      size: [44, 30]
      walls: wall
      objects:
        - id: island
          class: wall
          polygon: [[9, 6], [35, 6], [38, 15], [35, 24], [9, 24], [6, 15]]
        - {id: pinch, class: wall, rect: {min: [18, 0], max: [24, 3]}}

  # A corridor ring 6 wide: the arena walls outside, one block inside.
  - name: wide-ring
    iterations: 3000
    repeat: 3
    start: {x: 3, y: 15, heading: 90}
    world:
      size: [40, 30]
      walls: wall
      objects:
        - {id: island, class: wall, rect: {min: [6, 6], max: [34, 24]}}

  # The same ring with a narrow section: the right-hand corridor is only 3 wide.
  - name: narrow-ring
    iterations: 3000
    repeat: 3
    start: {x: 3, y: 15, heading: 90}
    world:
      size: [40, 30]
      walls: wall
      objects:
        - {id: island, class: wall, rect: {min: [6, 6], max: [37, 24]}}

  # City blocks: four blocks, outer corridors 6 wide, a 5-wide street across, a 3-wide alley.
  - name: blocks
    iterations: 3000
    repeat: 2
    start: {x: 3, y: 17, heading: 90}
    world:
      size: [46, 34]
      walls: wall
      objects:
        - {id: sw, class: wall, rect: {min: [6, 6], max: [21, 14.5]}}
        - {id: se, class: wall, rect: {min: [24, 6], max: [40, 14.5]}}
        - {id: nw, class: wall, rect: {min: [6, 19.5], max: [21, 28]}}
        - {id: ne, class: wall, rect: {min: [24, 19.5], max: [40, 28]}}

  # Back to the first world (the same start and world, by YAML alias): its last pass is the one
  # claim 1 compares with the first pass of the curriculum.
  - name: hexagon-ring-final
    iterations: 3000
    repeat: 2
    start: *hexagon-start
    world: *hexagon-world
