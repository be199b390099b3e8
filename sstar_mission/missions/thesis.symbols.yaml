# The symbols of the thesis's missions (5.1.3, 5.5.3-5.5.5), over the
# representations of thesis.manifest.yaml. The format is in docs/catalog.md.

symbols:
  # The targets of 5.5.3: fields of the target list.
  - {name: RED_TARGET, representation: TargetList, field: red}
  - {name: GREEN_TARGET, representation: TargetList, field: green}
  - {name: BLUE_TARGET, representation: TargetList, field: blue}
  # 5.5.5: `MIN_PROXIMITY >= 10.0` compares the sensor's range with 10 cm.
  - name: MIN_PROXIMITY
    representation: ProximitySensor
    field: min_range
    unit: cm
    description: Distance to the nearest obstacle; bare numbers compared with it are in cm.
  # 3.1.5: `ensure (speed == 0)` holds while the rover stands still.
  - name: speed
    representation: Locomotor
    field: speed
    unit: m/s
    description: The commanded forward speed.
