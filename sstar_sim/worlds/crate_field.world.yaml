# Thesis 5.5.4: the open field with one crate on the straight line from the
# rover's start to the red target, low enough for the front bumper to hit
# it (the sonar sees it too): Collide, added by the sensor enumeration,
# backs away and turns; GoToTarget, inhibited meanwhile, resumes. The rover
# starts at the west end, looking east (+x) at the targets 10 m ahead.
# The format is described in docs/world.md.
version: 1
name: crate_field
description: >
  Red, green and blue target spheres at the east end, landmarks A (north) and
  B (south) as tall textured pillars, a crate on the way to the red one.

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

  # On the line from the start (-6, 0) to the red target (5, 1.5).
  - {type: cube, name: crate, x: -2.0, y: 0.55, yaw: 0.3, size: 0.4, colour: [0.55, 0.4, 0.25]}

  # The arena's boundary.
  - {type: wall, name: north_wall, from: [-8, 8], to: [8, 8], height: 0.6, thickness: 0.15}
  - {type: wall, name: south_wall, from: [-8, -8], to: [8, -8], height: 0.6, thickness: 0.15}
  - {type: wall, name: east_wall, from: [8, -8], to: [8, 8], height: 0.6, thickness: 0.15}
  - {type: wall, name: west_wall, from: [-8, -8], to: [-8, 8], height: 0.6, thickness: 0.15}
