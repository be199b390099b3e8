// The rover as the simulator sees it, read from its URDF (urdfdom): the
// kinematic tree, the visual and collision shapes of every link, the drive
// (differential or Ackermann) with its wheel geometry and limits, the mast
// joints, the cameras and the sonars. Plain C++17 with Eigen and urdfdom,
// no ROS. What the simulator reads, and the naming conventions it relies on,
// are in docs/simulator.md ("The rover description").
#ifndef SSTAR_SIM_ROVER_MODEL_H
#define SSTAR_SIM_ROVER_MODEL_H

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "sstar_sim/world.h"

namespace sstar::sim {

/// A URDF geometry primitive. Box: `size` is the full extents. Cylinder:
/// `radius` and `length`, its axis along the shape frame's z (URDF's
/// convention). Sphere: `radius`.
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double radius = 0;
  double length = 0;
};

/// One visual or collision element of a link: its shape, placed by `origin`
/// in the link's frame.
struct LinkShape {
  int link = -1;  // index into RoverModel::links
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Shape shape;
  Colour colour;  // visuals: the material's colour (grey when it has none)
};

struct JointModel {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent = -1;  // link indices
  int child = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in the parent's at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();            // unit length, in the joint frame
  double lower = 0, upper = 0;  // position limits (revolute, prismatic)
  double velocity = 0;          // speed limit (<limit velocity>), 0 = none given
  double acceleration = 0;      // <sstar_limits acceleration>, 0 = none given

  bool moves() const { return type != Type::kFixed; }
};

struct CameraModel {
  std::string name;
  int link = -1;  // the optical frame (z forward, x right, y down)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // the sensor's <origin> in that link
  int width = 0, height = 0;
  double hfov = 0;  // rad
  double near = 0, far = 0;
  double rate = 0;  // Hz
};

/// A sonar: a cone of rays about the x axis of its frame (sensor_msgs/Range
/// convention), `h_samples` x `v_samples` rays between the min and max
/// angles, range from `range_min` to `range_max` in steps of `resolution`.
struct SonarModel {
  std::string name;
  int link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  int h_samples = 1, v_samples = 1;
  double h_min = 0, h_max = 0, v_min = 0, v_max = 0;
  double range_min = 0, range_max = 0, resolution = 0;
  double rate = 0;  // Hz

  /// The cone's full opening angle (sensor_msgs/Range field_of_view).
  double fieldOfView() const;
};

enum class DriveKind { kDifferential, kAckermann };

struct RoverModel {
  std::string source;  // the file (or name) it was read from
  std::string name;    // <robot name>
  std::vector<std::string> links;  // links[0] is the root (base_footprint)
  std::vector<JointModel> joints;  // parents before children
  std::vector<LinkShape> visuals;
  std::vector<LinkShape> collisions;
  int base_link = -1;

  DriveKind drive = DriveKind::kDifferential;
  // The driven wheels: left and right joints (differential: the two wheels;
  // Ackermann: the rear wheels), their radius, their separation (track) and
  // the speed and acceleration limits of the wheel joints (rad/s, rad/s^2).
  int left_wheel = -1, right_wheel = -1;  // joint indices
  double wheel_radius = 0;
  double wheel_separation = 0;
  double wheel_max_speed = 0;
  double wheel_max_acceleration = 0;
  // Ackermann only: the front steering joints, the wheelbase (rear axle to
  // front axle, m), the steering limit (rad) and steering rate (rad/s).
  int left_steer = -1, right_steer = -1;
  std::vector<int> front_wheels;  // free-rolling front wheel joints
  double wheelbase = 0;
  double max_steer = 0;
  double steer_speed = 0;

  // The mast (joint indices): lift (prismatic), yaw, pitch, roll.
  int mast_lift = -1, mast_yaw = -1, mast_pitch = -1, mast_roll = -1;

  std::vector<int> bumpers;  // links named bumper_*, in file order
  std::vector<CameraModel> cameras;
  std::vector<SonarModel> sonars;
  int left_camera = -1, right_camera = -1;  // indices into cameras, when there is a stereo pair

  int linkIndex(const std::string& link_name) const;
  int jointIndex(const std::string& joint_name) const;

  /// Every link's pose in the root frame (base_footprint) with the joints at
  /// `q` (one value per joint, by joint index; fixed joints ignore theirs).
  /// `out` is resized to links.size(); reusing it avoids allocation.
  void linkPoses(const std::vector<double>& q, std::vector<Eigen::Isometry3d>& out) const;

  /// Whether a link's pose relative to base_link is the same for every q
  /// that the simulator's collision model uses: true when the chain from
  /// base_link to it has only fixed joints and wheel joints (a wheel turning
  /// about its axle keeps its collision cylinder in place).
  bool rigidWithBase(int link) const;

  /// The stereo baseline: the distance between the two cameras' optical
  /// centres (0 without a stereo pair).
  double stereoBaseline() const;
};

/// Reads a rover description. Every problem is appended to `errors`
/// ("file: what is wrong", naming the element); returns true, and fills
/// `out`, only when there were none. Never throws.
bool loadRoverModel(const std::string& path, RoverModel& out, std::vector<std::string>& errors);

/// The same from URDF text; `name` is used in errors.
bool loadRoverModelFromString(const std::string& xml, const std::string& name, RoverModel& out,
                              std::vector<std::string>& errors);

}  // namespace sstar::sim

#endif  // SSTAR_SIM_ROVER_MODEL_H
