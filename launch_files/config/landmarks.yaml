# The landmarks of the target_field world (sstar_sim/worlds/target_field.world.yaml)
# for the executive's ~landmarks (docs/executive.md, "Landmarks and the panorama"):
# pillars at known places of the map (the world frame), their paints (linear RGB
# in [0, 1], the simulator palette's) and the lighting factors a vertical surface
# gets in that world (ambient / 2 to ambient + the light's horizontal part).
landmarks:
  - {name: A, x: 1.0, y: 6.0, radius: 0.3, height: 1.5, colour: [0.95, 0.85, 0.1],
     texture_colour: [0.02, 0.02, 0.02], min_light: 0.15, max_light: 0.658}
  - {name: B, x: 1.0, y: -6.0, radius: 0.3, height: 1.5, colour: [1.0, 1.0, 1.0],
     texture_colour: [0.85, 0.1, 0.8], min_light: 0.15, max_light: 0.658}
