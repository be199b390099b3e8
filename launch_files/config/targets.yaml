# The targets of the target_field world (sstar_sim/worlds/target_field.world.yaml),
# in visiting order, for the executive's ~targets (docs/executive.md, "Targets").
# Colours are the simulator palette's paints (linear RGB in [0, 1]); the
# symbols RED_TARGET, GREEN_TARGET and BLUE_TARGET name them in missions.
targets:
  - {name: red, colour: [0.9, 0.1, 0.1], diameter: 0.5}
  - {name: green, colour: [0.1, 0.75, 0.1], diameter: 0.5}
  - {name: blue, colour: [0.1, 0.2, 0.9], diameter: 0.5}
