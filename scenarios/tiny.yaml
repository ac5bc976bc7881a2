# A very small, fast scenario for tests and CI: one short straight corridor with a target at its end.
name: tiny
seed: 1
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: corridor
    iterations: 200
    start: {x: 2, y: 2.5, heading: 0}
    world:
      size: [20, 5]               # the corridor is the arena: 20 long, 5 wide
      walls: wall
      objects:
        - {id: target, class: food, circle: {center: [17, 2.5], radius: 0.7}}
