// Colour targets in the target field as the rover's left camera sees them:
// bearing, elevation and apparent size against the true geometry, the range
// from stereo and from the apparent size against the true distance, and
// targets that are out of view, hidden or too small reported not seen.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/range.h"
#include "sstar_vision/stereo.h"
#include "sstar_vision/target.h"

namespace sstar::vision {
namespace {

using test::messageOf;
using test::RoverScene;

class TargetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }
};

// Tolerances (docs/vision.md, "Tolerances").
// The centroid of a sphere's silhouette is within about a pixel of its
// centre's projection (perspective stretches off-axis silhouettes).
double bearingTolerance(const Intrinsics& k) { return 1.5 / k.fx; }
// Stereo: a quarter pixel of disparity (the block matcher on a shaded,
// curved surface), which is R^2 / (fx B) / 4 metres at range R, and 5 cm
// for the silhouette: pixels near a sphere's rim match its silhouette,
// which each camera sees on a different circle.
double stereoTolerance(const StereoRig& rig, double range) {
  return 0.25 * range * range / rig.focalBaseline() + 0.05;
}
// Apparent size: the silhouette's edges are each within a pixel, so the
// diameter in pixels is known to 1.5 px.
double sizeTolerance(const Intrinsics& k, double range, double diameter) {
  return range * 1.5 / (k.fx * diameter / range);
}

struct View {
  double x, y, yaw, mast_yaw;
  std::vector<std::string> visible;  // targets wholly in view, not hidden
};

TEST_F(TargetTest, BearingRangeAndSizeMatchTheGeometry) {
  const sim::World world = test::packageWorld("target_field");
  const std::vector<View> views{
      {-6, 0, 0, 0, {"red_target", "green_target", "blue_target"}},  // the start, 10-11 m away
      {-2, 0, 0, 0, {"red_target", "green_target", "blue_target"}},  // 6.5-7.5 m
      {1.5, 0.3, 0.2, 0, {"red_target"}},                            // 3.6 m, green cut off
      {2.5, -0.5, -0.3, 0.1, {"green_target"}},                      // 3 m
      {0, -2, 0.3, -0.2, {"green_target", "blue_target"}},           // 5.5 and 4 m
  };
  int checked = 0;
  for (const View& view : views) {
    RoverScene scene(world, {view.x, view.y, view.yaw});
    scene.moveMast(0.3, view.mast_yaw);
    cv::Mat left, right;
    scene.stereo(left, right);
    const StereoRig& rig = scene.rig();
    StereoMatcher matcher;
    const cv::Mat disparity = matcher.compute(left, right);
    const HsvImage hsv = HsvImage::fromRgb(left);
    for (const std::string& name : view.visible) {
      SCOPED_TRACE(name + " from (" + std::to_string(view.x) + ", " + std::to_string(view.y) + ")");
      const sim::Object* object = world.find(name);
      ASSERT_NE(object, nullptr);
      const TargetDescriptor target = test::targetFor(*object);
      const Detection d = detectTarget(hsv, target, rig.camera);
      ASSERT_TRUE(d.seen);
      EXPECT_EQ(d.name, name);
      EXPECT_FALSE(d.cut_horizontally || d.cut_vertically);
      const Eigen::Vector3d p = scene.inLeftCamera(test::centreOf(*object));
      const double range = p.norm();
      EXPECT_NEAR(d.bearing, test::trueBearing(p), bearingTolerance(rig.camera));
      EXPECT_NEAR(d.elevation, std::atan2(-p.y(), std::hypot(p.x(), p.z())),
                  bearingTolerance(rig.camera));
      // The angular size: the cone of half-angle asin(r / R); its bearings
      // span 1 / cos(elevation) more.
      const double cone = 2 * std::asin(object->radius / range);
      EXPECT_NEAR(d.angular_height, cone, 2.0 / rig.camera.fy);
      EXPECT_NEAR(d.angular_width * std::cos(d.elevation), cone, 2.0 / rig.camera.fx);
      // Its area: the cone's solid angle 2 pi (1 - cos(cone / 2)) times the
      // pixels per steradian, fx fy / cos^3 off the optical axis.
      const double off_axis = p.z() / range;
      EXPECT_NEAR(d.blob.area,
                  2 * M_PI * (1 - std::cos(cone / 2)) * rig.camera.fx * rig.camera.fy /
                      std::pow(off_axis, 3),
                  0.1 * d.blob.area);

      const RangeEstimate stereo = rangeFromStereo(disparity, d, target.size, rig);
      ASSERT_TRUE(stereo.valid) << stereo.reason;
      EXPECT_EQ(stereo.source, RangeSource::kStereo);
      EXPECT_NEAR(stereo.range, range, stereoTolerance(rig, range));
      EXPECT_GT(stereo.samples, 100);
      EXPECT_NEAR(stereo.depth, rig.focalBaseline() / stereo.disparity, 1e-9);

      const RangeEstimate size = rangeFromSize(d, target.size, rig.camera);
      ASSERT_TRUE(size.valid) << size.reason;
      EXPECT_EQ(size.source, RangeSource::kApparentSize);
      EXPECT_NEAR(size.range, range, sizeTolerance(rig.camera, range, 2 * object->radius));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);
}

TEST_F(TargetTest, TargetsOutOfViewHiddenOrNotInTheWorldAreNotSeen) {
  const sim::World world = test::packageWorld("target_field");
  std::vector<TargetDescriptor> targets;
  for (const char* name : {"red_target", "green_target", "blue_target"}) {
    targets.push_back(test::targetFor(*world.find(name)));
  }
  TargetDescriptor orange;  // a colour nothing in the field has
  orange.name = "orange";
  orange.colour = ColourRange::around(0.95, 0.5, 0.1);
  targets.push_back(orange);

  // Looking east at the field, the orange one is not there; looking west,
  // none of them is.
  RoverScene east(world, {-6, 0, 0});
  cv::Mat left, right;
  east.stereo(left, right);
  std::vector<Detection> seen = detectTargets(HsvImage::fromRgb(left), targets, east.rig().camera);
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_TRUE(seen[0].seen && seen[1].seen && seen[2].seen);
  EXPECT_FALSE(seen[3].seen);
  EXPECT_EQ(seen[3].name, "orange");

  RoverScene west(world, {-6, 0, M_PI});
  west.stereo(left, right);
  seen = detectTargets(HsvImage::fromRgb(left), targets, west.rig().camera);
  for (const Detection& d : seen) EXPECT_FALSE(d.seen) << d.name;
  const RangeEstimate r =
      rangeFromStereo(StereoMatcher().compute(left, right), seen[0], targets[0].size, west.rig());
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.reason, "not seen");
  EXPECT_FALSE(rangeFromSize(seen[0], targets[0].size, west.rig().camera).valid);

  // A red sphere behind a grey box is not seen; beside it, it is.
  for (const double y : {0.0, 1.5}) {
    const sim::World w = test::plainWorld(
        "  - {type: cube, x: 3, y: 0, size: [0.4, 1.2, 1.4], colour: grey}\n"
        "  - {type: sphere, name: red_target, x: 6, y: " +
        std::to_string(y) + ", radius: 0.25, colour: red}\n");
    RoverScene scene(w, {0, 0, 0});
    scene.stereo(left, right);
    const Detection d =
        detectTarget(left, test::targetFor(*w.find("red_target")), scene.rig().camera);
    EXPECT_EQ(d.seen, y != 0.0) << "y = " << y;
  }
}

TEST_F(TargetTest, TheLargestBlobOfTheColourIsTheTargetAndSmallBlobsAreIgnored) {
  // Two red spheres: a big one to the left (north) and a small one to the
  // right, and a third far away.
  const sim::World w = test::plainWorld(
      "  - {type: sphere, name: big, x: 5, y: 1, radius: 0.3, colour: red}\n"
      "  - {type: sphere, name: small, x: 5, y: -1, radius: 0.12, colour: red}\n");
  RoverScene scene(w, {0, 0, 0});
  cv::Mat left, right;
  scene.stereo(left, right);
  TargetDescriptor red = test::targetFor(*w.find("big"));
  red.name = "red";
  const Detection d = detectTarget(left, red, scene.rig().camera);
  ASSERT_TRUE(d.seen);
  const Eigen::Vector3d big = scene.inLeftCamera(test::centreOf(*w.find("big")));
  EXPECT_NEAR(d.bearing, test::trueBearing(big), bearingTolerance(scene.rig().camera));
  EXPECT_GT(d.bearing, 0);  // left of the axis: REP 103
  // Both blobs, largest first.
  const std::vector<Blob> blobs = findBlobs(HsvImage::fromRgb(left).mask(red.colour), 1);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_GT(blobs[0].area, 4 * blobs[1].area);
  EXPECT_LT(blobs[1].centroid.x, 2 * scene.rig().camera.cx);
  EXPECT_GT(blobs[1].centroid.x, scene.rig().camera.cx);  // the small one is right of the centre
  // A minimum area above the big one's: nothing; between the two: the big one.
  red.min_area = blobs[0].area + 1;
  EXPECT_FALSE(detectTarget(left, red, scene.rig().camera).seen);
  red.min_area = blobs[1].area + 1;
  const Detection only_big = detectTarget(left, red, scene.rig().camera);
  ASSERT_TRUE(only_big.seen);
  EXPECT_EQ(only_big.blob.area, blobs[0].area);
}

TEST_F(TargetTest, ColourRangesFromPaintAndTheMaskAgree) {
  // Hue, saturation and value of the world's named colours.
  const cv::Vec3d red = rgbToHsv(0.9, 0.1, 0.1);
  EXPECT_NEAR(red[0], 0, 1e-9);
  EXPECT_NEAR(red[1], 0.8 / 0.9, 1e-9);
  EXPECT_NEAR(red[2], 0.9, 1e-9);
  EXPECT_NEAR(rgbToHsv(0.1, 0.2, 0.9)[0], 232.5, 1e-9);
  EXPECT_NEAR(rgbToHsv(0.85, 0.1, 0.8)[0], 304.0, 1e-9);
  // Red's range wraps through 0; it holds the shaded and lit red, not the
  // sky, the sand or the yellow.
  const ColourRange r = ColourRange::around(0.9, 0.1, 0.1);
  EXPECT_GT(r.hue_min, r.hue_max);
  EXPECT_TRUE(r.contains(355, 0.85, 0.3));
  EXPECT_TRUE(r.contains(5, 0.85, 0.9));
  EXPECT_FALSE(r.contains(216, 0.59, 0.85));  // sky
  EXPECT_FALSE(r.contains(39, 0.41, 0.76));   // sand
  EXPECT_FALSE(r.contains(53, 0.9, 0.95));    // yellow
  // White is achromatic: any hue, low saturation.
  const ColourRange white = ColourRange::around(1, 1, 1);
  EXPECT_TRUE(white.contains(100, 0.05, 0.5));
  EXPECT_FALSE(white.contains(100, 0.5, 0.5));

  // The 8-bit mask agrees with contains() on a rendered image (to the 8-bit
  // quantisation: pixels within a step of a bound may differ).
  const sim::World world = test::packageWorld("target_field");
  RoverScene scene(world, {-2, 0, 0});
  cv::Mat left, right;
  scene.stereo(left, right);
  const HsvImage hsv = HsvImage::fromRgb(left);
  const cv::Mat mask = hsv.mask(r);
  int disagree = 0, inside = 0;
  for (int v = 0; v < left.rows; ++v) {
    for (int u = 0; u < left.cols; ++u) {
      const cv::Vec3b p = left.at<cv::Vec3b>(v, u);
      const cv::Vec3d c = rgbToHsv(p[0] / 255.0, p[1] / 255.0, p[2] / 255.0);
      const bool in = r.contains(c[0], c[1], c[2]);
      inside += in;
      disagree += in != (mask.at<uchar>(v, u) != 0);
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_LT(disagree, inside / 100 + 5);
  // A region of interest limits the mask.
  const cv::Mat part = hsv.mask(r, cv::Rect(0, 0, 100, 100));
  EXPECT_EQ(cv::countNonZero(part(cv::Rect(100, 100, 540, 380))), 0);
}

TEST_F(TargetTest, BadDescriptorsImagesAndParametersAreRefusedWithAReason) {
  const Intrinsics k = Intrinsics::fromHfov(1.0472, 640, 480);
  const cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar::all(0));
  TargetDescriptor t;
  t.name = "red";
  t.colour = ColourRange::around(0.9, 0.1, 0.1);
  EXPECT_EQ(messageOf([&] { detectTarget(rgb, t, k); }), "");

  TargetDescriptor bad = t;
  bad.name = "";
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("needs a name"), std::string::npos);
  bad = t;
  bad.colour.hue_max = 400;
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("target 'red' colour hue_max"),
            std::string::npos);
  bad = t;
  bad.colour.sat_min = 0.9;
  bad.colour.sat_max = 0.2;
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("sat_min"), std::string::npos);
  bad = t;
  bad.min_area = 0;
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("min_area"), std::string::npos);
  bad = t;
  bad.size.width = std::nan("");
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("width"), std::string::npos);
  bad = t;
  bad.colour.val_min = std::nan("");
  EXPECT_NE(messageOf([&] { detectTarget(rgb, bad, k); }).find("finite"), std::string::npos);

  EXPECT_NE(messageOf([&] { detectTarget(cv::Mat(), t, k); }).find("empty"), std::string::npos);
  EXPECT_NE(messageOf([&] { detectTarget(cv::Mat(240, 320, CV_8UC3), t, k); }).find("320 x 240"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { detectTarget(cv::Mat(480, 640, CV_8UC1), t, k); }).find("CV_8UC3"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { HsvImage::fromRgb(cv::Mat(480, 640, CV_32FC3)); }).find("CV_32FC3"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { ColourRange::around(1.5, 0, 0); }).find("red component"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { findBlobs(cv::Mat(4, 4, CV_32FC1), 1); }).find("CV_8UC1"),
            std::string::npos);

  // Ranges: a disparity image of another size or type, a box outside the
  // image, unusable parameters.
  Detection d;
  d.name = "red";
  d.seen = true;
  d.blob.box = cv::Rect(10, 10, 5, 5);
  d.blob.area = 25;
  StereoRig rig{k, 0.12};
  const cv::Mat disparity(480, 640, CV_32FC1, cv::Scalar(kInvalidDisparity));
  const RangeEstimate none = rangeFromStereo(disparity, d, t.size, rig);
  EXPECT_FALSE(none.valid);
  EXPECT_STREQ(none.reason, "too few valid disparities");
  EXPECT_NE(messageOf([&] {
              rangeFromStereo(cv::Mat(240, 320, CV_32FC1), d, t.size, rig);
            }).find("320 x 240"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              rangeFromStereo(cv::Mat(480, 640, CV_16SC1), d, t.size, rig);
            }).find("CV_16SC1"),
            std::string::npos);
  Detection outside = d;
  outside.blob.box = cv::Rect(630, 470, 20, 20);
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, outside, t.size, rig); }).find("not inside"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { rangeFromSize(outside, t.size, k); }).find("not inside"),
            std::string::npos);
  Detection bad_angle = d;
  bad_angle.bearing = std::nan("");
  EXPECT_NE(messageOf([&] { rangeFromSize(bad_angle, t.size, k); }).find("bearing"),
            std::string::npos);
  bad_angle = d;
  bad_angle.angular_width = -1;
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, bad_angle, t.size, rig); }).find("angular"),
            std::string::npos);
  Detection bad_mask = d;
  bad_mask.blob.mask = cv::Mat(3, 3, CV_8UC1);
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, bad_mask, t.size, rig); }).find("mask"),
            std::string::npos);
  RangeParams p;
  p.min_samples = 0;
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, d, t.size, rig, p); }).find("min_samples"),
            std::string::npos);
  p = {};
  p.max_depth = -1;
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, d, t.size, rig, p); }).find("max_depth"),
            std::string::npos);
  StereoRig no_baseline{k, 0};
  EXPECT_NE(messageOf([&] { rangeFromStereo(disparity, d, t.size, no_baseline); }).find("baseline"),
            std::string::npos);
}

}  // namespace
}  // namespace sstar::vision
