// Stereo disparity and depth on pairs rendered by the simulator's cameras
// (the rover's own stereo pair: identical, parallel, 0.12 m apart), checked
// against the geometry: a flat face at depth Z has disparity fx * B / Z.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sim_fixture.h"
#include "sstar_vision/stereo.h"

namespace sstar::vision {
namespace {

using test::messageOf;
using test::RoverScene;

class StereoTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }
};

/// A cube textured with random squares (randomTexture()) whose west
/// face is `depth` m in front of the rover's left camera, which looks east
/// from the rover at the origin. The face is 1.2 m wide and high, centred
/// on the camera's height, so it fills the middle of the image.
struct FaceScene {
  explicit FaceScene(double depth)
      : scene(test::plainWorld(cube(depth, cameraX(), cameraZ())), {0, 0, 0}) {
    const Eigen::Vector3d eye = scene.leftCamera().translation();
    face_x = eye.x() + depth;
    scene.stereo(left, right);
  }
  // Where the left camera is with the mast retracted (the rover's URDF):
  // a throwaway scene without objects tells.
  static double cameraX() {
    return RoverScene(test::plainWorld("  []\n"), {0, 0, 0}).leftCamera().translation().x();
  }
  static double cameraZ() {
    return RoverScene(test::plainWorld("  []\n"), {0, 0, 0}).leftCamera().translation().z();
  }
  static std::string cube(double depth, double cam_x, double cam_z) {
    const double size = 1.2;
    return "  - {type: cube, name: face, x: " + std::to_string(cam_x + depth + size / 2) +
           ", y: 0, z: " + std::to_string(cam_z - size / 2) +
           ", size: 1.2, colour: white, texture: '" + test::randomTexture() + "'}\n";
  }

  RoverScene scene;
  double face_x = 0;
  cv::Mat left, right;
};

/// The valid disparities inside `r`.
std::vector<float> validIn(const cv::Mat& disparity, const cv::Rect& r) {
  std::vector<float> out;
  for (int v = r.y; v < r.y + r.height; ++v) {
    for (int u = r.x; u < r.x + r.width; ++u) {
      const float d = disparity.at<float>(v, u);
      if (validDisparity(d)) out.push_back(d);
    }
  }
  return out;
}

float median(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

StereoParams paramsFor(Matcher m) {
  StereoParams p;
  p.matcher = m;
  if (m == Matcher::kSemiGlobal) p.block_size = 5;
  return p;
}

TEST_F(StereoTest, FlatFaceDisparityIsFocalTimesBaselineOverDepth) {
  for (const double depth : {1.5, 3.0, 6.0}) {
    FaceScene f(depth);
    const StereoRig& rig = f.scene.rig();
    const Eigen::Vector3d eye = f.scene.leftCamera().translation();
    const double z = f.face_x - eye.x();
    const double want = rig.focalBaseline() / z;
    // The face's image (it spans +-0.6 m about the camera's axis at depth z),
    // shrunk by a block and the disparity's shift so that every block is on
    // the face in both images.
    const double half = rig.camera.fx * 0.6 / z;
    const int margin = 12;
    const cv::Rect inner(static_cast<int>(rig.camera.cx - half + want) + margin,
                         static_cast<int>(rig.camera.cy - half) + margin,
                         static_cast<int>(2 * half - want) - 2 * margin,
                         static_cast<int>(2 * half) - 2 * margin);
    for (const Matcher m : {Matcher::kBlockMatching, Matcher::kSemiGlobal}) {
      SCOPED_TRACE(std::string(m == Matcher::kBlockMatching ? "BM" : "SGBM") +
                   " at Z = " + std::to_string(z));
      StereoMatcher matcher(paramsFor(m));
      const cv::Mat d = matcher.compute(f.left, f.right);
      ASSERT_EQ(d.type(), CV_32FC1);
      ASSERT_EQ(d.size(), f.left.size());
      const std::vector<float> valid = validIn(d, inner);
      ASSERT_GT(inner.area(), 1000);
      EXPECT_GT(valid.size(), 0.9 * inner.area());
      const float med = median(valid);
      // Block matching interpolates the cost minimum to better than 0.1 px
      // here; semi-global matching's Birchfield-Tomasi cost is flat near
      // its minimum, so its subpixel estimate is drawn towards whole
      // pixels (pixel locking: up to half a pixel, 0.22 px seen at 1.5 m).
      const double tolerance = m == Matcher::kBlockMatching ? 0.1 : 0.3;
      EXPECT_NEAR(med, want, tolerance);
      const auto close = std::count_if(valid.begin(), valid.end(),
                                       [&](float v) { return std::fabs(v - want) <= 0.5; });
      EXPECT_GT(close, 0.95 * valid.size());
      EXPECT_NEAR(depthFromDisparity(med, rig.camera.fx, rig.baseline), z, 0.02 * z);
    }
  }
}

TEST_F(StereoTest, RegionOfInterestMatchesTheWholeImage) {
  FaceScene f(3.0);
  const StereoRig& rig = f.scene.rig();
  const double want = rig.focalBaseline() / (f.face_x - f.scene.leftCamera().translation().x());
  StereoMatcher matcher;
  const cv::Mat whole = matcher.compute(f.left, f.right);
  const cv::Rect roi(300, 220, 40, 30);
  cv::Mat part;
  matcher.computeRoi(f.left, f.right, roi, part);
  ASSERT_EQ(part.size(), whole.size());
  int same = 0, outside_valid = 0;
  for (int v = 0; v < part.rows; ++v) {
    for (int u = 0; u < part.cols; ++u) {
      const float a = part.at<float>(v, u);
      if (!roi.contains(cv::Point(u, v))) {
        outside_valid += validDisparity(a);
        continue;
      }
      same += std::fabs(a - whole.at<float>(v, u)) < 1e-6F;
    }
  }
  EXPECT_EQ(outside_valid, 0);
  EXPECT_GT(same, 0.95 * roi.area());
  EXPECT_NEAR(median(validIn(part, roi)), want, 0.1);
  // Several regions, one of them partly outside the image, one empty.
  std::vector<cv::Rect> rois{roi, cv::Rect(600, 400, 100, 100), cv::Rect(10, 10, 0, 5)};
  cv::Mat parts;
  matcher.computeRegions(f.left, f.right, rois, parts);
  EXPECT_NEAR(median(validIn(parts, roi)), want, 0.1);
  EXPECT_FALSE(validDisparity(parts.at<float>(100, 100)));
  // A region at the left edge, where the search has no room: as invalid as
  // in the whole image.
  matcher.computeRoi(f.left, f.right, cv::Rect(0, 200, 20, 20), part);
  EXPECT_EQ(validIn(part, cv::Rect(0, 200, 20, 20)).size(),
            validIn(whole, cv::Rect(0, 200, 20, 20)).size());
}

TEST_F(StereoTest, GreyAndColourPairsGiveTheSameDisparity) {
  FaceScene f(3.0);
  cv::Mat grey_l, grey_r;
  cv::cvtColor(f.left, grey_l, cv::COLOR_RGB2GRAY);
  cv::cvtColor(f.right, grey_r, cv::COLOR_RGB2GRAY);
  StereoMatcher matcher;
  const cv::Mat a = matcher.compute(f.left, f.right);
  const cv::Mat b = matcher.compute(grey_l, grey_r);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST_F(StereoTest, DepthFromDisparity) {
  cv::Mat d(1, 4, CV_32FC1);
  d.at<float>(0, 0) = kInvalidDisparity;
  d.at<float>(0, 1) = 0.0F;
  d.at<float>(0, 2) = 10.0F;
  d.at<float>(0, 3) = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat z = depthFromDisparity(d, 500.0, 0.1);
  ASSERT_EQ(z.type(), CV_32FC1);
  EXPECT_TRUE(std::isnan(z.at<float>(0, 0)));
  EXPECT_TRUE(std::isinf(z.at<float>(0, 1)) && z.at<float>(0, 1) > 0);
  EXPECT_FLOAT_EQ(z.at<float>(0, 2), 5.0F);
  EXPECT_TRUE(std::isnan(z.at<float>(0, 3)));
  EXPECT_DOUBLE_EQ(depthFromDisparity(20.0, 500.0, 0.1), 2.5);
  EXPECT_TRUE(std::isnan(depthFromDisparity(-1.0, 500.0, 0.1)));
  EXPECT_THROW(depthFromDisparity(std::nan(""), 500.0, 0.1), std::invalid_argument);
  EXPECT_THROW(depthFromDisparity(d, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(depthFromDisparity(d, 500.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(depthFromDisparity(cv::Mat(2, 2, CV_16SC1), 500.0, 0.1), std::invalid_argument);
}

TEST_F(StereoTest, BadParametersAreRefusedWithAReason) {
  const auto refused = [](const StereoParams& p) { return messageOf([&] { StereoMatcher m(p); }); };
  StereoParams p;
  p.num_disparities = 40;
  EXPECT_NE(refused(p).find("multiple of 16"), std::string::npos) << refused(p);
  p = {};
  p.block_size = 4;
  EXPECT_NE(refused(p).find("odd"), std::string::npos) << refused(p);
  p = {};
  p.block_size = 3;  // odd, but below the block matcher's 5
  EXPECT_NE(refused(p).find("block_size"), std::string::npos) << refused(p);
  p = {};
  p.min_disparity = -8;
  EXPECT_NE(refused(p).find("min_disparity"), std::string::npos) << refused(p);
  p = {};
  p.speckle_range = std::nan("");
  EXPECT_NE(refused(p).find("speckle_range"), std::string::npos) << refused(p);
  p = paramsFor(Matcher::kSemiGlobal);
  p.p1 = 100;
  p.p2 = 50;
  EXPECT_NE(refused(p).find("p1 and p2"), std::string::npos) << refused(p);
  p = paramsFor(Matcher::kSemiGlobal);
  p.block_size = 33;
  EXPECT_NE(refused(p).find("block_size"), std::string::npos) << refused(p);
  p = {};
  p.matcher = static_cast<Matcher>(7);
  EXPECT_NE(refused(p).find("matcher"), std::string::npos) << refused(p);
  EXPECT_EQ(refused(paramsFor(Matcher::kSemiGlobal)), "");
}

TEST_F(StereoTest, BadImagesAreRefusedWithAReason) {
  StereoMatcher m;
  const cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(100));
  const auto refused = [&](const cv::Mat& l, const cv::Mat& r) {
    return messageOf([&] { m.compute(l, r); });
  };
  EXPECT_NE(refused(cv::Mat(), rgb).find("left image is empty"), std::string::npos);
  EXPECT_NE(refused(rgb, cv::Mat()).find("right image is empty"), std::string::npos);
  EXPECT_NE(refused(rgb, cv::Mat(240, 320, CV_8UC3)).find("same size"), std::string::npos);
  EXPECT_NE(refused(rgb, grey).find("same type"), std::string::npos);
  EXPECT_NE(refused(cv::Mat(480, 640, CV_16UC1), cv::Mat(480, 640, CV_16UC1)).find("CV_16UC1"),
            std::string::npos);
  EXPECT_NE(refused(cv::Mat(480, 64, CV_8UC1), cv::Mat(480, 64, CV_8UC1)).find("too small"),
            std::string::npos);
  EXPECT_EQ(refused(rgb, rgb), "");
  EXPECT_EQ(refused(grey, grey), "");
  // A flat pair has nothing to match: all invalid, not a crash.
  const cv::Mat d = m.compute(grey, grey);
  EXPECT_EQ(cv::countNonZero(d >= 0), 0);
}

}  // namespace
}  // namespace sstar::vision
