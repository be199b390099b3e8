// The rover description as the simulator reads it from the URDF: the values
// must be the URDF's (not constants in code), and a bad description must be
// a clear error, never a crash.
#include "sstar_sim/rover_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sstar::sim {
namespace {

const std::string kDiff = SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover.urdf";
const std::string kAckermann = SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover_ackermann.urdf";

RoverModel load(const std::string& path) {
  RoverModel m;
  std::vector<std::string> errors;
  EXPECT_TRUE(loadRoverModel(path, m, errors));
  for (const auto& e : errors) ADD_FAILURE() << e;
  return m;
}

std::vector<std::string> errorsOf(const std::string& xml) {
  RoverModel m;
  std::vector<std::string> errors;
  EXPECT_FALSE(loadRoverModelFromString(xml, "test.urdf", m, errors));
  EXPECT_FALSE(errors.empty());
  return errors;
}

bool mentions(const std::vector<std::string>& errors, const std::string& what) {
  for (const auto& e : errors)
    if (e.find(what) != std::string::npos) return true;
  return false;
}

TEST(RoverModel, DifferentialDriveFromTheUrdf) {
  const RoverModel m = load(kDiff);
  EXPECT_EQ(m.name, "sstar_rover");
  EXPECT_EQ(m.links[0], "base_footprint");
  EXPECT_EQ(m.drive, DriveKind::kDifferential);
  EXPECT_DOUBLE_EQ(m.wheel_radius, 0.08);
  EXPECT_NEAR(m.wheel_separation, 0.36, 1e-12);
  EXPECT_DOUBLE_EQ(m.wheel_max_speed, 6.25);
  EXPECT_DOUBLE_EQ(m.wheel_max_acceleration, 10);
  EXPECT_EQ(m.joints[m.left_wheel].name, "left_wheel_joint");
  EXPECT_EQ(m.joints[m.right_wheel].name, "right_wheel_joint");
  EXPECT_LT(m.left_steer, 0);
}

TEST(RoverModel, AckermannDriveFromTheUrdf) {
  const RoverModel m = load(kAckermann);
  EXPECT_EQ(m.drive, DriveKind::kAckermann);
  EXPECT_EQ(m.joints[m.left_wheel].name, "rear_left_wheel_joint");
  EXPECT_NEAR(m.wheelbase, 0.24, 1e-12);
  EXPECT_NEAR(m.max_steer, 0.5236, 1e-12);
  EXPECT_DOUBLE_EQ(m.steer_speed, 1);
  EXPECT_EQ(m.front_wheels.size(), 2u);
  EXPECT_GE(m.mast_lift, 0);
}

TEST(RoverModel, MastJointsWithLimits) {
  const RoverModel m = load(kDiff);
  ASSERT_GE(m.mast_lift, 0);
  const JointModel& lift = m.joints[m.mast_lift];
  EXPECT_EQ(lift.type, JointModel::Type::kPrismatic);
  EXPECT_DOUBLE_EQ(lift.lower, 0);
  EXPECT_DOUBLE_EQ(lift.upper, 0.4);
  EXPECT_DOUBLE_EQ(lift.velocity, 0.1);
  EXPECT_DOUBLE_EQ(lift.acceleration, 0.2);
  EXPECT_NEAR(m.joints[m.mast_yaw].upper, 2.9671, 1e-12);
  EXPECT_NEAR(m.joints[m.mast_pitch].lower, -0.7854, 1e-12);
  EXPECT_NEAR(m.joints[m.mast_roll].upper, 0.5236, 1e-12);
  EXPECT_TRUE(m.joints[m.mast_pitch].axis.isApprox(Eigen::Vector3d::UnitY()));
}

TEST(RoverModel, SensorsFromTheUrdf) {
  const RoverModel m = load(kDiff);
  ASSERT_EQ(m.cameras.size(), 2u);
  ASSERT_GE(m.left_camera, 0);
  ASSERT_GE(m.right_camera, 0);
  const CameraModel& left = m.cameras[m.left_camera];
  EXPECT_EQ(m.links[left.link], "left_camera_optical_frame");
  EXPECT_EQ(left.width, 640);
  EXPECT_EQ(left.height, 480);
  EXPECT_NEAR(left.hfov, 1.0472, 1e-12);
  EXPECT_DOUBLE_EQ(left.rate, 10);
  EXPECT_NEAR(m.stereoBaseline(), 0.12, 1e-9);
  ASSERT_EQ(m.sonars.size(), 8u);
  for (const SonarModel& s : m.sonars) {
    EXPECT_EQ(s.h_samples, 5) << s.name;
    EXPECT_EQ(s.v_samples, 5) << s.name;
    EXPECT_DOUBLE_EQ(s.range_min, 0.1);
    EXPECT_DOUBLE_EQ(s.range_max, 4);
    EXPECT_DOUBLE_EQ(s.resolution, 0.01);
    EXPECT_DOUBLE_EQ(s.rate, 10);
    EXPECT_NEAR(s.fieldOfView(), 2 * 0.2618, 1e-12);
  }
  ASSERT_EQ(m.bumpers.size(), 4u);
  EXPECT_EQ(m.links[m.bumpers[0]], "bumper_front");
}

TEST(RoverModel, ForwardKinematicsFollowsTheJoints) {
  const RoverModel m = load(kDiff);
  std::vector<double> q(m.joints.size(), 0.0);
  std::vector<Eigen::Isometry3d> poses;
  m.linkPoses(q, poses);
  const int base = m.base_link, cam = m.linkIndex("left_camera_link");
  EXPECT_NEAR(poses[base].translation().z(), 0.08, 1e-12);
  const Eigen::Vector3d cam0 = poses[cam].translation();
  q[m.mast_lift] = 0.3;  // raise the mast 0.3 m: the camera goes up 0.3 m
  m.linkPoses(q, poses);
  EXPECT_NEAR(poses[cam].translation().z() - cam0.z(), 0.3, 1e-12);
  q[m.mast_yaw] = M_PI / 2;  // pan left 90 degrees: the camera looks along +y
  m.linkPoses(q, poses);
  const Eigen::Vector3d forward = poses[cam].linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward.y(), 1, 1e-9);
  q[m.mast_yaw] = 0;
  q[m.mast_pitch] = 0.5;  // positive pitch looks down (REP 103)
  m.linkPoses(q, poses);
  EXPECT_LT((poses[cam].linear() * Eigen::Vector3d::UnitX()).z(), -0.4);
  // The optical frame looks along the camera link's x.
  const int optical = m.linkIndex("left_camera_optical_frame");
  EXPECT_TRUE((poses[optical].linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(poses[cam].linear() * Eigen::Vector3d::UnitX(), 1e-9));
}

TEST(RoverModel, RigidPartsForCollision) {
  const RoverModel m = load(kDiff);
  EXPECT_TRUE(m.rigidWithBase(m.base_link));
  EXPECT_TRUE(m.rigidWithBase(m.linkIndex("bumper_left")));
  EXPECT_TRUE(m.rigidWithBase(m.linkIndex("left_wheel_link")));
  EXPECT_TRUE(m.rigidWithBase(m.linkIndex("mast_base_link")));
  EXPECT_FALSE(m.rigidWithBase(m.linkIndex("mast_link")));
  EXPECT_FALSE(m.rigidWithBase(m.linkIndex("left_camera_link")));
  EXPECT_FALSE(m.rigidWithBase(0));  // base_footprint is above base_link
}

TEST(RoverModel, VisualsCarryTheirMaterialColour) {
  const RoverModel m = load(kDiff);
  bool yellow_bumper = false;
  for (const LinkShape& v : m.visuals)
    if (m.links[v.link] == "bumper_front") yellow_bumper = v.colour.r > 0.9 && v.colour.b < 0.2;
  EXPECT_TRUE(yellow_bumper);
}

constexpr const char* kMinimal = R"(<robot name="r">
  <link name="base_footprint"/>
  <joint name="f" type="fixed"><parent link="base_footprint"/><child link="base_link"/></joint>
  <link name="base_link"/>
  %WHEELS%
  %EXTRA%
</robot>)";

std::string minimal(const std::string& wheels, const std::string& extra = "") {
  std::string s = kMinimal;
  s.replace(s.find("%WHEELS%"), 8, wheels);
  s.replace(s.find("%EXTRA%"), 7, extra);
  return s;
}

std::string wheel(const std::string& side, double y, const std::string& limit = R"(<limit effort="1" velocity="5"/><sstar_limits acceleration="3"/>)") {
  return "<joint name=\"" + side + "_wheel_joint\" type=\"continuous\"><parent link=\"base_link\"/><child link=\"" +
         side + "_w\"/><origin xyz=\"0 " + std::to_string(y) + " 0\"/><axis xyz=\"0 1 0\"/>" + limit +
         "</joint><link name=\"" + side +
         "_w\"><collision><geometry><cylinder radius=\"0.1\" length=\"0.02\"/></geometry></collision></link>";
}

TEST(RoverModel, MinimalDescriptionLoads) {
  RoverModel m;
  std::vector<std::string> errors;
  ASSERT_TRUE(loadRoverModelFromString(minimal(wheel("left", 0.2) + wheel("right", -0.2)), "t", m, errors))
      << (errors.empty() ? "" : errors[0]);
  EXPECT_NEAR(m.wheel_separation, 0.4, 1e-6);
  EXPECT_DOUBLE_EQ(m.wheel_max_acceleration, 3);
  EXPECT_LT(m.mast_lift, 0);  // no mast: allowed
}

TEST(RoverModel, ErrorsSayWhatIsWrong) {
  EXPECT_TRUE(mentions(errorsOf("<robot"), "test.urdf: urdfdom rejected it"));
  EXPECT_TRUE(mentions(errorsOf("not xml at all"), "urdfdom rejected it"));
  EXPECT_TRUE(mentions(errorsOf(minimal("")), "left_wheel_joint"));
  EXPECT_TRUE(mentions(errorsOf(minimal(wheel("left", 0.2, R"(<limit effort="1" velocity="5"/>)") +
                                        wheel("right", -0.2, R"(<limit effort="1" velocity="5"/>)"))),
                       "acceleration"));
  EXPECT_TRUE(mentions(errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                                        R"(<sensor name="s" parent_link_name="nowhere" update_rate="5"><ray/></sensor>)")),
                       "sensor 's': parent_link_name 'nowhere' is not a link"));
  EXPECT_TRUE(mentions(errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                                        R"(<sensor name="s" parent_link_name="base_link" update_rate="nan"><ray/></sensor>)")),
                       "update_rate"));
  EXPECT_TRUE(mentions(errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                                        R"(<sensor name="s" parent_link_name="base_link" update_rate="5"><ray/></sensor>)")),
                       "<range min max"));
  EXPECT_TRUE(mentions(
      errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                       R"(<sensor name="c" parent_link_name="base_link" update_rate="5"><camera><image width="100000" height="100000" format="R8G8B8" hfov="1" near="0.1" far="10"/></camera></sensor>)")),
      "image size"));
  EXPECT_TRUE(mentions(errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                                        R"(<joint name="mast_lift_joint" type="prismatic"><parent link="base_link"/><child link="m"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint><link name="m"/>)")),
                       "a mast needs all four joints"));
}

TEST(RoverModel, UrdfdomMessagesBecomeTheError) {
  EXPECT_TRUE(mentions(
      errorsOf(minimal(wheel("left", 0.2) + wheel("right", -0.2),
                       R"(<sensor name="c" parent_link_name="base_link" update_rate="5"><camera><image width="64" height="48" hfov="1" near="0.1" far="10"/></camera></sensor>)")),
      "sensor 'c': Camera sensor needs an image format attribute"));
}

TEST(RoverModel, MissingFileIsAnError) {
  RoverModel m;
  std::vector<std::string> errors;
  EXPECT_FALSE(loadRoverModel("/nonexistent/rover.urdf", m, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "/nonexistent/rover.urdf: cannot be read");
}

}  // namespace
}  // namespace sstar::sim
