// The S* rover's collision parts and sonars, written out by hand from
// urdf/urdf/sstar_rover.urdf (in base_footprint; base_link is 0.08 m up; mast
// retracted), for the collision world's tests and benchmark, which use the
// collision library without the URDF loader. Bumpers: front, rear, left,
// right, so bumper bits 0..3 in that order.
#pragma once

#include <string>
#include <vector>

#include "sstar_sim/collision.h"

namespace sstar::sim::fixtures {

constexpr double kPi = 3.14159265358979323846;

/// A pose from a position and roll, pitch, yaw (URDF's rpy order).
inline Eigen::Isometry3d at(double x, double y, double z, double roll = 0, double pitch = 0,
                            double yaw = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

inline RobotPart box(const std::string& name, double sx, double sy, double sz,
                     const Eigen::Isometry3d& pose, bool bumper = false) {
  RobotPart p;
  p.name = name;
  p.kind = RobotPart::Kind::kBox;
  p.size = Eigen::Vector3d(sx, sy, sz);
  p.pose = pose;
  p.bumper = bumper;
  return p;
}
inline RobotPart cylinder(const std::string& name, double r, double l,
                          const Eigen::Isometry3d& pose) {
  RobotPart p;
  p.name = name;
  p.kind = RobotPart::Kind::kCylinder;
  p.radius = r;
  p.length = l;
  p.pose = pose;
  return p;
}
inline RobotPart sphere(const std::string& name, double r, const Eigen::Isometry3d& pose) {
  RobotPart p;
  p.name = name;
  p.kind = RobotPart::Kind::kSphere;
  p.radius = r;
  p.pose = pose;
  return p;
}

/// Where sonar i sits (its frame in base_footprint): i * 45 degrees from the front.
inline Eigen::Isometry3d sonarPose(int i) {
  const double sx[8] = {0.15, 0.1, -0.05, -0.2, -0.25, -0.2, -0.05, 0.1};
  const double sy[8] = {0, 0.15, 0.15, 0.15, 0, -0.15, -0.15, -0.15};
  return at(sx[i], sy[i], 0.17, 0, 0, i * kPi / 4);
}

inline std::vector<RobotPart> rover() {
  const double bl = 0.08;
  std::vector<RobotPart> parts;
  parts.push_back(box("base_link", 0.4, 0.3, 0.15, at(-0.05, 0, bl + 0.035)));
  parts.push_back(cylinder("left_wheel_link", 0.08, 0.04, at(0, 0.18, bl, kPi / 2)));
  parts.push_back(cylinder("right_wheel_link", 0.08, 0.04, at(0, -0.18, bl, kPi / 2)));
  parts.push_back(sphere("caster_link", 0.03, at(-0.2, 0, bl - 0.05)));
  parts.push_back(box("bumper_front", 0.01, 0.44, 0.06, at(0.155, 0, bl), true));
  parts.push_back(box("bumper_rear", 0.01, 0.44, 0.06, at(-0.255, 0, bl), true));
  parts.push_back(box("bumper_left", 0.4, 0.01, 0.06, at(-0.05, 0.215, bl), true));
  parts.push_back(box("bumper_right", 0.4, 0.01, 0.06, at(-0.05, -0.215, bl), true));
  for (int i = 0; i < 8; ++i) {
    // The sonar link's cylinder, its axis along the link's x axis.
    parts.push_back(cylinder("sonar_" + std::to_string(i), 0.02, 0.015,
                             sonarPose(i) * at(0, 0, 0, 0, kPi / 2, 0)));
  }
  parts.push_back(cylinder("mast_base_link", 0.025, 0.45, at(0.05, 0, bl + 0.11 + 0.105)));
  return parts;
}

}  // namespace sstar::sim::fixtures
