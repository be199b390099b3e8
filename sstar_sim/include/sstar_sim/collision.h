// The simulator's collision world (Bullet): what the rovers touch, how far a
// step of motion may go before a rover hits something, which bumpers are in
// contact, and what the sonars read. Plain C++17 with Eigen; Bullet is an
// implementation detail (not in this header). No ROS. Semantics in
// docs/simulator.md, "Collision and sonar".
//
// The rover model is kinematic: nothing here integrates forces. The caller
// proposes a planar motion, freeFraction() says how much of it is free, and
// the caller places the rover with setRobotPose().
//
// Units are SI (m, rad); axes REP 103 (x forward, y left, z up). A robot's
// base frame is on the ground (base_footprint, z = 0): robots move in the
// plane (x, y, yaw) and the parts carry their own heights.
//
// Not thread-safe: every query reuses scratch buffers of the object (that is
// how a query avoids heap allocation), so queries are non-const.
#ifndef SSTAR_SIM_COLLISION_H
#define SSTAR_SIM_COLLISION_H

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sstar_sim/world.h"

namespace sstar::sim {

/// One convex piece of a robot's collision geometry (a URDF <collision>
/// element, placed in the robot's base frame).
struct RobotPart {
  enum class Kind { kBox, kCylinder, kSphere };
  std::string name;  // for errors and diagnostics (e.g. the link's name)
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents
  double radius = 0;                               // cylinder, sphere
  double length = 0;                               // cylinder, along the part frame's z (URDF)
  /// The part frame in the robot's base frame (base_footprint).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// A contact sensor (a bumper_* link): bumperContacts() reports it. Every
  /// part, bumper or not, is solid for motion.
  bool bumper = false;
};

/// A planar pose of a robot's base frame: position (m) and yaw (rad).
struct PlanarPose {
  double x = 0, y = 0, yaw = 0;
};

/// A sonar: a cone of h_samples x v_samples rays about the x axis of its
/// frame. Ray (i, j) leaves at azimuth h_min + i (h_max - h_min) / (h_samples
/// - 1) about the frame's z and elevation v_min + j (...) towards its +z (one
/// sample: the middle of the interval). The defaults are the S* rover's.
struct SonarSpec {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the sonar frame in the base frame
  int h_samples = 5, v_samples = 5;
  double h_min = -0.2618, h_max = 0.2618;   // rad
  double v_min = -0.2618, v_max = 0.2618;   // rad
  double range_min = 0.1, range_max = 4.0;  // m
  double resolution = 0.01;                 // m; 0 = not quantised
  double noise_stddev = 0;                  // m, Gaussian
};

class CollisionWorld {
 public:
  /// freeFraction() stops a part this far (m) from what it would hit, so
  /// that a stopped rover is not touching (and can always move away).
  static constexpr double kSkin = 0.002;
  /// A bumper is in contact with a solid closer than this (m); larger than
  /// kSkin, so a rover stopped by freeFraction() feels what stopped it.
  static constexpr double kContactMargin = 0.005;
  /// Limits on a robot description.
  static constexpr int kMaxParts = 1024;
  static constexpr int kMaxBumpers = 64;
  static constexpr double kMinPartSize = 0.001;    // m, as for world objects
  static constexpr double kMaxPartSize = 100.0;    // m
  static constexpr double kMaxPartOffset = 100.0;  // m from the base frame

  /// Builds the Bullet objects of `world` (which need not outlive this).
  /// Throws std::invalid_argument naming the object when one is degenerate
  /// (non-finite, or a size below 0.001 m; the loader already rejects
  /// these, a world built in code may not).
  explicit CollisionWorld(const World& world);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// The world objects in the collision world: solid ones (collides and not
  /// traversable) and sonar-visible ones (an object may be both).
  int solidCount() const;
  int sonarVisibleCount() const;

  /// Adds a robot made of `parts` at `pose`; returns its id (0, 1, ... in
  /// order). Throws std::invalid_argument, naming the part, for an empty or
  /// too long list, a size not finite or outside [0.001, 100] m, a pose
  /// that is not finite, farther than 100 m from the base frame or not a
  /// rotation, or more than 64 bumpers. Does not check that the pose is
  /// free (see freeFraction() and clearance()).
  int addRobot(const std::vector<RobotPart>& parts, const std::string& name = "",
               const PlanarPose& pose = {});
  int robotCount() const;
  const std::string& robotName(int robot) const;

  /// Places a robot (no collision check). Throws std::invalid_argument for
  /// a non-finite pose, std::out_of_range for an unknown robot.
  void setRobotPose(int robot, double x, double y, double yaw);
  PlanarPose robotPose(int robot) const;
  /// Moves part `part` (index into the parts given to addRobot) to `pose`
  /// in the base frame, for parts on moving joints (the mast). No collision
  /// check; same validation as addRobot.
  void setPartPose(int robot, int part, const Eigen::Isometry3d& pose);

  /// The fraction in [0, 1] of the step from `from` to `to` that the robot
  /// can make before one of its parts comes within kSkin of a solid object
  /// or another robot. The path is the linear interpolation of x, y and yaw
  /// (the yaw difference taken the short way round, in [-pi, pi]); it is
  /// swept continuously (conservative advancement), so no step is too fast
  /// to be caught, however thin the obstacle. A part that starts touching
  /// (closer than kSkin) blocks only a motion that brings it closer: a
  /// rover against a wall can back away and turn away.
  double freeFraction(int robot, const PlanarPose& from, const PlanarPose& to);
  /// freeFraction() from the robot's present pose, then places it at the
  /// free part of the step; returns the fraction.
  double moveRobot(int robot, const PlanarPose& to);
  /// The pose a fraction `f` along the step (yaw the short way round).
  static PlanarPose interpolate(const PlanarPose& from, const PlanarPose& to, double f);

  /// Bit k: the k-th bumper part (in the order of the parts) is within
  /// kContactMargin of a solid object or another robot.
  uint64_t bumperContacts(int robot);
  int bumperCount(int robot) const;
  /// The index into the robot's parts of its k-th bumper.
  int bumperPart(int robot, int k) const;

  /// The distance from the robot's solid parts to the nearest solid object
  /// or other robot, looking no farther than `horizon` (returns `horizon`
  /// when nothing is nearer; negative when penetrating).
  double clearance(int robot, double horizon = 1.0);

  /// The exact distance of the nearest sonar return of the cone (m), or
  /// +inf when no ray hits anything within range_max. No noise, no
  /// quantisation, no minimum range. Throws std::invalid_argument for an
  /// unusable spec (samples outside [1, 64], non-finite angles, not
  /// 0 <= range_min < range_max <= 1000, resolution or noise < 0).
  double sonarDistance(int robot, const SonarSpec& spec);
  /// A sonar reading (REP 117): +inf when nothing returns within
  /// range_max, -inf when the nearest return is closer than range_min, else
  /// the nearest return plus Gaussian noise (noise_stddev), clamped to
  /// [range_min, range_max] and rounded to the resolution. Draws from `rng`
  /// (a fixed number of draws per call when noise_stddev > 0, none
  /// otherwise; a fixed mapping of the raw output, so the same seed gives
  /// the same readings with every standard library).
  double sonarRange(int robot, const SonarSpec& spec, std::mt19937_64& rng);
  double sonarRange(int robot, const SonarSpec& spec, std::mt19937& rng);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sstar::sim

#endif  // SSTAR_SIM_COLLISION_H
