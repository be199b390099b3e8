// Laplacian images (thesis figure 4, middle row) of rendered images: zero
// on flat regions, a zero crossing on an edge where the geometry puts it,
// positive on its dark side; much more on the landmarks' patterns than on
// the sky.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "sim_fixture.h"
#include "sstar_vision/laplacian.h"

namespace sstar::vision {
namespace {

using test::messageOf;

class LaplacianTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }
};

TEST_F(LaplacianTest, FlatRegionsAreZeroAndAnEdgeCrossesZeroWhereItIs) {
  // A plain grey ground, a plain sky without a gradient, and a dark red
  // box whose west face (unlit: ambient only) is 4 m in front of a camera
  // that looks east at its upper part: sky above and left of the face.
  const sim::World w = test::worldFromYaml(
      "version: 1\n"
      "ground: {size: 40, colour: grey}\n"
      "sky: {colour: [0.35, 0.55, 0.85]}\n"
      "lights: [{direction: [-0.4, -0.3, -1.0], intensity: 0.8}]\n"
      "objects:\n"
      "  - {type: cube, x: 4.5, y: -1.5, size: [1, 3, 2], colour: red}\n");
  sim::Renderer renderer(w);
  const Intrinsics k = test::roverRig().camera;
  const sim::CameraIntrinsics sk = sim::CameraIntrinsics::fromHfov(k.hfov(), k.width, k.height);
  const Eigen::Isometry3d cam = test::lookAt({0, 0, 1.8}, {1, 0, 1.8});
  sim::Image img;
  renderer.render(cam, sk, img);
  const cv::Mat rgb = test::toMat(img);
  const cv::Mat lap = laplacian(rgb);
  ASSERT_EQ(lap.type(), CV_32FC1);
  ASSERT_EQ(lap.size(), rgb.size());
  // The face's north edge (y = 0) at depth 4 is at column cx + fx * 0 / 4:
  // the image's centre column; the face's top (z = 2) 0.2 m above the eye.
  const double edge_u = sk.project(cam.inverse() * Eigen::Vector3d(4, 0, 1.5)).x();
  const double top_v = sk.project(cam.inverse() * Eigen::Vector3d(4, -0.1, 2.0)).y();
  EXPECT_NEAR(edge_u, k.cx, 1e-9);
  const int row = static_cast<int>(top_v) + 40;  // on the face's height, below its top
  // Flat: the sky left of the edge and the face right of it, 6 px (6
  // sigma) and more away from it, and the sky above the face.
  for (int u = 10; u < edge_u - 6; ++u) EXPECT_NEAR(lap.at<float>(row, u), 0.0F, 1e-3F) << u;
  for (int u = static_cast<int>(edge_u) + 7; u < 600; ++u) {
    EXPECT_NEAR(lap.at<float>(row, u), 0.0F, 1e-3F) << u;
  }
  EXPECT_NEAR(lap.at<float>(static_cast<int>(top_v) - 20, 500), 0.0F, 1e-3F);
  // The edge: the face (dark) side positive, the sky side negative, and
  // one zero crossing in the row, within a pixel of the edge.
  EXPECT_GT(lap.at<float>(row, static_cast<int>(edge_u) + 1), 5.0F);
  EXPECT_LT(lap.at<float>(row, static_cast<int>(edge_u)), -5.0F);
  const cv::Mat zc = zeroCrossings(lap, 10.0);
  int crossings = 0;
  for (int u = 0; u < zc.cols; ++u) {
    if (zc.at<uchar>(row, u) == 0) continue;
    ++crossings;
    EXPECT_NEAR(u, edge_u, 1.0);
  }
  EXPECT_EQ(crossings, 1);
  // The picture: flat is mid-grey.
  const cv::Mat pic = laplacianPicture(lap);
  EXPECT_EQ(pic.type(), CV_8UC1);
  EXPECT_EQ(pic.at<uchar>(row, 50), 128);
  EXPECT_GT(pic.at<uchar>(row, static_cast<int>(edge_u) + 1), 148);
  // Without the blur, on a grey image: the 3 x 3 Laplacian of the step.
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  LaplacianParams raw;
  raw.blur_sigma = 0;
  const cv::Mat lap_raw = laplacian(grey, raw);
  const float sky = grey.at<uchar>(row, 10), face = grey.at<uchar>(row, 600);
  EXPECT_FLOAT_EQ(lap_raw.at<float>(row, static_cast<int>(edge_u)), face - sky);
  EXPECT_FLOAT_EQ(lap_raw.at<float>(row, static_cast<int>(edge_u) + 1), sky - face);
}

TEST_F(LaplacianTest, PatternsStandOutOfTheSky) {
  // The target field from the start, camera turned towards A (figure 4's
  // use: the Laplacian shows the textures stereo matches on).
  const sim::World world = test::packageWorld("target_field");
  test::RoverScene scene(world, {-6, 0, 0});
  scene.moveMast(0.3, 0.7);
  cv::Mat left, right;
  scene.stereo(left, right);
  const cv::Mat lap = cv::abs(laplacian(left));
  const cv::Rect sky(250, 20, 140, 60);
  const double pillar = cv::mean(lap(cv::Rect(305, 215, 20, 70)))[0];
  EXPECT_LT(cv::mean(lap(sky))[0], 0.5);
  EXPECT_GT(pillar, 5.0);
}

TEST_F(LaplacianTest, BadImagesAndParametersAreRefusedWithAReason) {
  EXPECT_NE(messageOf([] { laplacian(cv::Mat()); }).find("empty"), std::string::npos);
  EXPECT_NE(messageOf([] { laplacian(cv::Mat(10, 10, CV_16UC1)); }).find("CV_16UC1"),
            std::string::npos);
  LaplacianParams p;
  p.aperture = 2;
  EXPECT_NE(messageOf([&] { laplacian(cv::Mat(10, 10, CV_8UC1), p); }).find("aperture"),
            std::string::npos);
  p = {};
  p.blur_sigma = std::nan("");
  EXPECT_NE(messageOf([&] { laplacian(cv::Mat(10, 10, CV_8UC1), p); }).find("blur_sigma"),
            std::string::npos);
  EXPECT_NE(messageOf([] { laplacianPicture(cv::Mat(10, 10, CV_8UC1)); }).find("CV_32FC1"),
            std::string::npos);
  EXPECT_NE(messageOf([] { laplacianPicture(cv::Mat(10, 10, CV_32FC1), 0.0); }).find("gain"),
            std::string::npos);
  EXPECT_NE(messageOf([] { zeroCrossings(cv::Mat(10, 10, CV_32FC1), -1.0); }).find("min_step"),
            std::string::npos);
  // A 1 x 1 image is an image.
  EXPECT_EQ(laplacian(cv::Mat(1, 1, CV_8UC1, cv::Scalar(7))).at<float>(0, 0), 0.0F);
}

}  // namespace
}  // namespace sstar::vision
