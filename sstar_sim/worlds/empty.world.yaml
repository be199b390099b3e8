# An empty field: flat ground and sky, one sun, one rover at the origin.
# The format is described in docs/world.md.
version: 1
name: empty
description: A flat 40 x 40 m field with nothing on it.

ground:
  size: 40             # m; a square centred on the origin
  colour: sand
  texture: noise
  texture_colour: [0.66, 0.56, 0.38]
  texture_scale: 0.5
  friction: 0.8

sky:
  colour: [0.35, 0.55, 0.85]          # at the zenith
  horizon_colour: [0.8, 0.85, 0.92]   # fades to this at the horizon

ambient: 0.3
lights:
  - direction: [-0.4, -0.3, -1.0]     # the way the sunlight travels
    intensity: 0.8

robots:
  - name: rover
    x: 0
    y: 0
    yaw: 0
