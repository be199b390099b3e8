// Panoramas from snapshots the rover's left camera takes at several mast
// yaws (the thesis's MAKE_PANORAMA: raise the mast, take a snapshot, turn
// the camera 45 degrees, ...): each target appears at the column of its
// true yaw, with the coverage and the column <-> yaw mapping documented.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/colour.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/panorama.h"

namespace sstar::vision {
namespace {

using test::messageOf;
using test::RoverScene;

class PanoramaTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }
};

/// Snapshots at the mast yaws, with the left camera's optical centre at
/// each (the camera is about 0.1 m off the mast's yaw axis).
struct Sweep {
  std::vector<Snapshot> snapshots;
  std::vector<Eigen::Vector3d> centres;
  double heading = 0;  // the rover's yaw: mast yaws are relative to it
};

Sweep sweep(RoverScene& scene, const std::vector<double>& yaws) {
  Sweep s;
  s.heading = scene.rover().drive().truth().yaw;
  for (const double yaw : yaws) {
    scene.moveMast(0.3, yaw);
    Snapshot snap;
    cv::Mat right;
    scene.stereo(snap.image, right);
    snap.yaw = scene.rover().jointPositions()[scene.rover().model().mast_yaw];
    s.snapshots.push_back(snap);
    s.centres.push_back(scene.leftCamera().translation());
  }
  return s;
}

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

/// The yaw (relative to the rover) at which the snapshot nearest to `seen`
/// sees `p`: that is the snapshot the nearest-blend panorama takes it from.
double trueYaw(const Sweep& s, double seen, const Eigen::Vector3d& p) {
  size_t best = 0;
  for (size_t i = 1; i < s.snapshots.size(); ++i) {
    if (std::fabs(wrap(s.snapshots[i].yaw - seen)) <
        std::fabs(wrap(s.snapshots[best].yaw - seen))) {
      best = i;
    }
  }
  const Eigen::Vector3d d = p - s.centres[best];
  return wrap(std::atan2(d.y(), d.x()) - s.heading);
}

/// The middle column and row of a box (the panorama is linear in yaw).
double midColumn(const cv::Rect& b) { return b.x + (b.width - 1) / 2.0; }
double midRow(const cv::Rect& b) { return b.y + (b.height - 1) / 2.0; }

TEST_F(PanoramaTest, TargetsAndLandmarksAppearAtTheColumnsOfTheirYaws) {
  const sim::World world = test::packageWorld("target_field");
  RoverScene scene(world, {-6, 0, 0});
  const Sweep s = sweep(scene, {-M_PI / 2, -M_PI / 4, 0, M_PI / 4, M_PI / 2});
  const Intrinsics& k = scene.rig().camera;
  for (const PanoramaBlend blend : {PanoramaBlend::kNearest, PanoramaBlend::kFeather}) {
    SCOPED_TRACE(blend == PanoramaBlend::kNearest ? "nearest" : "feather");
    PanoramaParams params;
    params.blend = blend;
    const Panorama pano = buildPanorama(s.snapshots, k, params);
    // The span: the extreme snapshots' yaws plus half the field of view.
    EXPECT_NEAR(pano.yaw_left, M_PI / 2 + k.hfov() / 2, 1e-3);
    EXPECT_NEAR(pano.yawRight(), -M_PI / 2 - k.hfov() / 2, 1.0 / pano.focal + 1e-3);
    EXPECT_EQ(pano.focal, k.fx);
    EXPECT_EQ(pano.image.rows, k.height);
    EXPECT_EQ(pano.image.type(), CV_8UC3);
    // 45-degree steps with a 60-degree field of view leave no gap on the
    // horizon.
    const int horizon = static_cast<int>(std::lround(pano.cy));
    EXPECT_EQ(cv::countNonZero(pano.coverage.row(horizon)), pano.image.cols);

    // Parallax: the camera is 0.1 m off the yaw axis, so where two
    // snapshots blend the same thing is up to 0.1 / R rad apart in them.
    const HsvImage hsv = HsvImage::fromRgb(pano.image);
    for (const char* name : {"red_target", "green_target", "blue_target"}) {
      const sim::Object& o = *world.find(name);
      const std::vector<Blob> blobs = findBlobs(hsv.mask(test::targetFor(o).colour), 20, 1);
      ASSERT_EQ(blobs.size(), 1u) << name;
      const double yaw = pano.yawOfColumn(midColumn(blobs[0].box));
      const Eigen::Vector3d p = test::centreOf(o);
      const double range = (p - s.centres[2]).norm();
      const double tolerance =
          1.5 / pano.focal + (blend == PanoramaBlend::kFeather ? 0.1 / range : 0);
      EXPECT_NEAR(yaw, trueYaw(s, yaw, p), tolerance) << name;
      const Eigen::Vector3d d = p - s.centres[2];
      EXPECT_NEAR(pano.elevationOfRow(midRow(blobs[0].box)),
                  std::atan2(d.z(), std::hypot(d.x(), d.y())), 2.0 / pano.focal)
          << name;
    }
    // The landmarks, found by their pattern in the panorama (the camera
    // model passed only sizes the image; the yaw comes from the column).
    const Intrinsics pixels{
        pano.image.cols, pano.image.rows, pano.focal, pano.focal, (pano.image.cols - 1) / 2.0,
        pano.cy};
    for (const char* name : {"A", "B"}) {
      const sim::Object& o = *world.find(name);
      const Detection d = detectLandmark(hsv, test::landmarkFor(o, world), pixels);
      ASSERT_TRUE(d.seen) << name;
      const double yaw = pano.yawOfColumn(midColumn(d.blob.box));
      const Eigen::Vector3d p(o.x, o.y, 0.75);
      const double range = (p - s.centres[2]).norm();
      const double tolerance =
          1.5 / pano.focal + (blend == PanoramaBlend::kFeather ? 0.1 / range : 0);
      EXPECT_NEAR(yaw, trueYaw(s, yaw, p), tolerance) << name;
    }
  }
}

TEST_F(PanoramaTest, AFullTurnWrapsAndGapsAreUncovered) {
  // Spheres all round, off the snapshots' axes and away from the seams
  // between them (where parallax breaks a sphere up), and one at pi, on the
  // panorama's edge.
  const std::vector<double> yaws{2.15, -2.9, M_PI, -1.0, 0.6};
  std::string objects;
  for (size_t i = 0; i < yaws.size(); ++i) {
    objects += "  - {type: sphere, name: s" + std::to_string(i) +
               ", x: " + std::to_string(6 * std::cos(yaws[i])) +
               ", y: " + std::to_string(6 * std::sin(yaws[i])) +
               ", z: 0.35, radius: 0.25, colour: red}\n";
  }
  const sim::World world = test::plainWorld(objects);
  RoverScene scene(world, {0, 0, 0});
  // Nine snapshots about 45 degrees apart all round (the mast turns to
  // +-157.5 degrees; its limit is 170); the seams are halfway between them.
  const Sweep s =
      sweep(scene, {0, 0.7854, 1.5708, 2.3562, 2.7489, -0.3927, -1.1781, -1.9635, -2.7489});
  const Intrinsics& k = scene.rig().camera;
  PanoramaParams params;
  params.yaw_left = M_PI;
  params.yaw_right = -M_PI;
  params.focal = k.fx / 2;  // half the camera's resolution
  const Panorama pano = buildPanorama(s.snapshots, k, params);
  EXPECT_EQ(pano.image.cols, static_cast<int>(std::ceil(2 * M_PI * k.fx / 2)));
  EXPECT_EQ(pano.image.rows, static_cast<int>(std::lround(k.height / 2.0)));
  // The column <-> yaw mapping, both ways, and wrapped.
  EXPECT_NEAR(pano.yawOfColumn(pano.columnOfYaw(1.0)), 1.0, 1e-9);
  EXPECT_NEAR(pano.columnOfYaw(-M_PI + 0.1), pano.columnOfYaw(M_PI + 0.1), 1e-6);
  EXPECT_NEAR(pano.yawOfColumn(-0.5), M_PI, 1e-12);
  const HsvImage hsv = HsvImage::fromRgb(pano.image);
  const std::vector<Blob> blobs = findBlobs(hsv.mask(ColourRange::around(0.9, 0.1, 0.1)), 10, 16);
  // The sphere at pi straddles the panorama's edges: two pieces.
  ASSERT_EQ(blobs.size(), yaws.size() + 1);
  int matched = 0;
  for (size_t i = 0; i < yaws.size(); ++i) {
    const Eigen::Vector3d p = test::centreOf(*world.find("s" + std::to_string(i)));
    for (const Blob& b : blobs) {
      if (b.box.x == 0 || b.box.x + b.box.width == pano.image.cols) continue;  // the split one
      const double yaw = pano.yawOfColumn(midColumn(b.box));
      if (std::fabs(wrap(yaw - trueYaw(s, yaw, p))) < 1.5 / pano.focal) ++matched;
    }
  }
  EXPECT_EQ(matched, static_cast<int>(yaws.size()) - 1);  // all but the split one

  // Snapshots 90 degrees apart leave gaps: 45 degrees is 15 degrees beyond
  // either's field of view.
  const Sweep sparse = sweep(scene, {0, M_PI / 2});
  const Panorama gappy = buildPanorama(sparse.snapshots, k);
  const int horizon = static_cast<int>(std::lround(gappy.cy));
  EXPECT_EQ(gappy.coverage.at<uchar>(horizon, static_cast<int>(gappy.columnOfYaw(M_PI / 4))), 0);
  EXPECT_EQ(gappy.image.at<cv::Vec3b>(horizon, static_cast<int>(gappy.columnOfYaw(M_PI / 4))),
            cv::Vec3b(0, 0, 0));
  EXPECT_EQ(gappy.coverage.at<uchar>(horizon, static_cast<int>(gappy.columnOfYaw(0.2))), 255);
  EXPECT_EQ(gappy.coverage.at<uchar>(horizon, static_cast<int>(gappy.columnOfYaw(M_PI / 2 + 0.2))),
            255);
}

TEST_F(PanoramaTest, BadSnapshotsAndParametersAreRefusedWithAReason) {
  const Intrinsics k = Intrinsics::fromHfov(1.0472, 64, 48);
  const Snapshot good{cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(50)), 0.0};
  EXPECT_EQ(messageOf([&] { buildPanorama({good}, k); }), "");
  EXPECT_NE(messageOf([&] { buildPanorama({}, k); }).find("at least one"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildPanorama({good, {cv::Mat(), 1.0}}, k);
            }).find("snapshot 1 image is empty"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildPanorama({good, {cv::Mat(40, 64, CV_8UC3), 1.0}}, k);
            }).find("64 x 40"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildPanorama({good, {cv::Mat(48, 64, CV_8UC1), 1.0}}, k);
            }).find("CV_8UC1 but snapshot 0 is CV_8UC3"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildPanorama({{good.image, std::nan("")}}, k);
            }).find("yaw must be finite"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              buildPanorama({{good.image, 1e300}}, k);
            }).find("within 1000 rad"),
            std::string::npos);
  PanoramaParams p;
  p.yaw_left = 1;
  EXPECT_NE(messageOf([&] { buildPanorama({good}, k, p); }).find("given together"),
            std::string::npos);
  p.yaw_right = 2;
  EXPECT_NE(messageOf([&] { buildPanorama({good}, k, p); }).find("must be above"),
            std::string::npos);
  p.yaw_left = 4;
  p.yaw_right = -4;
  EXPECT_NE(messageOf([&] { buildPanorama({good}, k, p); }).find("2 pi"), std::string::npos);
  p = {};
  p.focal = -1;
  EXPECT_NE(messageOf([&] { buildPanorama({good}, k, p); }).find("focal"), std::string::npos);
  p.focal = 1e5;
  EXPECT_NE(messageOf([&] { buildPanorama({good}, k, p); }).find("px wide"), std::string::npos);
  std::vector<Snapshot> many(65, good);
  EXPECT_NE(messageOf([&] { buildPanorama(many, k); }).find("at most 64"), std::string::npos);
}

}  // namespace
}  // namespace sstar::vision
