# Thesis figure 8's world (bump-and-turn): a walled 8 x 8 m arena strewn with
# kerbs and flat stones too low for the sonar, which sees through them, and a
# few tall obstacles it does see. Wander steers round what the sonar hears;
# what it cannot hear, the bumpers feel, and Collide takes over. The rover
# starts facing a kerb 0.8 m ahead, so its first bump is certain; where the
# wander takes it after that is up to Collide's random turns. The format is
# described in docs/world.md.
version: 1
name: kerbs
description: Walled 8 x 8 m arena with kerbs and flat stones under the sonar.

ground:
  size: [10, 10]
  colour: sand
  texture: noise
  texture_scale: 0.5
  friction: 0.9

sky:
  colour: [0.4, 0.6, 0.85]

ambient: 0.35
lights:
  - direction: [-0.3, -0.2, -1.0]
    intensity: 0.7

robots:
  - {name: rover, x: -3, y: -3, yaw: 0.785}

objects:
  # The arena's boundary: tall enough for the sonar.
  - {type: wall, from: [-4, -4], to: [4, -4], height: 0.5, thickness: 0.1}
  - {type: wall, from: [4, -4], to: [4, 4], height: 0.5, thickness: 0.1}
  - {type: wall, from: [4, 4], to: [-4, 4], height: 0.5, thickness: 0.1}
  - {type: wall, from: [-4, 4], to: [-4, -4], height: 0.5, thickness: 0.1}

  # Kerbs (10 cm high) the sonar misses; the first lies across the start.
  - {type: cube, x: -2.3, y: -2.3, yaw: 0.785, size: [0.2, 1.2, 0.1], colour: white, sonar: false}
  - {type: cube, x: 0.0, y: -2.6, yaw: 0.0, size: [1.4, 0.2, 0.1], colour: white, sonar: false}
  - {type: cube, x: 2.6, y: -0.8, yaw: 1.571, size: [1.4, 0.2, 0.1], colour: white, sonar: false}
  - {type: cube, x: 1.0, y: 1.4, yaw: 0.4, size: [1.0, 0.3, 0.1], colour: white, sonar: false}
  - {type: cube, x: -2.0, y: 1.5, yaw: -0.5, size: [1.2, 0.2, 0.1], colour: white, sonar: false}
  - {type: cube, x: -0.4, y: 2.9, yaw: 0.0, size: [1.4, 0.2, 0.1], colour: white, sonar: false}
  - {type: cube, x: 2.6, y: 2.7, yaw: 0.785, size: [1.0, 0.3, 0.1], colour: white, sonar: false}
  # Flat stones, as low.
  - {type: rock, x: -1.0, y: -0.6, size: [0.5, 0.4, 0.12], seed: 21, sonar: false}
  - {type: rock, x: 1.6, y: -2.9, size: [0.5, 0.4, 0.12], seed: 22, sonar: false}
  - {type: rock, x: -3.0, y: 0.0, size: [0.5, 0.4, 0.12], seed: 23, sonar: false}

  # Tall obstacles the sonar hears.
  - {type: cylinder, x: 0.5, y: 0.0, radius: 0.25, height: 0.8, colour: blue}
  - {type: cube, x: 3.0, y: -3.0, size: 0.5, colour: orange, texture: checker}
  - {type: cube, x: -3.0, y: 3.0, yaw: 0.785, size: 0.5, colour: cyan, texture: stripes}
