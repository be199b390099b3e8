# The executive's robot binding for the simulated rover (sstar_sim's topics,
# relative to the rover's namespace). Format: docs/executive.md, "Binding the
# robot". A real rover gets a file of its own.
bindings:
  sensors:
    - {representation: CollisionSensor, type: bumpers, topic: bumpers, stale_after: 1.0}
    - representation: ProximitySensor
      type: ranges
      topics: [sonar/sonar_0, sonar/sonar_1, sonar/sonar_2, sonar/sonar_3,
               sonar/sonar_4, sonar/sonar_5, sonar/sonar_6, sonar/sonar_7]
      stale_after: 1.0
    - {representation: Pose, type: odometry, topic: odom, stale_after: 1.0}
    - {representation: MastState, type: mast_status, topic: mast/status, stale_after: 2.0}
    # Cameras render on demand and may be slow: not watched for staleness.
    - {representation: StereoCameraImage, type: stereo, topic: stereo, stale_after: 0}
  actuators:
    # Re-sent at `rate` Hz of ROS time: the drive brakes after 0.5 s without one.
    - {representation: Locomotor, type: twist, topic: cmd_vel, rate: 10}
    - {representation: CameraMast, type: mast_command, topic: mast/command}
