# The thesis's target field (chapter 2 and the missions of chapter 3): red,
# green and blue targets, landmarks A and B, rocks on the way, inside a
# walled 16 x 16 m arena. The rover starts at the west end, looking east
# (+x) at the targets 10 m ahead; its sonar (4 m) sees the rocks well before
# it reaches them, and there is at least 1 m between rocks to drive through.
# The format is described in docs/world.md.
version: 1
name: target_field
description: >
  Red, green and blue target spheres at the east end, landmarks A (north) and
  B (south) as tall textured pillars, rocks between the start and the targets.

ground:
  size: [20, 20]
  colour: sand
  texture: noise
  texture_colour: [0.66, 0.56, 0.38]
  texture_scale: 0.5
  friction: 0.8

sky:
  colour: [0.35, 0.55, 0.85]
  horizon_colour: [0.8, 0.85, 0.92]

ambient: 0.3
lights:
  - direction: [-0.4, -0.3, -1.0]
    intensity: 0.8

robots:
  - name: rover
    x: -6.0
    y: 0.0
    yaw: 0.0

objects:
  # The targets: coloured spheres resting on the ground.
  - {type: sphere, name: red_target, x: 5.0, y: 1.5, radius: 0.25, colour: red}
  - {type: sphere, name: green_target, x: 5.5, y: -1.0, radius: 0.25, colour: green}
  - {type: sphere, name: blue_target, x: 4.0, y: -3.0, radius: 0.25, colour: blue}

  # The landmarks: pillars taller than anything else, each with its own
  # pattern, visible from the whole field.
  - type: cylinder
    name: A
    x: 1.0
    y: 6.0
    radius: 0.3
    height: 1.5
    colour: yellow
    texture: checker
    texture_colour: black
    texture_scale: 0.25
  - type: cylinder
    name: B
    x: 1.0
    y: -6.0
    radius: 0.3
    height: 1.5
    colour: white
    texture: stripes
    texture_colour: magenta
    texture_scale: 0.2

  # Rocks on the way: convex hulls drawn from their seeds.
  - {type: rock, name: rock1, x: -3.5, y: 0.9, yaw: 0.4, size: [0.5, 0.4, 0.3], seed: 1}
  - {type: rock, name: rock2, x: -2.0, y: -1.2, yaw: 1.1, size: [0.7, 0.5, 0.35], seed: 2}
  - {type: rock, name: rock3, x: -0.5, y: 0.4, yaw: -0.6, size: [0.6, 0.6, 0.4], seed: 3}
  - {type: rock, name: rock4, x: 1.2, y: -0.8, yaw: 2.0, size: [0.45, 0.35, 0.25], seed: 4}
  - {type: rock, name: rock5, x: 2.5, y: 1.8, yaw: 0.0, size: [0.8, 0.6, 0.5], seed: 5,
     irregularity: 0.5}
  # Pebbles the rover drives over: seen by the cameras only.
  - {type: rock, x: -4.5, y: -0.4, size: [0.15, 0.12, 0.04], seed: 6, traversable: true,
     sonar: false}
  - {type: rock, x: 0.5, y: 1.5, size: [0.12, 0.1, 0.03], seed: 7, traversable: true,
     sonar: false}

  # The arena's boundary.
  - {type: wall, name: north_wall, from: [-8, 8], to: [8, 8], height: 0.6, thickness: 0.15}
  - {type: wall, name: south_wall, from: [-8, -8], to: [8, -8], height: 0.6, thickness: 0.15}
  - {type: wall, name: east_wall, from: [8, -8], to: [8, 8], height: 0.6, thickness: 0.15}
  - {type: wall, name: west_wall, from: [-8, -8], to: [-8, 8], height: 0.6, thickness: 0.15}
