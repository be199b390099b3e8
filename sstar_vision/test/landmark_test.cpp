// Landmarks A and B of the target field as the rover's left camera sees
// them from several places: bearing against the true geometry, the range
// from stereo and from the apparent height against the true distance, the
// fall-back to the apparent height, and descriptors for other landmarks
// taken from a world file's data.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/stereo.h"

namespace sstar::vision {
namespace {

using test::messageOf;
using test::RoverScene;

class LandmarkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }
};

// Tolerances (docs/vision.md, "Tolerances"): the bearing within 1.5 px, the
// stereo range within a quarter pixel of disparity and 5 cm, the range
// from the apparent height within 2 px of the height (its top and bottom
// rows each within a pixel).
double bearingTolerance(const Intrinsics& k) { return 1.5 / k.fx; }
double stereoTolerance(const StereoRig& rig, double range) {
  return 0.25 * range * range / rig.focalBaseline() + 0.05;
}
double heightTolerance(const Intrinsics& k, double range, double height) {
  return range * 2.0 / (k.fy * height / range);
}

/// The landmark's axis at half its height, in the left camera's frame.
Eigen::Vector3d axisMiddle(const RoverScene& scene, const sim::Object& o) {
  return scene.inLeftCamera({o.x, o.y, o.z + o.size.z / 2});
}

struct View {
  double x, y, yaw, mast_yaw;
  const char* visible;  // the landmark in view; the other one is not
};

TEST_F(LandmarkTest, BearingAndRangeOfAAndBMatchTheGeometry) {
  const sim::World world = test::packageWorld("target_field");
  const LandmarkDescriptor a = test::landmarkFor(*world.find("A"), world);
  const LandmarkDescriptor b = test::landmarkFor(*world.find("B"), world);
  // A's key colour is its yellow, B's its magenta stripes.
  EXPECT_NEAR(a.colour.hue_min, 52.9 - 12, 0.1);
  EXPECT_NEAR(b.colour.hue_min, 304 - 12, 0.1);
  const std::vector<View> views{
      {-6, 0, 0, 0.7, "A"},   {-6, 0, 0, -0.7, "B"},     // the start, mast turned: 9.1 m
      {-2, 2, 0.6, 0.3, "A"}, {-3, -3, -0.9, 0.1, "B"},  // 4.9 m
      {0, 3, 1.5, 0, "A"},    {-1, -4, -1.2, 0.2, "B"},  // 3.1 and 2.7 m
  };
  for (const View& v : views) {
    SCOPED_TRACE(std::string(v.visible) + " from (" + std::to_string(v.x) + ", " +
                 std::to_string(v.y) + ")");
    RoverScene scene(world, {v.x, v.y, v.yaw});
    scene.moveMast(0.3, v.mast_yaw);
    cv::Mat left, right;
    scene.stereo(left, right);
    const StereoRig& rig = scene.rig();
    const cv::Mat disparity = StereoMatcher().compute(left, right);
    const HsvImage hsv = HsvImage::fromRgb(left);
    const bool is_a = std::string(v.visible) == "A";
    const LandmarkDescriptor& seen = is_a ? a : b;
    const LandmarkDescriptor& other = is_a ? b : a;
    const sim::Object& object = *world.find(v.visible);

    const Observation o = observeLandmark(hsv, disparity, seen, rig);
    ASSERT_TRUE(o.detection.seen);
    EXPECT_EQ(o.detection.name, v.visible);
    EXPECT_FALSE(o.detection.cut_horizontally || o.detection.cut_vertically);
    const Eigen::Vector3d p = axisMiddle(scene, object);
    const double range = p.norm();
    EXPECT_NEAR(o.detection.bearing, test::trueBearing(p), bearingTolerance(rig.camera));
    ASSERT_TRUE(o.stereo.valid) << o.stereo.reason;
    EXPECT_NEAR(o.stereo.range, range, stereoTolerance(rig, range));
    ASSERT_TRUE(o.from_size.valid) << o.from_size.reason;
    EXPECT_NEAR(o.from_size.range, range, heightTolerance(rig.camera, range, object.size.z));
    // Stereo is used when valid.
    EXPECT_EQ(o.range.source, RangeSource::kStereo);
    EXPECT_EQ(o.range.range, o.stereo.range);
    // Its apparent width: the bearings of its silhouette, asin(r / R) each side.
    EXPECT_NEAR(o.detection.angular_width, 2 * std::asin(object.radius / std::hypot(p.x(), p.z())),
                2.0 / rig.camera.fx);

    const Observation not_there = observeLandmark(hsv, disparity, other, rig);
    EXPECT_FALSE(not_there.detection.seen) << other.name;
    EXPECT_FALSE(not_there.range.valid);
  }
}

TEST_F(LandmarkTest, WithoutStereoTheRangeComesFromTheApparentHeight) {
  const sim::World world = test::packageWorld("target_field");
  const LandmarkDescriptor a = test::landmarkFor(*world.find("A"), world);
  RoverScene scene(world, {-2, 2, 0.6});
  scene.moveMast(0.3, 0.3);
  cv::Mat left, right;
  scene.stereo(left, right);
  const StereoRig& rig = scene.rig();
  const HsvImage hsv = HsvImage::fromRgb(left);
  const double range = axisMiddle(scene, *world.find("A")).norm();

  // No disparity image at all.
  const Observation none = observeLandmark(hsv, cv::Mat(), a, rig);
  EXPECT_FALSE(none.stereo.valid);
  EXPECT_STREQ(none.stereo.reason, "no disparity image");
  ASSERT_TRUE(none.range.valid);
  EXPECT_EQ(none.range.source, RangeSource::kApparentSize);
  EXPECT_NEAR(none.range.range, range, heightTolerance(rig.camera, range, 1.5));

  // A disparity image with nothing valid on the landmark.
  const cv::Mat invalid(left.size(), CV_32FC1, cv::Scalar(kInvalidDisparity));
  const Observation blind = observeLandmark(hsv, invalid, a, rig);
  EXPECT_FALSE(blind.stereo.valid);
  EXPECT_STREQ(blind.stereo.reason, "too few valid disparities");
  EXPECT_EQ(blind.range.source, RangeSource::kApparentSize);
  EXPECT_NEAR(blind.range.range, range, heightTolerance(rig.camera, range, 1.5));

  // Close up, the pillar is taller than the image: the apparent size comes
  // from its width (the bearings of its silhouette), and stereo is used.
  RoverScene near(world, {-0.6, 6.0, 0.0});
  near.stereo(left, right);
  const Observation close =
      observeLandmark(HsvImage::fromRgb(left), StereoMatcher().compute(left, right), a, rig);
  ASSERT_TRUE(close.detection.seen);
  EXPECT_TRUE(close.detection.cut_vertically);
  EXPECT_FALSE(close.detection.cut_horizontally);
  const double close_range = axisMiddle(near, *world.find("A")).norm();
  ASSERT_TRUE(close.from_size.valid) << close.from_size.reason;
  EXPECT_NEAR(close.from_size.range, close_range,
              close_range * 2.0 / (rig.camera.fx * 0.6 / close_range));
  ASSERT_TRUE(close.range.valid) << close.stereo.reason;
  EXPECT_EQ(close.range.source, RangeSource::kStereo);
  EXPECT_NEAR(close.range.range, close_range, stereoTolerance(rig, close_range));
  // Cut both ways, the apparent size says nothing.
  Detection cut = close.detection;
  cut.cut_horizontally = true;
  const RangeEstimate none_from_size = rangeFromSize(cut, a.size, rig.camera);
  EXPECT_FALSE(none_from_size.valid);
  EXPECT_STREQ(none_from_size.reason, "cut off by the image's edge");
}

TEST_F(LandmarkTest, OtherLandmarksAreDescribedByTheirWorldData) {
  // C: cyan with orange stripes, in front of a grey wall; beside it a
  // plain orange box (the key colour without the pattern) and an orange
  // ball: neither is C.
  const sim::World w = test::plainWorld(
      "  - {type: cylinder, name: C, x: 6, y: 1, radius: 0.25, height: 1.2, colour: cyan,"
      " texture: stripes, texture_colour: orange, texture_scale: 0.15}\n"
      "  - {type: wall, from: [8, -4], to: [8, 4], height: 0.8, colour: grey}\n"
      "  - {type: cube, x: 6, y: -1.5, size: [0.6, 0.8, 1.0], colour: orange}\n"
      "  - {type: sphere, x: 5, y: 0, radius: 0.2, colour: orange}\n");
  const sim::Object& c = *w.find("C");
  const LandmarkDescriptor d = test::landmarkFor(c, w);
  RoverScene scene(w, {0, 0, 0});
  scene.moveMast(0.2, 0.0);
  cv::Mat left, right;
  scene.stereo(left, right);
  const StereoRig& rig = scene.rig();
  const Observation o =
      observeLandmark(HsvImage::fromRgb(left), StereoMatcher().compute(left, right), d, rig);
  ASSERT_TRUE(o.detection.seen);
  const Eigen::Vector3d p = axisMiddle(scene, c);
  EXPECT_NEAR(o.detection.bearing, test::trueBearing(p), bearingTolerance(rig.camera));
  EXPECT_GT(o.detection.bearing, 0);  // C is north, to the left
  ASSERT_TRUE(o.stereo.valid) << o.stereo.reason;
  EXPECT_NEAR(o.stereo.range, p.norm(), stereoTolerance(rig, p.norm()));
  ASSERT_TRUE(o.from_size.valid) << o.from_size.reason;
  EXPECT_NEAR(o.from_size.range, p.norm(), heightTolerance(rig.camera, p.norm(), c.size.z));

  // Without the pillar, the orange box and ball are not taken for it.
  const sim::World without = test::plainWorld(
      "  - {type: wall, from: [8, -4], to: [8, 4], height: 0.8, colour: grey}\n"
      "  - {type: cube, x: 6, y: -1.5, size: [0.6, 0.8, 1.0], colour: orange}\n"
      "  - {type: sphere, x: 5, y: 0, radius: 0.2, colour: orange}\n");
  RoverScene empty(without, {0, 0, 0});
  empty.moveMast(0.2, 0.0);
  empty.stereo(left, right);
  EXPECT_FALSE(detectLandmark(HsvImage::fromRgb(left), d, rig.camera).seen);
}

TEST_F(LandmarkTest, BadDescriptorsAndImagesAreRefusedWithAReason) {
  const Intrinsics k = Intrinsics::fromHfov(1.0472, 640, 480);
  const HsvImage hsv = HsvImage::fromRgb(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)));
  LandmarkDescriptor d;
  d.name = "A";
  d.colour = ColourRange::around(0.95, 0.85, 0.1);
  d.pattern_colour = ColourRange::around(0.02, 0.02, 0.02);
  d.size = {Shape::kUprightCylinder, 0.6, 1.5};
  EXPECT_EQ(messageOf([&] { detectLandmark(hsv, d, k); }), "");
  EXPECT_FALSE(detectLandmark(hsv, d, k).seen);
  LandmarkDescriptor bad = d;
  bad.name.clear();
  EXPECT_NE(messageOf([&] { detectLandmark(hsv, bad, k); }).find("needs a name"),
            std::string::npos);
  bad = d;
  bad.part_gap = std::nan("");
  EXPECT_NE(messageOf([&] { detectLandmark(hsv, bad, k); }).find("landmark 'A' part_gap"),
            std::string::npos);
  bad = d;
  bad.min_cover = 2;
  EXPECT_NE(messageOf([&] { detectLandmark(hsv, bad, k); }).find("min_cover"), std::string::npos);
  bad = d;
  bad.pattern_colour.val_max = -1;
  EXPECT_NE(messageOf([&] { detectLandmark(hsv, bad, k); }).find("pattern_colour"),
            std::string::npos);
  bad = d;
  bad.size.height = -1;
  EXPECT_NE(messageOf([&] { detectLandmark(hsv, bad, k); }).find("height"), std::string::npos);
  EXPECT_NE(messageOf([&] { detectLandmark(HsvImage(), d, k); }).find("empty"), std::string::npos);
  const HsvImage small = HsvImage::fromRgb(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_NE(messageOf([&] { detectLandmark(small, d, k); }).find("320 x 240"), std::string::npos);
  const StereoRig rig{k, 0.12};
  EXPECT_NE(
      messageOf([&] { observeLandmark(hsv, cv::Mat(10, 10, CV_32FC1), d, rig); }).find("10 x 10"),
      std::string::npos);
}

}  // namespace
}  // namespace sstar::vision
