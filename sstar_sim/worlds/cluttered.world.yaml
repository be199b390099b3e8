# A cluttered field for collision tests: a walled 10 x 10 m arena with a
# grid of boxes (every other one turned), rocks between them, a few spheres
# and cylinders. Gaps between neighbours are at least 0.5 m, wider than the
# 0.44 m rover, so every cell can be reached but not without near misses.
# Two rovers start in opposite corners. The format is described in
# docs/world.md.
version: 1
name: cluttered
description: Walled 10 x 10 m arena with boxes, rocks, spheres and cylinders.

ground:
  size: [12, 12]
  colour: grey
  texture: checker
  texture_colour: [0.4, 0.4, 0.4]
  texture_scale: 1.0
  friction: 0.9

sky:
  colour: [0.4, 0.6, 0.85]

ambient: 0.35
lights:
  - direction: [-0.3, -0.2, -1.0]
    intensity: 0.7
  - direction: [0.5, 0.4, -0.6]
    intensity: 0.3
    colour: [1.0, 0.95, 0.85]

robots:
  - {name: rover1, x: -4.2, y: -4.2, yaw: 0.785}
  - {name: rover2, x: 4.2, y: 4.2, yaw: -2.356}

objects:
  # The arena's boundary.
  - {type: wall, from: [-5, -5], to: [5, -5], height: 0.5, thickness: 0.1}
  - {type: wall, from: [5, -5], to: [5, 5], height: 0.5, thickness: 0.1}
  - {type: wall, from: [5, 5], to: [-5, 5], height: 0.5, thickness: 0.1}
  - {type: wall, from: [-5, 5], to: [-5, -5], height: 0.5, thickness: 0.1}
  # An inner wall with a gap in the middle.
  - {type: wall, from: [-5, 0], to: [-1, 0], height: 0.5, thickness: 0.1}
  - {type: wall, from: [1, 0], to: [5, 0], height: 0.5, thickness: 0.1}

  # Boxes on a 2 m grid.
  - {type: cube, x: -3, y: -3.5, yaw: 0, size: 0.4, colour: orange, texture: checker}
  - {type: cube, x: -3, y: -1.5, yaw: 0.785, size: 0.5, colour: cyan, texture: stripes}
  - {type: cube, x: -3, y: 1.5, yaw: 0, size: 0.6, colour: white, texture: noise}
  - {type: cube, x: -3, y: 3.5, yaw: 0.785, size: 0.4, colour: yellow, texture: checker}
  - {type: cube, x: -1, y: -3.5, yaw: 0, size: 0.5, colour: magenta, texture: stripes}
  - {type: cube, x: -1, y: -1.5, yaw: 0.785, size: 0.6, colour: orange, texture: noise}
  - {type: cube, x: -1, y: 1.5, yaw: 0, size: 0.4, colour: cyan, texture: checker}
  - {type: cube, x: -1, y: 3.5, yaw: 0.785, size: 0.5, colour: white, texture: stripes}
  - {type: cube, x: 1, y: -3.5, yaw: 0, size: 0.6, colour: yellow, texture: noise}
  - {type: cube, x: 1, y: -1.5, yaw: 0.785, size: 0.4, colour: magenta, texture: checker}
  - {type: cube, x: 1, y: 1.5, yaw: 0, size: 0.5, colour: orange, texture: stripes}
  - {type: cube, x: 1, y: 3.5, yaw: 0.785, size: 0.6, colour: cyan, texture: noise}
  - {type: cube, x: 3, y: -3.5, yaw: 0, size: 0.4, colour: white, texture: checker}
  - {type: cube, x: 3, y: -1.5, yaw: 0.785, size: 0.5, colour: yellow, texture: stripes}
  - {type: cube, x: 3, y: 1.5, yaw: 0, size: 0.6, colour: magenta, texture: noise}
  - {type: cube, x: 3, y: 3.5, yaw: 0.785, size: 0.4, colour: orange, texture: checker}

  # Rocks between the boxes.
  - {type: rock, x: -2, y: -2.5, yaw: 0.0, size: [0.5, 0.4, 0.3], seed: 10}
  - {type: rock, x: -2, y: 2.5, yaw: 0.3, size: [0.5, 0.4, 0.3], seed: 11}
  - {type: rock, x: 0, y: -2.5, yaw: 0.6, size: [0.5, 0.4, 0.3], seed: 12}
  - {type: rock, x: 0, y: 2.5, yaw: 0.9, size: [0.5, 0.4, 0.3], seed: 13}
  - {type: rock, x: 2, y: -2.5, yaw: 1.2, size: [0.5, 0.4, 0.3], seed: 14}
  - {type: rock, x: 2, y: 2.5, yaw: 1.5, size: [0.5, 0.4, 0.3], seed: 15}

  # Round obstacles.
  - {type: sphere, x: -4.0, y: -1.0, radius: 0.3, colour: red}
  - {type: sphere, x: 4.0, y: 1.0, radius: 0.3, colour: green}
  - {type: cylinder, x: 0.0, y: -4.2, radius: 0.2, height: 0.8, colour: blue}
  - {type: cylinder, x: 0.0, y: 4.2, radius: 0.2, height: 0.8, colour: blue}
  # A low box the sonar misses (below its cone) but the bumpers hit.
  - {type: cube, x: -2.0, y: -4.3, size: [0.6, 0.3, 0.08], colour: black, sonar: false}
