// Tests of the S* rover descriptions (urdf/sstar_rover.urdf, differential
// drive, and urdf/sstar_rover_ackermann.urdf, car-like drive) against the
// design documented in urdf/README.md: frames, joints and their limits,
// optical frames and the stereo baseline, sonar ring, bumpers, inertias,
// the urdfdom sensor elements, the drive description a simulator derives,
// and check_urdf.

#include "rover_kinematics.h"

#include <gtest/gtest.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <urdf_sensor/sensor.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#ifndef SSTAR_DESCRIPTION_URDF_DIR
#error "SSTAR_DESCRIPTION_URDF_DIR must name the folder of the URDF files"
#endif

namespace {

using namespace sstar_description_test;

constexpr double kEps = 1e-9;
constexpr double kPi = 3.141592653589793;

// The design (urdf/README.md).
constexpr double kWheelRadius = 0.08;
constexpr double kWheelWidth = 0.04;
constexpr double kTrack = 0.36;  // wheel separation, centre to centre
constexpr double kWheelVelocity = 6.25;  // rad/s: 0.5 m/s
constexpr double kWheelbase = 0.24;      // Ackermann: rear axle to front axle
constexpr double kSteerLimit = 0.5236;   // rad, 30 deg
constexpr double kBaseline = 0.12;
constexpr int kSonarCount = 8;
constexpr double kSonarHalfAngle = 0.2618;  // rad: a 30 deg cone
constexpr double kSonarMinRange = 0.10, kSonarMaxRange = 4.0, kSonarResolution = 0.01;
const Vec3 kBodySize{0.40, 0.30, 0.15};

std::string urdfPath(const std::string& name) { return std::string(SSTAR_DESCRIPTION_URDF_DIR) + "/" + name + ".urdf"; }

const std::vector<std::string> kVirtualFrames = {"base_footprint", "left_camera_optical_frame",
                                                 "right_camera_optical_frame"};
const std::vector<std::string> kBumpers = {"bumper_front", "bumper_rear", "bumper_left", "bumper_right"};
const std::vector<std::string> kMastJoints = {"mast_lift_joint", "mast_yaw_joint", "mast_pitch_joint",
                                              "mast_roll_joint"};

bool isVirtual(const std::string& link) {
  return std::find(kVirtualFrames.begin(), kVirtualFrames.end(), link) != kVirtualFrames.end();
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void expectVec(Vec3 actual, Vec3 expected, double tol, const std::string& what) {
  EXPECT_NEAR(actual.x, expected.x, tol) << what;
  EXPECT_NEAR(actual.y, expected.y, tol) << what;
  EXPECT_NEAR(actual.z, expected.z, tol) << what;
}

// The drive a simulator selects from the description: Ackermann when joints
// named *_steer_joint exist, differential otherwise (README, "Drive types").
enum class Drive { Differential, Ackermann };

Drive driveType(const urdf::ModelInterface& model) {
  for (const auto& [name, joint] : model.joints_)
    if (endsWith(name, "_steer_joint")) return Drive::Ackermann;
  return Drive::Differential;
}

// Wheel radius: the radius of the wheel link's collision cylinder.
double wheelRadius(const urdf::ModelInterface& model, const std::string& wheel_link) {
  const auto link = model.getLink(wheel_link);
  if (!link || !link->collision || link->collision->geometry->type != urdf::Geometry::CYLINDER) return -1;
  return std::static_pointer_cast<urdf::Cylinder>(link->collision->geometry)->radius;
}

// Body centre: the origin of base_link's collision box.
Vec3 bodyCentre(const urdf::ModelInterface& model) {
  return toVec(model.getLink("base_link")->collision->origin.position);
}

// The <sensor> elements at the top level of <robot>, read with TinyXML and
// urdfdom's sensor parser.
struct SensorDescription {
  std::string name;
  urdf::Sensor sensor;           // name, parent link, origin (urdf::parseSensor)
  bool parsed = false;           // parseSensor's result
  std::shared_ptr<urdf::Camera> camera;  // from parseSensor (camera sensors)
  std::shared_ptr<urdf::Ray> ray;        // from urdf::parseRay (see below)
  double update_rate = -1;       // the update_rate attribute (urdfdom 3.0 does not read it)
  double range_min = -1, range_max = -1, range_resolution = -1;  // <ray><range .../>
  int kinds = 0;                 // how many of <camera>, <ray> the element has
};

std::vector<SensorDescription> readSensors(const std::string& path) {
  std::vector<SensorDescription> out;
  TiXmlDocument doc(path);
  if (!doc.LoadFile()) throw std::runtime_error("cannot read " + path + ": " + doc.ErrorDesc());
  for (TiXmlElement* e = doc.RootElement()->FirstChildElement("sensor"); e; e = e->NextSiblingElement("sensor")) {
    SensorDescription d;
    d.name = e->Attribute("name") ? e->Attribute("name") : "";
    d.parsed = urdf::parseSensor(d.sensor, e);
    d.kinds = (e->FirstChildElement("camera") ? 1 : 0) + (e->FirstChildElement("ray") ? 1 : 0);
    e->QueryDoubleAttribute("update_rate", &d.update_rate);
    if (d.sensor.sensor && d.sensor.sensor->type == urdf::VisualSensor::CAMERA)
      d.camera = std::dynamic_pointer_cast<urdf::Camera>(d.sensor.sensor);
    if (TiXmlElement* ray = e->FirstChildElement("ray")) {
      // urdfdom 3.0.1's parseRay fills the Ray but always returns false, so
      // parseSensor drops ray sensors (sensor.sensor is null): call parseRay
      // directly and ignore its result.
      d.ray = std::make_shared<urdf::Ray>();
      (void)urdf::parseRay(*d.ray, ray);
      if (TiXmlElement* range = ray->FirstChildElement("range")) {
        range->QueryDoubleAttribute("min", &d.range_min);
        range->QueryDoubleAttribute("max", &d.range_max);
        range->QueryDoubleAttribute("resolution", &d.range_resolution);
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

// The acceleration limit of a joint: <sstar_limits acceleration=".."/> in the
// <joint> element (an S* extension; -1 when absent).
double accelerationLimit(const std::string& path, const std::string& joint) {
  TiXmlDocument doc(path);
  if (!doc.LoadFile()) return -1;
  for (TiXmlElement* e = doc.RootElement()->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    if (!e->Attribute("name") || joint != e->Attribute("name")) continue;
    double a = -1;
    if (TiXmlElement* l = e->FirstChildElement("sstar_limits")) l->QueryDoubleAttribute("acceleration", &a);
    return a;
  }
  return -1;
}

// Runs a shell command; its exit status and output (stdout and stderr).
int run(const std::string& command, std::string& output) {
  output.clear();
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Total mass and centre of mass (in base_footprint) at joint positions q.
std::pair<double, Vec3> centreOfMass(const urdf::ModelInterface& model, const JointPositions& q) {
  double m = 0;
  Vec3 c;
  for (const auto& [name, link] : model.links_) {
    if (!link->inertial) continue;
    const Vec3 p = linkPose(model, name, q).apply(toVec(link->inertial->origin.position));
    m += link->inertial->mass;
    c = c + link->inertial->mass * p;
  }
  return {m, (1.0 / m) * c};
}

// Signed distance of p inside the convex polygon (counter-clockwise), > 0 inside.
double insideMargin(const std::vector<Vec3>& polygon, Vec3 p) {
  double margin = 1e9;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const Vec3 e = b - a;
    const double cross = e.x * (p.y - a.y) - e.y * (p.x - a.x);
    margin = std::min(margin, cross / std::hypot(e.x, e.y));
  }
  return margin;
}

// ---------------------------------------------------------------------------
// Checks common to both rovers.

class RoverTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    path_ = urdfPath(GetParam());
    model_ = urdf::parseURDFFile(path_);
    ASSERT_TRUE(model_) << "urdfdom cannot parse " << path_;
  }
  const urdf::ModelInterface& model() const { return *model_; }
  urdf::JointConstSharedPtr joint(const std::string& name) const {
    auto j = model_->getJoint(name);
    EXPECT_TRUE(j) << "no joint " << name << " in " << path_;
    return j;
  }

  std::string path_;
  urdf::ModelInterfaceSharedPtr model_;
};

TEST_P(RoverTest, ParsesWithBaseFootprintAsRoot) {
  EXPECT_EQ(model().getName(), GetParam());
  ASSERT_TRUE(model().getRoot());
  EXPECT_EQ(model().getRoot()->name, "base_footprint");
}

TEST_P(RoverTest, BaseFootprintIsOnTheGroundBelowBaseLink) {
  const auto j = joint("base_footprint_joint");
  ASSERT_TRUE(j);
  EXPECT_EQ(j->type, urdf::Joint::FIXED);
  EXPECT_EQ(j->parent_link_name, "base_footprint");
  EXPECT_EQ(j->child_link_name, "base_link");
  const Transform t = fromPose(j->parent_to_joint_origin_transform);
  expectVec(t.t, {0, 0, kWheelRadius}, kEps, "base_link above base_footprint by the wheel radius");
  for (int c = 0; c < 3; ++c) expectVec(t.R.col(c), Mat3().col(c), kEps, "base_link not rotated");

  // Nothing reaches below the ground (z = 0 in base_footprint), and the
  // wheels (and the caster) touch it.
  const Vec3 down{0, 0, -1};
  for (const auto& [name, link] : model().links_) {
    for (const auto& c : link->collision_array) {
      const double lowest = -support(*c->geometry, linkPose(model(), name) * fromPose(c->origin), down);
      EXPECT_GE(lowest, -kEps) << name << " reaches below the ground";
      if (name.find("wheel") != std::string::npos || name == "caster_link") {
        EXPECT_NEAR(lowest, 0.0, kEps) << name << " does not touch the ground";
      }
    }
  }
}

TEST_P(RoverTest, EveryPhysicalLinkHasInertialVisualAndCollision) {
  std::set<std::string> required = {"base_link",       "mast_base_link",  "mast_link",
                                    "mast_yaw_link",   "mast_pitch_link", "mast_roll_link",
                                    "camera_bar_link", "left_camera_link", "right_camera_link"};
  for (const auto& b : kBumpers) required.insert(b);
  for (int i = 0; i < kSonarCount; ++i) required.insert("sonar_" + std::to_string(i));
  for (const auto& r : required) EXPECT_TRUE(model().getLink(r)) << "missing link " << r;
  for (const auto& v : kVirtualFrames) EXPECT_TRUE(model().getLink(v)) << "missing frame " << v;

  for (const auto& [name, link] : model().links_) {
    if (isVirtual(name)) {
      EXPECT_FALSE(link->inertial || link->visual || link->collision) << name << " is a frame, without geometry";
      continue;
    }
    EXPECT_TRUE(link->inertial) << name << " has no <inertial>";
    EXPECT_TRUE(link->collision) << name << " has no <collision>";
    ASSERT_FALSE(link->visual_array.empty()) << name << " has no <visual>";
    for (const auto& v : link->visual_array) {
      ASSERT_TRUE(v->material) << name << ": a visual without a material";
      EXPECT_GT(v->material->color.a, 0.0f) << name << ": material " << v->material_name << " has no colour";
    }
  }
}

TEST_P(RoverTest, InertiasArePositiveDefinite) {
  for (const auto& [name, link] : model().links_) {
    if (!link->inertial) continue;
    const auto& i = *link->inertial;
    EXPECT_GT(i.mass, 0.0) << name;
    // Sylvester's criterion on the inertia tensor.
    const double m1 = i.ixx;
    const double m2 = i.ixx * i.iyy - i.ixy * i.ixy;
    const double m3 = i.ixx * (i.iyy * i.izz - i.iyz * i.iyz) - i.ixy * (i.ixy * i.izz - i.iyz * i.ixz) +
                      i.ixz * (i.ixy * i.iyz - i.iyy * i.ixz);
    EXPECT_GT(m1, 0.0) << name;
    EXPECT_GT(m2, 0.0) << name;
    EXPECT_GT(m3, 0.0) << name;
    // The triangle inequality physics engines require of principal moments
    // (the tensors here are diagonal).
    EXPECT_DOUBLE_EQ(i.ixy, 0.0) << name;
    EXPECT_DOUBLE_EQ(i.ixz, 0.0) << name;
    EXPECT_DOUBLE_EQ(i.iyz, 0.0) << name;
    EXPECT_GE(i.ixx + i.iyy, i.izz * (1 - 1e-6)) << name;
    EXPECT_GE(i.iyy + i.izz, i.ixx * (1 - 1e-6)) << name;
    EXPECT_GE(i.izz + i.ixx, i.iyy * (1 - 1e-6)) << name;
  }
  const auto [mass, com] = centreOfMass(model(), {});
  EXPECT_GT(mass, 8.0);
  EXPECT_LT(mass, 15.0);
}

TEST_P(RoverTest, MastIsLiftThenYawPitchRollWithLimits) {
  struct Expected {
    const char* name;
    int type;
    const char* parent;
    const char* child;
    Vec3 axis;
    double lower, upper, velocity, acceleration;
  };
  const Expected expected[] = {
      {"mast_base_joint", urdf::Joint::FIXED, "base_link", "mast_base_link", {}, 0, 0, 0, 0},
      {"mast_lift_joint", urdf::Joint::PRISMATIC, "mast_base_link", "mast_link", {0, 0, 1}, 0.0, 0.40, 0.10, 0.2},
      {"mast_yaw_joint", urdf::Joint::REVOLUTE, "mast_link", "mast_yaw_link", {0, 0, 1}, -2.9671, 2.9671, 1.0, 2.0},
      {"mast_pitch_joint", urdf::Joint::REVOLUTE, "mast_yaw_link", "mast_pitch_link", {0, 1, 0}, -0.7854, 1.0472,
       1.0, 2.0},
      {"mast_roll_joint", urdf::Joint::REVOLUTE, "mast_pitch_link", "mast_roll_link", {1, 0, 0}, -0.5236, 0.5236,
       0.5, 1.0},
      {"camera_bar_joint", urdf::Joint::FIXED, "mast_roll_link", "camera_bar_link", {}, 0, 0, 0, 0},
  };
  for (const auto& e : expected) {
    const auto j = joint(e.name);
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, e.type) << e.name;
    EXPECT_EQ(j->parent_link_name, e.parent) << e.name;
    EXPECT_EQ(j->child_link_name, e.child) << e.name;
    if (e.type == urdf::Joint::FIXED) continue;
    expectVec(toVec(j->axis), e.axis, kEps, std::string(e.name) + " axis");
    // The joint frames are not rotated: the axes are those of base_link at zero.
    const Mat3 r = fromPose(j->parent_to_joint_origin_transform).R;
    for (int c = 0; c < 3; ++c) expectVec(r.col(c), Mat3().col(c), kEps, std::string(e.name) + " frame");
    ASSERT_TRUE(j->limits) << e.name;
    EXPECT_DOUBLE_EQ(j->limits->lower, e.lower) << e.name;
    EXPECT_DOUBLE_EQ(j->limits->upper, e.upper) << e.name;
    EXPECT_DOUBLE_EQ(j->limits->velocity, e.velocity) << e.name;
    EXPECT_GT(j->limits->effort, 0.0) << e.name;
    EXPECT_DOUBLE_EQ(accelerationLimit(path_, e.name), e.acceleration) << e.name;
  }
}

TEST_P(RoverTest, MastJointsMoveTheCamerasAsDocumented) {
  const auto camX = [&](const JointPositions& q) { return linkPose(model(), "left_camera_link", q).R.col(0); };
  const auto camPos = [&](const std::string& c, const JointPositions& q) { return linkPose(model(), c, q).t; };

  // Zero: the cameras look forward (+x of base_footprint).
  expectVec(camX({}), {1, 0, 0}, kEps, "camera forward at zero");
  // Positive pitch looks down (REP 103: rotation about +y takes +x towards -z).
  const Vec3 down = camX({{"mast_pitch_joint", 0.5}});
  EXPECT_NEAR(down.z, -std::sin(0.5), kEps);
  EXPECT_NEAR(down.x, std::cos(0.5), kEps);
  // Positive yaw looks left (counter-clockwise seen from above).
  const Vec3 left = camX({{"mast_yaw_joint", 0.5}});
  EXPECT_NEAR(left.y, std::sin(0.5), kEps);
  // Yaw is applied before pitch: after a yaw of 90 deg, pitch still tilts the
  // line of sight down (pan-tilt head), not sideways.
  const Vec3 yp = camX({{"mast_yaw_joint", kPi / 2}, {"mast_pitch_joint", 0.5}});
  expectVec(yp, {0, std::cos(0.5), -std::sin(0.5)}, kEps, "yaw then pitch");
  // Roll turns about the line of sight: the line of sight is unchanged, and
  // positive roll lowers the right camera.
  const JointPositions roll = {{"mast_pitch_joint", 0.3}, {"mast_roll_joint", 0.4}};
  expectVec(camX(roll), camX({{"mast_pitch_joint", 0.3}}), kEps, "roll keeps the line of sight");
  EXPECT_GT(camPos("left_camera_link", {{"mast_roll_joint", 0.4}}).z,
            camPos("right_camera_link", {{"mast_roll_joint", 0.4}}).z);
  // The lift raises the head by exactly its position.
  const double z0 = camPos("left_camera_link", {}).z;
  EXPECT_NEAR(camPos("left_camera_link", {{"mast_lift_joint", 0.4}}).z - z0, 0.4, kEps);
  // Documented camera heights above the ground: 0.625 m retracted, 1.025 m raised.
  EXPECT_NEAR(z0, 0.625, kEps);
}

TEST_P(RoverTest, OpticalFramesFollowRep103) {
  for (const std::string side : {"left", "right"}) {
    const auto j = joint(side + "_camera_optical_joint");
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, urdf::Joint::FIXED);
    EXPECT_EQ(j->parent_link_name, side + "_camera_link");
    EXPECT_EQ(j->child_link_name, side + "_camera_optical_frame");
    // The optical frame in the camera link, at several mast positions (the
    // relation is fixed, the chain computed through the whole tree).
    for (const JointPositions& q : {JointPositions{},
                                    JointPositions{{"mast_lift_joint", 0.3}, {"mast_yaw_joint", 1.0},
                                                   {"mast_pitch_joint", -0.5}, {"mast_roll_joint", 0.2}}}) {
      const Transform t = relativePose(model(), side + "_camera_link", side + "_camera_optical_frame", q);
      expectVec(t.t, {0, 0, 0}, kEps, side + ": optical centre at the camera link origin");
      expectVec(t.R.col(2), {1, 0, 0}, kEps, side + ": optical z along the camera's +x (forward)");
      expectVec(t.R.col(0), {0, -1, 0}, kEps, side + ": optical x along the camera's -y (right)");
      expectVec(t.R.col(1), {0, 0, -1}, kEps, side + ": optical y along the camera's -z (down)");
    }
    // And in base_footprint at zero: z forward, x right, y down.
    const Mat3 r = linkPose(model(), side + "_camera_optical_frame").R;
    expectVec(r.col(2), {1, 0, 0}, kEps, side + " optical z in base_footprint");
    expectVec(r.col(0), {0, -1, 0}, kEps, side + " optical x in base_footprint");
    expectVec(r.col(1), {0, 0, -1}, kEps, side + " optical y in base_footprint");
  }
}

TEST_P(RoverTest, StereoBaselineIsTwelveCentimetres) {
  for (const JointPositions& q :
       {JointPositions{}, JointPositions{{"mast_lift_joint", 0.4}, {"mast_yaw_joint", -2.0},
                                         {"mast_pitch_joint", 0.8}, {"mast_roll_joint", -0.5}}}) {
    // The right camera seen from the left one: +baseline along optical x
    // (to the right), axes parallel (rectified pair; right P[3] = -fx * B).
    const Transform lr = relativePose(model(), "left_camera_optical_frame", "right_camera_optical_frame", q);
    expectVec(lr.t, {kBaseline, 0, 0}, kEps, "right camera at +baseline along the left optical x");
    for (int c = 0; c < 3; ++c) expectVec(lr.R.col(c), Mat3().col(c), kEps, "parallel optical axes");
  }
  // On the bar: left camera at +baseline/2 in y, right at -baseline/2.
  EXPECT_NEAR(joint("left_camera_joint")->parent_to_joint_origin_transform.position.y, kBaseline / 2, kEps);
  EXPECT_NEAR(joint("right_camera_joint")->parent_to_joint_origin_transform.position.y, -kBaseline / 2, kEps);
}

TEST_P(RoverTest, SonarRingFacesOutwardEvery45Degrees) {
  const Vec3 centre = bodyCentre(model());
  int sonars = 0;
  for (const auto& [name, link] : model().links_)
    if (name.rfind("sonar_", 0) == 0) ++sonars;
  EXPECT_EQ(sonars, kSonarCount);
  double height = -1;
  for (int i = 0; i < kSonarCount; ++i) {
    const std::string s = "sonar_" + std::to_string(i);
    const auto j = joint(s + "_joint");
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, urdf::Joint::FIXED) << s;
    EXPECT_EQ(j->parent_link_name, "base_link") << s;
    double roll, pitch, yaw;
    j->parent_to_joint_origin_transform.rotation.getRPY(roll, pitch, yaw);
    const double expected_yaw = std::remainder(i * kPi / 4, 2 * kPi);
    EXPECT_NEAR(roll, 0.0, kEps) << s;
    EXPECT_NEAR(pitch, 0.0, kEps) << s;
    EXPECT_NEAR(std::remainder(yaw - expected_yaw, 2 * kPi), 0.0, 1e-12) << s;
    // On the body's surface, in the direction it faces, all at one height.
    const Vec3 p = toVec(j->parent_to_joint_origin_transform.position) - centre;
    EXPECT_NEAR(std::atan2(p.y, p.x), std::atan2(std::sin(expected_yaw), std::cos(expected_yaw)), 1e-9) << s;
    EXPECT_NEAR(std::max(std::fabs(p.x) / (kBodySize.x / 2), std::fabs(p.y) / (kBodySize.y / 2)), 1.0, kEps)
        << s << " is not on the body's side";
    if (height < 0) height = p.z;
    EXPECT_NEAR(p.z, height, kEps) << s;
    EXPECT_GT(p.z, 0.0) << s << ": above the bumpers";
    EXPECT_LT(p.z, kBodySize.z / 2) << s << ": below the body top";
  }
}

TEST_P(RoverTest, BumpersSurroundTheRoverOnEachSide) {
  const std::vector<std::pair<std::string, Vec3>> sides = {
      {"bumper_front", {1, 0, 0}}, {"bumper_rear", {-1, 0, 0}}, {"bumper_left", {0, 1, 0}}, {"bumper_right", {0, -1, 0}}};
  // Links above the body (the mast and head) are out of a bumper's reach.
  std::set<std::string> mast;
  std::vector<urdf::LinkConstSharedPtr> todo = {model().getLink("mast_base_link")};
  while (!todo.empty()) {
    const auto l = todo.back();
    todo.pop_back();
    mast.insert(l->name);
    for (const auto& c : l->child_links) todo.push_back(c);
  }
  for (const auto& [bumper, d] : sides) {
    const auto link = model().getLink(bumper);
    ASSERT_TRUE(link) << bumper;
    const auto j = joint(bumper + "_joint");
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, urdf::Joint::FIXED);
    EXPECT_EQ(j->parent_link_name, "base_link");
    ASSERT_EQ(link->collision_array.size(), 1u) << bumper;
    const auto& geometry = *link->collision->geometry;
    ASSERT_EQ(geometry.type, urdf::Geometry::BOX) << bumper;
    const Vec3 size = toVec(static_cast<const urdf::Box&>(geometry).dim);
    EXPECT_LE(std::fabs(dot(size, d)), 0.02) << bumper << " is a thin plate across its side";
    // The bumper's outer face is the outermost point, in its direction, of
    // every collision geometry below the mast (joints at zero: wheels
    // straight); the front and rear bumpers cover the corners, as far out as
    // the side bumpers.
    const Transform pose = linkPose(model(), bumper) * fromPose(link->collision->origin);
    const double reach = support(geometry, pose, d);
    for (const auto& [name, other] : model().links_) {
      if (name == bumper || mast.count(name)) continue;
      const bool other_bumper = name.rfind("bumper_", 0) == 0;
      for (const auto& c : other->collision_array) {
        const double r = support(*c->geometry, linkPose(model(), name) * fromPose(c->origin), d);
        if (other_bumper) {
          EXPECT_LE(r, reach + kEps) << name << " sticks out beyond " << bumper;
        } else {
          EXPECT_LT(r, reach - 0.001) << name << " sticks out beyond " << bumper;
        }
      }
    }
  }
}

TEST_P(RoverTest, ActuatedJointsHaveVelocityEffortAndAccelerationLimits) {
  for (const auto& [name, j] : model().joints_) {
    if (j->type == urdf::Joint::FIXED) continue;
    const bool passive = name.rfind("front_", 0) == 0 && endsWith(name, "_wheel_joint");
    if (passive) {
      EXPECT_FALSE(j->limits) << name << ": a free-rolling wheel has no <limit>";
      EXPECT_LT(accelerationLimit(path_, name), 0) << name;
      continue;
    }
    ASSERT_TRUE(j->limits) << name;
    EXPECT_GT(j->limits->velocity, 0.0) << name;
    EXPECT_GT(j->limits->effort, 0.0) << name;
    EXPECT_GT(accelerationLimit(path_, name), 0.0) << name << ": no <sstar_limits acceleration>";
    if (j->type != urdf::Joint::CONTINUOUS) {
      EXPECT_LT(j->limits->lower, j->limits->upper) << name;
    }
  }
}

TEST_P(RoverTest, SensorElementsParseWithUrdfdom) {
  const auto sensors = readSensors(path_);
  std::set<std::string> names;
  for (const auto& s : sensors) {
    names.insert(s.name);
    EXPECT_TRUE(s.parsed) << s.name << ": urdf::parseSensor failed";
    EXPECT_EQ(s.sensor.name, s.name);
    EXPECT_EQ(s.kinds, 1) << s.name << ": a sensor has exactly one of <camera>, <ray>";
    EXPECT_TRUE(model().getLink(s.sensor.parent_link_name)) << s.name << ": no parent link " << s.sensor.parent_link_name;
    // The sensor frame is its parent link: identity origin.
    const Transform o = fromPose(s.sensor.origin);
    expectVec(o.t, {0, 0, 0}, kEps, s.name + " origin");
    for (int c = 0; c < 3; ++c) expectVec(o.R.col(c), Mat3().col(c), kEps, s.name + " origin rotation");
    EXPECT_DOUBLE_EQ(s.update_rate, 10.0) << s.name;
  }
  std::set<std::string> expected = {"left_camera", "right_camera"};
  for (int i = 0; i < kSonarCount; ++i) expected.insert("sonar_" + std::to_string(i));
  EXPECT_EQ(names, expected);
  EXPECT_EQ(sensors.size(), expected.size()) << "sensor names are unique";

  for (const auto& s : sensors) {
    if (s.name.find("camera") != std::string::npos) {
      ASSERT_TRUE(s.camera) << s.name << ": parseSensor gave no camera";
      EXPECT_EQ(s.sensor.parent_link_name, s.name + "_optical_frame");
      EXPECT_EQ(s.camera->width, 640u);
      EXPECT_EQ(s.camera->height, 480u);
      EXPECT_EQ(s.camera->format, "R8G8B8");
      EXPECT_DOUBLE_EQ(s.camera->hfov, 1.0472);
      EXPECT_DOUBLE_EQ(s.camera->near, 0.05);
      EXPECT_DOUBLE_EQ(s.camera->far, 50.0);
      EXPECT_FALSE(s.ray);
    } else {
      ASSERT_TRUE(s.ray) << s.name;
      EXPECT_EQ(s.sensor.parent_link_name, s.name) << "a sonar sensor's frame is its sonar link";
      EXPECT_EQ(s.ray->horizontal_samples, 5u);
      EXPECT_EQ(s.ray->vertical_samples, 5u);
      EXPECT_DOUBLE_EQ(s.ray->horizontal_min_angle, -kSonarHalfAngle);
      EXPECT_DOUBLE_EQ(s.ray->horizontal_max_angle, kSonarHalfAngle);
      EXPECT_DOUBLE_EQ(s.ray->vertical_min_angle, -kSonarHalfAngle);
      EXPECT_DOUBLE_EQ(s.ray->vertical_max_angle, kSonarHalfAngle);
      EXPECT_DOUBLE_EQ(s.range_min, kSonarMinRange);
      EXPECT_DOUBLE_EQ(s.range_max, kSonarMaxRange);
      EXPECT_DOUBLE_EQ(s.range_resolution, kSonarResolution);
    }
  }
}

TEST_P(RoverTest, BumpersAreLinksNotSensorElements) {
  // urdfdom has no contact sensor: parseSensor logs "No know sensor types" and
  // returns an empty sensor, so bumpers are links named bumper_* instead.
  std::set<std::string> bumpers;
  for (const auto& [name, link] : model().links_)
    if (name.rfind("bumper_", 0) == 0) bumpers.insert(name);
  EXPECT_EQ(bumpers, std::set<std::string>(kBumpers.begin(), kBumpers.end()));
  for (const auto& s : readSensors(path_)) EXPECT_EQ(s.sensor.parent_link_name.rfind("bumper_", 0), std::string::npos);
}

TEST_P(RoverTest, StandsStablyAtEveryMastPosition) {
  std::vector<Vec3> support_polygon;  // ground contacts, counter-clockwise
  if (driveType(model()) == Drive::Differential) {
    // Counter-clockwise seen from above: right wheel, left wheel, caster.
    for (const char* l : {"right_wheel_link", "left_wheel_link", "caster_link"}) {
      const Vec3 p = linkPose(model(), l).t;
      support_polygon.push_back({p.x, p.y, 0});
    }
  } else {
    for (const char* l : {"rear_right_wheel_link", "front_right_wheel_link", "front_left_wheel_link",
                          "rear_left_wheel_link"}) {
      const Vec3 p = linkPose(model(), l).t;
      support_polygon.push_back({p.x, p.y, 0});
    }
  }
  for (const JointPositions& q :
       {JointPositions{}, JointPositions{{"mast_lift_joint", 0.4}},
        JointPositions{{"mast_lift_joint", 0.4}, {"mast_yaw_joint", 2.9671}, {"mast_pitch_joint", 1.0472}},
        JointPositions{{"mast_lift_joint", 0.4}, {"mast_yaw_joint", 0.0}, {"mast_pitch_joint", 1.0472}},
        JointPositions{{"mast_lift_joint", 0.4}, {"mast_yaw_joint", kPi / 2}, {"mast_roll_joint", 0.5236}}}) {
    const Vec3 com = centreOfMass(model(), q).second;
    EXPECT_GT(insideMargin(support_polygon, com), 0.02) << "centre of mass near the edge of the support polygon";
  }
}

TEST_P(RoverTest, CheckUrdfAccepts) {
  std::string where;
  ASSERT_EQ(run("command -v check_urdf", where), 0)
      << "check_urdf is not installed: install liburdfdom-tools (make deps)";
  std::string output;
  EXPECT_EQ(run("check_urdf '" + path_ + "'", output), 0) << output;
  EXPECT_NE(output.find("Successfully Parsed XML"), std::string::npos) << output;
  EXPECT_NE(output.find("root Link: base_footprint"), std::string::npos) << output;
  EXPECT_EQ(output.find("Error"), std::string::npos) << output;
}

INSTANTIATE_TEST_SUITE_P(Rovers, RoverTest, ::testing::Values("sstar_rover", "sstar_rover_ackermann"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// ---------------------------------------------------------------------------
// The two drive types.

TEST(DifferentialDrive, WheelsAndCaster) {
  const auto model = urdf::parseURDFFile(urdfPath("sstar_rover"));
  ASSERT_TRUE(model);
  EXPECT_EQ(driveType(*model), Drive::Differential);
  for (const auto& [side, sign] : {std::pair<std::string, double>{"left", 1.0}, {"right", -1.0}}) {
    const auto j = model->getJoint(side + "_wheel_joint");
    ASSERT_TRUE(j) << side;
    EXPECT_EQ(j->type, urdf::Joint::CONTINUOUS);
    EXPECT_EQ(j->parent_link_name, "base_link");
    EXPECT_EQ(j->child_link_name, side + "_wheel_link");
    expectVec(toVec(j->axis), {0, 1, 0}, kEps, side + " wheel axis");
    // base_link is the midpoint of the axle.
    expectVec(toVec(j->parent_to_joint_origin_transform.position), {0, sign * kTrack / 2, 0}, kEps,
              side + " wheel position");
    ASSERT_TRUE(j->limits);
    EXPECT_DOUBLE_EQ(j->limits->velocity, kWheelVelocity);
    EXPECT_DOUBLE_EQ(j->limits->effort, 10.0);
    EXPECT_DOUBLE_EQ(accelerationLimit(urdfPath("sstar_rover"), side + "_wheel_joint"), 10.0);
    EXPECT_DOUBLE_EQ(wheelRadius(*model, side + "_wheel_link"), kWheelRadius);
    const auto cyl = std::static_pointer_cast<urdf::Cylinder>(model->getLink(side + "_wheel_link")->collision->geometry);
    EXPECT_DOUBLE_EQ(cyl->length, kWheelWidth);
    // Positive wheel velocity rolls forward: the contact point (bottom of the
    // wheel) moves backwards relative to the axle.
    const Transform turned = jointTransform(*j, 0.01);
    const Vec3 contact = turned.R * Vec3{0, 0, -kWheelRadius};
    EXPECT_LT(contact.x, 0.0) << side;
  }
  // Separation, as a simulator derives it: the y distance of the wheel joints.
  const double separation = model->getJoint("left_wheel_joint")->parent_to_joint_origin_transform.position.y -
                            model->getJoint("right_wheel_joint")->parent_to_joint_origin_transform.position.y;
  EXPECT_NEAR(separation, kTrack, kEps);
  // Top speed 0.5 m/s, turn rate in place 2 * 0.5 / 0.36 rad/s.
  EXPECT_NEAR(kWheelVelocity * kWheelRadius, 0.5, kEps);

  const auto caster = model->getJoint("caster_joint");
  ASSERT_TRUE(caster);
  EXPECT_EQ(caster->type, urdf::Joint::FIXED);
  const auto ball = model->getLink("caster_link");
  ASSERT_TRUE(ball && ball->collision);
  EXPECT_EQ(ball->collision->geometry->type, urdf::Geometry::SPHERE);
  EXPECT_LT(caster->parent_to_joint_origin_transform.position.x, 0.0) << "the caster is behind the axle";
  for (const auto& [name, j] : model->joints_) EXPECT_FALSE(endsWith(name, "_steer_joint")) << name;
}

TEST(AckermannDrive, SteeredFrontAndDrivenRearWheels) {
  const std::string path = urdfPath("sstar_rover_ackermann");
  const auto model = urdf::parseURDFFile(path);
  ASSERT_TRUE(model);
  EXPECT_EQ(driveType(*model), Drive::Ackermann);
  EXPECT_FALSE(model->getLink("caster_link"));
  EXPECT_FALSE(model->getJoint("left_wheel_joint"));
  int steer_joints = 0;
  for (const auto& [name, j] : model->joints_) steer_joints += endsWith(name, "_steer_joint");
  EXPECT_EQ(steer_joints, 2);

  for (const auto& [side, sign] : {std::pair<std::string, double>{"left", 1.0}, {"right", -1.0}}) {
    // Driven rear wheels on the axle through base_link.
    const auto rear = model->getJoint("rear_" + side + "_wheel_joint");
    ASSERT_TRUE(rear) << side;
    EXPECT_EQ(rear->type, urdf::Joint::CONTINUOUS);
    EXPECT_EQ(rear->parent_link_name, "base_link");
    expectVec(toVec(rear->axis), {0, 1, 0}, kEps, "rear wheel axis");
    expectVec(toVec(rear->parent_to_joint_origin_transform.position), {0, sign * kTrack / 2, 0}, kEps,
              "rear wheel position");
    ASSERT_TRUE(rear->limits);
    EXPECT_DOUBLE_EQ(rear->limits->velocity, kWheelVelocity);
    EXPECT_DOUBLE_EQ(wheelRadius(*model, "rear_" + side + "_wheel_link"), kWheelRadius);

    // Steering joint about z at the front axle, then the free front wheel.
    const auto steer = model->getJoint("front_" + side + "_steer_joint");
    ASSERT_TRUE(steer) << side;
    EXPECT_EQ(steer->type, urdf::Joint::REVOLUTE);
    EXPECT_EQ(steer->parent_link_name, "base_link");
    EXPECT_EQ(steer->child_link_name, "front_" + side + "_steer_link");
    expectVec(toVec(steer->axis), {0, 0, 1}, kEps, "steering axis");
    expectVec(toVec(steer->parent_to_joint_origin_transform.position), {kWheelbase, sign * kTrack / 2, 0}, kEps,
              "steering joint position");
    ASSERT_TRUE(steer->limits);
    EXPECT_DOUBLE_EQ(steer->limits->lower, -kSteerLimit);
    EXPECT_DOUBLE_EQ(steer->limits->upper, kSteerLimit);
    EXPECT_DOUBLE_EQ(steer->limits->velocity, 1.0);
    EXPECT_DOUBLE_EQ(accelerationLimit(path, "front_" + side + "_steer_joint"), 4.0);

    const auto front = model->getJoint("front_" + side + "_wheel_joint");
    ASSERT_TRUE(front) << side;
    EXPECT_EQ(front->type, urdf::Joint::CONTINUOUS);
    EXPECT_EQ(front->parent_link_name, "front_" + side + "_steer_link");
    expectVec(toVec(front->axis), {0, 1, 0}, kEps, "front wheel axis");
    expectVec(toVec(front->parent_to_joint_origin_transform.position), {0, 0, 0}, kEps, "front wheel on its steering axis");
    EXPECT_DOUBLE_EQ(wheelRadius(*model, "front_" + side + "_wheel_link"), kWheelRadius);

    // Positive steering turns the wheel's rolling direction to the left.
    const Mat3 r = linkPose(*model, "front_" + side + "_wheel_link", {{"front_" + side + "_steer_joint", 0.3}}).R;
    EXPECT_NEAR(r.col(0).y, std::sin(0.3), kEps);
  }
  // Wheelbase and track as a simulator derives them from the joints.
  const double wheelbase = model->getJoint("front_left_steer_joint")->parent_to_joint_origin_transform.position.x -
                           model->getJoint("rear_left_wheel_joint")->parent_to_joint_origin_transform.position.x;
  EXPECT_NEAR(wheelbase, kWheelbase, kEps);
  // Minimum turning radius of the rear axle midpoint, with the inner wheel at
  // its limit: L / tan(limit) + track / 2.
  const double r_min = kWheelbase / std::tan(kSteerLimit) + kTrack / 2;
  EXPECT_NEAR(r_min, 0.5957, 1e-3);
}

TEST(RoverVariants, ShareBodyMastAndSensors) {
  const auto diff = urdf::parseURDFFile(urdfPath("sstar_rover"));
  const auto ack = urdf::parseURDFFile(urdfPath("sstar_rover_ackermann"));
  ASSERT_TRUE(diff && ack);
  const Vec3 cd = bodyCentre(*diff), ca = bodyCentre(*ack);
  EXPECT_NEAR(cd.x, -0.05, kEps);  // differential: body centre 5 cm behind the axle
  EXPECT_NEAR(ca.x, kWheelbase / 2, kEps);  // Ackermann: between the axles
  // Everything on the body is at the same place relative to the body centre.
  std::vector<std::string> mounted = kBumpers;
  mounted.push_back("mast_base_link");
  for (int i = 0; i < kSonarCount; ++i) mounted.push_back("sonar_" + std::to_string(i));
  for (const auto& l : mounted)
    expectVec(linkPose(*diff, l).t - cd, linkPose(*ack, l).t - ca, kEps, l + " relative to the body centre");
  for (const auto& j : kMastJoints) {
    const auto a = diff->getJoint(j), b = ack->getJoint(j);
    ASSERT_TRUE(a && b && a->limits && b->limits) << j;
    EXPECT_EQ(a->limits->lower, b->limits->lower) << j;
    EXPECT_EQ(a->limits->upper, b->limits->upper) << j;
    EXPECT_EQ(a->limits->velocity, b->limits->velocity) << j;
  }
  const auto sd = readSensors(urdfPath("sstar_rover")), sa = readSensors(urdfPath("sstar_rover_ackermann"));
  ASSERT_EQ(sd.size(), sa.size());
  for (size_t i = 0; i < sd.size(); ++i) {
    EXPECT_EQ(sd[i].name, sa[i].name);
    EXPECT_EQ(sd[i].sensor.parent_link_name, sa[i].sensor.parent_link_name);
    EXPECT_EQ(sd[i].update_rate, sa[i].update_rate);
    EXPECT_EQ(static_cast<bool>(sd[i].camera), static_cast<bool>(sa[i].camera));
    EXPECT_EQ(static_cast<bool>(sd[i].ray), static_cast<bool>(sa[i].ray));
  }
}

TEST(UrdfdomBehaviour, UnknownElementsAreIgnored) {
  // The S* extensions (<sensor> at the top level, <sstar_limits> in joints,
  // <range> in <ray>) must not disturb urdfdom's model parser.
  const std::string xml = R"(<robot name="r">
      <link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/><sstar_limits acceleration="2"/></joint>
      <sensor name="s" parent_link_name="b" update_rate="5"><ray><range min="0.1" max="1"/></ray></sensor>
    </robot>)";
  const auto model = urdf::parseURDF(xml);
  ASSERT_TRUE(model);
  ASSERT_TRUE(model->getJoint("j") && model->getJoint("j")->limits);
  EXPECT_DOUBLE_EQ(model->getJoint("j")->limits->upper, 1.0);
}

}  // namespace
