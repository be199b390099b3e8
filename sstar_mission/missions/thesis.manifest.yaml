# The behaviours and representations of the thesis's missions: the rover of
# 3.1.5 (mast, camera, landmarks, panorama), the target tracking of 4.5 and
# 5.5, and the bump-and-turn pair of figure 8 (Wander, Collide). The format is
# in docs/catalog.md; the symbols these missions use are in thesis.symbols.yaml.
#
# Values are SI (m, rad, s); parameters say which unit a bare number in a
# mission is in (`maintain safe distance (10)` is 10 cm, `turn camera (45)`
# is 45 degrees).

default_behaviour: Wander

representations:
  # Sensors: written by the robot binding.
  - name: StereoCameraImage
    role: sensor
    description: The latest stereo pair of the mast camera; changes once per frame.
    fields:
      - {name: frame, type: int, description: Frame counter}
  - name: CollisionSensor
    role: sensor
    description: The bumper.
    fields:
      - {name: contact, type: bool, description: True while the bumper is pressed}
  - name: ProximitySensor
    type: Proximity
    role: sensor
    description: The range finders; min_range is the nearest obstacle in any direction.
    fields:
      - {name: min_range, type: double, unit: m, description: Distance to the nearest obstacle}

  # Actuators: read by the robot binding.
  - name: Locomotor
    role: actuator
    description: The wheels, commanded as a forward speed and a turn rate.
    fields:
      - {name: speed, type: double, unit: m/s, description: Commanded forward speed}
      - {name: turn_rate, type: double, unit: rad/s, description: Commanded turn rate}
  - name: CameraMast
    role: actuator
    description: The pan-tilt camera on its telescopic mast.
    fields:
      - {name: yaw, type: double, unit: rad}
      - {name: pitch, type: double, unit: rad}
      - {name: roll, type: double, unit: rad}
      - {name: height, type: double, unit: m, description: Mast extension (0 = lowered)}

  # Internal representations: written and read by behaviours only.
  - name: TargetList
    description: >-
      The coloured targets the vision system knows; each field holds the
      descriptor of one target ("" = not seen yet). Symbols name the fields
      (RED_TARGET is TargetList.red); the whole list means "the current target".
    fields:
      - {name: red, type: string}
      - {name: green, type: string}
      - {name: blue, type: string}
  - name: CurrentTarget
    type: Target
    description: >-
      The target the mission is after, as chosen by SelectCurrentTarget or
      found by ScanForTarget.
    fields:
      - {name: id, type: string, description: Descriptor of the target}
      - {name: x, type: double, unit: m}
      - {name: y, type: double, unit: m}
      - {name: visible, type: bool, description: True while the camera sees it}
  - name: A
    type: Landmark
    description: Landmark A of 3.1.5.
    fields:
      - {name: x, type: double, unit: m}
      - {name: y, type: double, unit: m}
      - {name: found, type: bool}
  - name: B
    type: Landmark
    description: Landmark B of 3.1.5.
    fields:
      - {name: x, type: double, unit: m}
      - {name: y, type: double, unit: m}
      - {name: found, type: bool}
  - name: Pose
    description: The rover's position estimate.
    fields:
      - {name: x, type: double, unit: m}
      - {name: y, type: double, unit: m}
      - {name: theta, type: double, unit: rad}
  - name: Panorama
    description: The snapshots taken so far, stitched.
    fields:
      - {name: snapshots, type: int}

behaviours:
  # Reactive behaviours of figure 8: armed when the network starts.
  - name: Wander
    description: >-
      Drive forward, veering away from obstacles (the default behaviour, 5.3).
      Starts with the first proximity reading; inhibited by whatever else drives.
    termination: continuous
    start_mode: on_trigger
    reactive: true
    period: 0.1
    inputs:
      - {name: proximity, type: Proximity, default: ProximitySensor, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
  - name: Collide
    description: Back away from an obstacle the bumper touched and turn a random angle.
    termination: terminating
    start_mode: on_trigger
    reactive: true
    period: 0.1
    duration_estimate: 2.0
    incompatible: [GoToTarget, Wander]
    inputs:
      - {name: collision, type: CollisionSensor, default: CollisionSensor, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}

  # Target tracking (4.5, 5.5.3-5.5.5).
  - name: SelectCurrentTarget
    description: Choose the next target of the target list as the current target.
    duration_estimate: 0.1
    inputs:
      - {name: targets, type: TargetList, default: TargetList}
    outputs:
      - {name: current, type: Target, default: CurrentTarget}
  - name: ScanForTarget
    description: >-
      Turn the camera until the target is in view and record where it is. The
      target is a target list field (RED_TARGET), or the whole list (the
      default), which means the current target.
    duration_estimate: 10.0
    period: 0.1
    inputs:
      - {name: target, type: TargetList, default: TargetList}
      - {name: image, type: StereoCameraImage, default: StereoCameraImage, trigger: true}
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
      - {name: current, type: Target, default: CurrentTarget}
    params:
      - {name: target, slot: target, kinds: [symbol, representation],
         description: The target to look for}
  - name: GoToTarget
    description: Drive to the target (as for ScanForTarget) and stop in front of it.
    duration_estimate: 30.0
    period: 0.1
    incompatible: [Wander]
    inputs:
      - {name: target, type: TargetList, default: TargetList}
      - {name: current, type: Target, default: CurrentTarget, trigger: true}
      - {name: pose, type: Pose, default: Pose}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
    params:
      - {name: target, slot: target, kinds: [symbol, representation]}
  - name: TrackTarget
    description: >-
      Keep the camera on the target and its position up to date; ends when the
      target is marked analysed (so that the 5.5.3 missions' `[GoToTarget,
      TrackTarget)` steps end and the next target's scan starts).
    termination: terminating
    period: 0.1
    inputs:
      - {name: target, type: TargetList, default: TargetList}
      - {name: image, type: StereoCameraImage, default: StereoCameraImage, trigger: true}
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
      - {name: current, type: Target, default: CurrentTarget}
    params:
      - {name: target, slot: target, kinds: [symbol, representation]}
  - name: UpdateTargetList
    description: Mark the current target as visited and refresh the list from the camera.
    duration_estimate: 0.5
    inputs:
      - {name: current, type: Target, default: CurrentTarget}
      - {name: image, type: StereoCameraImage, default: StereoCameraImage}
    outputs:
      - {name: targets, type: TargetList, default: TargetList}
  - name: MaintainSafeDistance
    description: >-
      Back off whenever an obstacle is nearer than the distance (an ensure
      behaviour of 5.5.5).
    termination: continuous
    period: 0.1
    incompatible: [Wander]
    inputs:
      - {name: distance, type: number}
      - {name: proximity, type: Proximity, default: ProximitySensor, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
    params:
      - {name: distance, slot: distance, kinds: [number], unit: cm, default: 10,
         description: The smallest distance allowed}

  # The rover of 3.1.5.
  - name: RaiseMast
    description: Extend the mast fully.
    duration_estimate: 5.0
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
  - name: LowerMast
    description: Retract the mast.
    duration_estimate: 5.0
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
  - name: TakeSnapshot
    description: Add the camera's current view to the panorama.
    duration_estimate: 1.0
    inputs:
      - {name: image, type: StereoCameraImage, default: StereoCameraImage}
      - {name: mast, type: CameraMast, default: CameraMast}
    outputs:
      - {name: panorama, type: Panorama, default: Panorama}
  - name: TurnCamera
    description: Turn the camera by an angle about the mast (positive = left).
    duration_estimate: 2.0
    inputs:
      - {name: angle, type: number}
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
    params:
      - {name: angle, slot: angle, kinds: [number], unit: deg}
  - name: FindLandmark
    description: Turn the camera until the landmark is in view and record where it is.
    duration_estimate: 10.0
    period: 0.1
    inputs:
      - {name: landmark, type: Landmark}
      - {name: image, type: StereoCameraImage, default: StereoCameraImage, trigger: true}
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
    params:
      - {name: landmark, slot: landmark, kinds: [representation]}
  - name: Localize
    description: Estimate the rover's pose from the landmarks found.
    duration_estimate: 1.0
    inputs:
      - {name: a, type: Landmark, default: A}
      - {name: b, type: Landmark, default: B}
    outputs:
      - {name: pose, type: Pose, default: Pose}
  - name: GotoLandmark
    description: Drive to the landmark and stop in front of it.
    duration_estimate: 60.0
    period: 0.1
    incompatible: [Wander]
    inputs:
      - {name: landmark, type: Landmark}
      - {name: pose, type: Pose, default: Pose, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
    params:
      - {name: landmark, slot: landmark, kinds: [representation]}
  - name: TrackLandmark
    description: Keep the camera on the landmark.
    termination: continuous
    period: 0.1
    inputs:
      - {name: landmark, type: Landmark}
      - {name: image, type: StereoCameraImage, default: StereoCameraImage, trigger: true}
    outputs:
      - {name: mast, type: CameraMast, default: CameraMast}
    params:
      - {name: landmark, slot: landmark, kinds: [representation]}
  - name: MoveForward
    description: Drive straight ahead by a distance (negative = backwards).
    duration_estimate: 10.0
    period: 0.1
    incompatible: [Wander]
    inputs:
      - {name: distance, type: number}
      - {name: pose, type: Pose, default: Pose, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
    params:
      - {name: distance, slot: distance, kinds: [number], unit: m}
  - name: Turn
    description: Turn on the spot by an angle (positive = left).
    duration_estimate: 5.0
    period: 0.1
    incompatible: [Wander]
    inputs:
      - {name: angle, type: number}
      - {name: pose, type: Pose, default: Pose, trigger: true}
    outputs:
      - {name: locomotor, type: Locomotor, default: Locomotor}
    params:
      - {name: angle, slot: angle, kinds: [number], unit: deg}
