// The camera model: the same intrinsics as the simulator's renderer, read
// from the rover's URDF; pixel directions (REP 103 bearings) against the
// renderer's projection; the checks of outside images and intrinsics.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/camera.h"

namespace sstar::vision {
namespace {

using test::messageOf;

TEST(CameraTest, IntrinsicsAreTheSimulatorsAndTheRoversURDF) {
  const sim::CameraIntrinsics s = sim::CameraIntrinsics::fromHfov(1.0472, 640, 480);
  const Intrinsics k = Intrinsics::fromHfov(1.0472, 640, 480);
  EXPECT_EQ(k.width, s.width);
  EXPECT_EQ(k.height, s.height);
  EXPECT_DOUBLE_EQ(k.fx, s.fx);
  EXPECT_DOUBLE_EQ(k.fy, s.fy);
  EXPECT_DOUBLE_EQ(k.cx, s.cx);
  EXPECT_DOUBLE_EQ(k.cy, s.cy);
  // docs/simulator.md: fx = fy = 554.26, cx = 319.5, cy = 239.5; the
  // stereo baseline 0.12 m (urdf/urdf/sstar_rover.urdf).
  const StereoRig rig = test::roverRig();
  EXPECT_NEAR(rig.camera.fx, 554.26, 0.01);
  EXPECT_EQ(rig.camera.width, 640);
  EXPECT_EQ(rig.camera.height, 480);
  EXPECT_NEAR(rig.baseline, 0.12, 1e-9);
  EXPECT_NEAR(rig.focalBaseline(), 66.51, 0.01);
  EXPECT_NEAR(rig.camera.hfov(), 1.0472, 1e-9);
  EXPECT_NEAR(rig.camera.angularWidth(0, 639), 1.0472, 1e-9);
}

TEST(CameraTest, BearingsArePositiveToTheLeftAndMatchTheProjection) {
  const sim::CameraIntrinsics s = sim::CameraIntrinsics::fromHfov(1.0472, 640, 480);
  const Intrinsics k = Intrinsics::fromHfov(1.0472, 640, 480);
  // Points of the optical frame (z forward, x right, y down).
  const std::vector<Eigen::Vector3d> points{
      {0, 0, 5}, {-1, 0, 4}, {2, -0.5, 6}, {-0.3, 0.8, 2}, {1.5, 1.0, 3}};
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d uv = s.project(p);
    EXPECT_NEAR(k.bearing(uv.x()), std::atan2(-p.x(), p.z()), 1e-12);
    EXPECT_NEAR(k.elevation(uv.x(), uv.y()), std::atan2(-p.y(), std::hypot(p.x(), p.z())), 1e-12);
    const cv::Vec3d ray = k.ray(uv.x(), uv.y()) * p.z();
    EXPECT_NEAR(ray[0], p.x(), 1e-9);
    EXPECT_NEAR(ray[1], p.y(), 1e-9);
  }
  // Left of the optical axis (x < 0, smaller u): positive, REP 103.
  EXPECT_GT(k.bearing(100), 0);
  EXPECT_LT(k.bearing(500), 0);
  EXPECT_GT(k.elevation(320, 100), 0);  // above the centre: up
  EXPECT_NEAR(k.bearing(k.cx), 0, 1e-15);
}

TEST(CameraTest, BadIntrinsicsAndImagesAreRefusedWithAReason) {
  EXPECT_NE(messageOf([] { Intrinsics::fromHfov(0, 640, 480); }).find("hfov"), std::string::npos);
  EXPECT_NE(messageOf([] { Intrinsics::fromHfov(M_PI, 640, 480); }).find("hfov"),
            std::string::npos);
  EXPECT_NE(messageOf([] { Intrinsics::fromHfov(1, 0, 480); }).find("width"), std::string::npos);
  EXPECT_NE(messageOf([] { Intrinsics::fromHfov(1, 640, 100000); }).find("height"),
            std::string::npos);
  Intrinsics k = Intrinsics::fromHfov(1.0472, 640, 480);
  EXPECT_EQ(messageOf([&] { k.validate(); }), "");
  Intrinsics bad = k;
  bad.fx = 0;
  EXPECT_NE(messageOf([&] { bad.validate(); }).find("focal lengths"), std::string::npos);
  bad = k;
  bad.fy = std::nan("");
  EXPECT_NE(messageOf([&] { bad.validate(); }).find("focal lengths"), std::string::npos);
  bad = k;
  bad.cx = 1e9;
  EXPECT_NE(messageOf([&] { bad.validate(); }).find("cx"), std::string::npos);
  EXPECT_NE(messageOf([&] { StereoRig{k, -0.1}.validate(); }).find("baseline"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              StereoRig{k, std::nan("")}.validate();
            }).find("baseline"),
            std::string::npos);

  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(480, 640, CV_8UC3), "left image"); }), "");
  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(480, 640, CV_8UC1), "left image"); }), "");
  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(), "left image"); }), "left image is empty");
  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(240, 320, CV_8UC3), "left image"); }),
            "left image is 320 x 240 but the camera's intrinsics are for 640 x 480");
  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(480, 640, CV_16UC3), "left image"); }),
            "left image must be CV_8UC3 or CV_8UC1, found CV_16UC3");
  EXPECT_EQ(messageOf([&] { k.checkImage(cv::Mat(480, 640, CV_8UC1), "snapshot", false, true); }),
            "snapshot must be CV_8UC3, found CV_8UC1");
}

}  // namespace
}  // namespace sstar::vision
