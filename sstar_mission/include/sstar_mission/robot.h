// The robot as the behaviour network sees it (thesis 5.3): the
// representations of its sensors and actuators, and the standard behaviours
// that drive it (locomotion, mast, the reflexes of figure 8). ROS-free: the
// executive node fills the sensor representations from topics and publishes
// the actuator representations as commands (docs/executive.md); the tests
// drive them directly.
//
// Units are SI and axes REP 103 (x forward, y left, z up; angles
// counter-clockwise positive). Manifest parameters say which unit a bare
// number in a mission is in (`move forward (2)` is 2 m, `turn (90)` and
// `turn camera (45)` are degrees).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/registry.h"
#include "sstar_mission/catalog.h"

namespace sstar::robot {

/// The locomotor (actuator "Locomotor"): forward speed and turn rate. A
/// fusing representation: every driving behaviour contributes, the value is
/// the sum (5.5.5), and a behaviour that ends or is inhibited takes its
/// contribution back, so the rover stops when nothing drives it.
struct Velocity {
  double speed = 0;      ///< m/s, forward
  double turn_rate = 0;  ///< rad/s, counter-clockwise
};
inline Velocity operator+(const Velocity& a, const Velocity& b) {
  return {a.speed + b.speed, a.turn_rate + b.turn_rate};
}

/// The bumpers (sensor "CollisionSensor").
struct Contact {
  bool contact = false;              ///< any bumper pressed
  uint64_t bumps = 0;                ///< presses so far (rising edges)
  std::vector<std::string> pressed;  ///< the pressed bumpers' names
};

/// One range finder's latest reading.
struct RangeReading {
  std::string name;
  double bearing = 0;  ///< rad, direction of the sensor in the base frame
  double range = std::numeric_limits<double>::infinity();  ///< m; +inf = nothing in range
  double min_range = 0, max_range = 0;                     ///< m, the sensor's limits
  double x = 0, y = 0;  ///< m, the sensor's position in the base frame (0 0 when unknown)
};

/// The range finders (sensor "ProximitySensor", type "Proximity").
struct Proximity {
  /// m, the nearest obstacle any sensor sees (+inf: none in range).
  double min_range = std::numeric_limits<double>::infinity();
  double min_bearing = 0;  ///< rad, the direction of that reading
  std::vector<RangeReading> readings;
  /// The nearest reading within `half_width` rad of `bearing` (+inf if none).
  double nearestWithin(double bearing, double half_width) const;
};

/// The rover's pose from odometry (sensor "Pose"), in its odom frame.
struct Pose2D {
  double x = 0, y = 0;  ///< m
  double theta = 0;     ///< rad
  double speed = 0;     ///< m/s, measured forward speed
  double turn_rate = 0; ///< rad/s, measured
};

/// The mast's commanded pose (actuator "CameraMast"): written by the mast
/// behaviours, sent as an absolute mast command.
struct MastTarget {
  double height = 0;  ///< m, extension (0 = lowered)
  double roll = 0, pitch = 0, yaw = 0;  ///< rad; pitch positive = looking down
};

/// The mast's measured state (sensor "MastState").
struct MastState {
  double height = 0;
  double roll = 0, pitch = 0, yaw = 0;
  bool busy = false;  ///< moving to a commanded target
  bool known = false; ///< a status has arrived
};

/// An image's pixels (no ROS type: the node copies sensor_msgs/Image in).
struct Image {
  uint32_t width = 0, height = 0;
  std::string encoding;  ///< sensor_msgs/image_encodings names ("rgb8", ...)
  uint32_t step = 0;     ///< bytes per row
  std::vector<uint8_t> data;
};

/// The stereo camera (sensor "StereoCameraImage"): the latest synchronised
/// pair and its pinhole model. Mirrored by its metadata, never its pixels.
struct StereoFrame {
  int64_t frame = 0;  ///< pairs received so far
  double stamp = 0;   ///< s, the pair's capture time
  uint32_t width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pixels, the left camera
  double baseline = 0;                    ///< m, from the right camera's P[3] = -fx * B
  std::shared_ptr<const Image> left, right;
};

/// A command for the robot's own locomotor controller (actuator
/// "LocomotorTask"): drive a distance or turn an angle, and report back in
/// LocomotorState. The executive sends it as a blocking sstar_msgs/
/// LocomotorCommand; it owns the wheels until it ends (docs/executive.md).
struct LocomotorTask {
  enum Mode : uint8_t { kNone = 0, kStop = 1, kDistance = 2, kAngle = 3 };
  uint8_t mode = kNone;
  double distance = 0;  ///< m (kDistance), negative = backwards
  double angle = 0;     ///< rad (kAngle), positive = counter-clockwise
  double speed = 0;     ///< m/s or rad/s limit; 0 = the robot's default
  uint32_t id = 0;      ///< echoed in LocomotorState::command_id
};

/// The locomotor controller's report (sensor "LocomotorState"); `state` has
/// sstar_msgs/LocomotorStatus's values.
struct LocomotorState {
  enum State : uint8_t { kIdle = 0, kRunning = 1, kSucceeded = 2, kAborted = 3, kRefused = 4 };
  uint32_t command_id = 0;  ///< the current or last command
  bool busy = false;
  uint8_t state = kIdle;
  double time_left = 0;  ///< s
  bool known = false;    ///< a status has arrived
};

/// Names of the robot's representations (the defaults of the manifests).
inline constexpr const char* kLocomotor = "Locomotor";
inline constexpr const char* kCollisionSensor = "CollisionSensor";
inline constexpr const char* kProximitySensor = "ProximitySensor";
inline constexpr const char* kPose = "Pose";
inline constexpr const char* kCameraMast = "CameraMast";
inline constexpr const char* kMastState = "MastState";
inline constexpr const char* kStereoCameraImage = "StereoCameraImage";
inline constexpr const char* kLocomotorTask = "LocomotorTask";
inline constexpr const char* kLocomotorState = "LocomotorState";

/// The robot's representations in a network.
struct RobotRepresentations {
  std::shared_ptr<FusingRepresentation<Velocity>> locomotor;
  std::shared_ptr<TypedRepresentation<Contact>> collision;
  std::shared_ptr<TypedRepresentation<Proximity>> proximity;
  std::shared_ptr<TypedRepresentation<Pose2D>> pose;
  std::shared_ptr<TypedRepresentation<MastTarget>> mast;
  std::shared_ptr<TypedRepresentation<MastState>> mast_state;
  std::shared_ptr<TypedRepresentation<StereoFrame>> stereo;
  std::shared_ptr<TypedRepresentation<LocomotorTask>> task;
  std::shared_ptr<TypedRepresentation<LocomotorState>> task_state;
};

/// Adds every robot representation to `net` (throws ConfigError if a name is taken).
RobotRepresentations addRobotRepresentations(Network& net);

/// The robot's representations and symbols (MIN_PROXIMITY, speed) for the
/// compiler's catalog, with their roles (sensor, actuator).
void addRobotToCatalog(mission::Catalog& catalog);

/// Registers the standard behaviours in `registry` (idempotent): MoveForward,
/// Turn, DriveDistance, TurnAngle, Wait, StandStill, RaiseMast, LowerMast,
/// TurnCamera, Collide, Wander
/// (docs/executive.md lists their manifests). The executive's registry is
/// BehaviourRegistry::global(); tests may use their own.
void registerRobotBehaviours(BehaviourRegistry& registry);

}  // namespace sstar::robot

namespace sstar {
template <>
struct RepresentationTraits<robot::Velocity> {
  static const char* typeName() { return "Locomotor"; }
  static FieldTable<robot::Velocity> fields();
};
template <>
struct RepresentationTraits<robot::Contact> {
  static const char* typeName() { return "CollisionSensor"; }
  static FieldTable<robot::Contact> fields();
};
template <>
struct RepresentationTraits<robot::Proximity> {
  static const char* typeName() { return "Proximity"; }
  static FieldTable<robot::Proximity> fields();
};
template <>
struct RepresentationTraits<robot::Pose2D> {
  static const char* typeName() { return "Pose"; }
  static FieldTable<robot::Pose2D> fields();
};
template <>
struct RepresentationTraits<robot::MastTarget> {
  static const char* typeName() { return "CameraMast"; }
  static FieldTable<robot::MastTarget> fields();
};
template <>
struct RepresentationTraits<robot::MastState> {
  static const char* typeName() { return "MastState"; }
  static FieldTable<robot::MastState> fields();
};
template <>
struct RepresentationTraits<robot::StereoFrame> {
  static const char* typeName() { return "StereoCameraImage"; }
  static FieldTable<robot::StereoFrame> fields();
};
template <>
struct RepresentationTraits<robot::LocomotorTask> {
  static const char* typeName() { return "LocomotorTask"; }
  static FieldTable<robot::LocomotorTask> fields();
};
template <>
struct RepresentationTraits<robot::LocomotorState> {
  static const char* typeName() { return "LocomotorState"; }
  static FieldTable<robot::LocomotorState> fields();
};
}  // namespace sstar
