// Plain rigid-body math over a urdfdom model, for the URDF tests: rotation
// matrices, transforms, forward kinematics at given joint positions, and the
// support function of collision geometry (how far a box, cylinder or sphere
// reaches in a direction).
#pragma once

#include <urdf_model/model.h>

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace sstar_description_test {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 toVec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

// Row-major 3x3 matrix.
struct Mat3 {
  std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  double operator()(int r, int c) const { return m[3 * r + c]; }
  double& operator()(int r, int c) { return m[3 * r + c]; }
  Vec3 col(int c) const { return {m[c], m[3 + c], m[6 + c]}; }
};

inline Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += a(i, k) * b(k, j);
      r(i, j) = s;
    }
  return r;
}

inline Vec3 operator*(const Mat3& a, Vec3 v) {
  return {a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z, a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z,
          a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z};
}

inline Mat3 transpose(const Mat3& a) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(j, i);
  return r;
}

// The rotation of a unit quaternion (urdfdom stores rpy as a quaternion).
inline Mat3 fromQuaternion(const urdf::Rotation& q) {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  const double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
  Mat3 r;
  r.m = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
         2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  return r;
}

// Rotation by `angle` about the unit vector `axis` (Rodrigues).
inline Mat3 axisAngle(Vec3 axis, double angle) {
  const double n = norm(axis);
  const double x = axis.x / n, y = axis.y / n, z = axis.z / n;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  Mat3 r;
  r.m = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
         t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
         t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  return r;
}

// Fixed-axis roll about x, then pitch about y, then yaw about z, as URDF's rpy.
inline Mat3 fromRPY(double roll, double pitch, double yaw) {
  return axisAngle({0, 0, 1}, yaw) * axisAngle({0, 1, 0}, pitch) * axisAngle({1, 0, 0}, roll);
}

// A rigid transform: a point p in the child frame is R * p + t in the parent.
struct Transform {
  Mat3 R;
  Vec3 t;
  Vec3 apply(Vec3 p) const { return R * p + t; }
};

inline Transform operator*(const Transform& a, const Transform& b) { return {a.R * b.R, a.R * b.t + a.t}; }

inline Transform inverse(const Transform& a) {
  const Mat3 rt = transpose(a.R);
  return {rt, -1.0 * (rt * a.t)};
}

inline Transform fromPose(const urdf::Pose& p) { return {fromQuaternion(p.rotation), toVec(p.position)}; }

using JointPositions = std::map<std::string, double>;

// The transform from a joint's parent link to its child link at position q.
inline Transform jointTransform(const urdf::Joint& j, double q) {
  Transform motion;
  const Vec3 axis = toVec(j.axis);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      motion.R = axisAngle(axis, q);
      break;
    case urdf::Joint::PRISMATIC:
      motion.t = q * axis;
      break;
    case urdf::Joint::FIXED:
      break;
    default:
      throw std::runtime_error("joint type not handled by the test kinematics: " + j.name);
  }
  return fromPose(j.parent_to_joint_origin_transform) * motion;
}

// The pose of `link` in the root link's frame, joints at `q` (absent: 0).
inline Transform linkPose(const urdf::ModelInterface& model, const std::string& link, const JointPositions& q = {}) {
  urdf::LinkConstSharedPtr l = model.getLink(link);
  if (!l) throw std::runtime_error("no link " + link);
  Transform pose;
  while (l->parent_joint) {
    const auto it = q.find(l->parent_joint->name);
    pose = jointTransform(*l->parent_joint, it == q.end() ? 0.0 : it->second) * pose;
    l = model.getLink(l->parent_joint->parent_link_name);
  }
  return pose;
}

// The pose of frame `b` in frame `a`.
inline Transform relativePose(const urdf::ModelInterface& model, const std::string& a, const std::string& b,
                              const JointPositions& q = {}) {
  return inverse(linkPose(model, a, q)) * linkPose(model, b, q);
}

// How far the geometry, placed by `pose` (geometry frame in the reference
// frame), reaches along the unit direction d: max over its points of p . d.
inline double support(const urdf::Geometry& g, const Transform& pose, Vec3 d) {
  const double centre = dot(pose.t, d);
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      return centre + static_cast<const urdf::Sphere&>(g).radius;
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      const double half[3] = {b.dim.x / 2, b.dim.y / 2, b.dim.z / 2};
      double r = 0;
      for (int i = 0; i < 3; ++i) r += std::fabs(dot(pose.R.col(i), d)) * half[i];
      return centre + r;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      const double a = dot(pose.R.col(2), d);  // URDF cylinders lie along their z axis
      return centre + std::fabs(a) * c.length / 2 + c.radius * std::sqrt(std::max(0.0, 1 - a * a));
    }
    default:
      throw std::runtime_error("geometry type not handled by the test kinematics");
  }
}

}  // namespace sstar_description_test
