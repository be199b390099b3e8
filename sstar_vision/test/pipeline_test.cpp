// The per-frame pipeline on a rendered stereo pair: the same results as the
// functions it strings together, disparity over the detections only giving
// the same ranges, both matchers, and outside data refused before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/pipeline.h"

namespace sstar::vision {
namespace {

using test::messageOf;
using test::RoverScene;

class PipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sim::pinSoftwareDriver(); }

  void SetUp() override {
    world_ = test::packageWorld("target_field");
    for (const char* name : {"red_target", "green_target", "blue_target"}) {
      targets_.push_back(test::targetFor(*world_.find(name)));
    }
    for (const char* name : {"A", "B"})
      landmarks_.push_back(test::landmarkFor(*world_.find(name), world_));
  }

  sim::World world_;
  std::vector<TargetDescriptor> targets_;
  std::vector<LandmarkDescriptor> landmarks_;
};

TEST_F(PipelineTest, ResultsAreThoseOfTheSteps) {
  // From the start: the three targets ahead; then the mast turned to A.
  RoverScene scene(world_, {-6, 0, 0});
  const StereoRig& rig = scene.rig();
  PipelineParams whole_frame;
  whole_frame.disparity_in_detections = false;
  StereoPipeline pipeline(rig, whole_frame);
  for (const double mast_yaw : {0.0, 0.7}) {
    SCOPED_TRACE("mast yaw " + std::to_string(mast_yaw));
    scene.moveMast(0.3, mast_yaw);
    cv::Mat left, right;
    scene.stereo(left, right);
    const FrameResult& r = pipeline.process(left, right, targets_, landmarks_);
    ASSERT_EQ(r.targets.size(), 3u);
    ASSERT_EQ(r.landmarks.size(), 2u);

    const cv::Mat disparity = StereoMatcher().compute(left, right);
    EXPECT_EQ(cv::norm(disparity, pipeline.disparity(), cv::NORM_INF), 0.0);
    const HsvImage hsv = HsvImage::fromRgb(left);
    int seen = 0;
    for (size_t i = 0; i < targets_.size(); ++i) {
      const Detection d = detectTarget(hsv, targets_[i], rig.camera);
      EXPECT_EQ(r.targets[i].detection.seen, d.seen) << targets_[i].name;
      if (!d.seen) {
        EXPECT_FALSE(r.targets[i].range.valid);
        continue;
      }
      ++seen;
      EXPECT_EQ(r.targets[i].detection.blob.box, d.blob.box);
      EXPECT_EQ(r.targets[i].detection.bearing, d.bearing);
      const RangeEstimate st = rangeFromStereo(disparity, d, targets_[i].size, rig);
      ASSERT_TRUE(st.valid) << targets_[i].name << ": " << st.reason;
      EXPECT_EQ(r.targets[i].range.range, st.range);
      EXPECT_EQ(r.targets[i].range.source, RangeSource::kStereo);
      // And the geometry.
      const Eigen::Vector3d p = scene.inLeftCamera(test::centreOf(*world_.find(targets_[i].name)));
      EXPECT_NEAR(r.targets[i].range.range, p.norm(),
                  0.25 * p.squaredNorm() / rig.focalBaseline() + 0.05);
    }
    EXPECT_EQ(seen, mast_yaw == 0.0 ? 3 : 0);
    for (size_t i = 0; i < landmarks_.size(); ++i) {
      const Observation o = observeLandmark(hsv, disparity, landmarks_[i], rig);
      EXPECT_EQ(r.landmarks[i].detection.seen, o.detection.seen);
      EXPECT_EQ(r.landmarks[i].detection.seen, mast_yaw != 0.0 && i == 0) << landmarks_[i].name;
      EXPECT_EQ(r.landmarks[i].range.valid, o.range.valid);
      if (o.range.valid) {
        EXPECT_EQ(r.landmarks[i].range.range, o.range.range);
      }
    }
  }
}

TEST_F(PipelineTest, DisparityOverTheDetectionsGivesTheSameRanges) {
  // The mast turned a little left: red, green and A in view.
  RoverScene scene(world_, {-6, 0, 0});
  scene.moveMast(0.3, 0.35);
  cv::Mat left, right;
  scene.stereo(left, right);
  const StereoRig& rig = scene.rig();
  PipelineParams whole_params;
  whole_params.disparity_in_detections = false;
  StereoPipeline whole(rig, whole_params);
  const PipelineParams roi_params;  // the default: over the detections
  EXPECT_TRUE(roi_params.disparity_in_detections);
  StereoPipeline roi(rig, roi_params);
  const FrameResult a = whole.process(left, right, targets_, landmarks_);
  const FrameResult& b = roi.process(left, right, targets_, landmarks_);
  int ranged = 0;
  for (const auto& [wa, wb] :
       {std::pair{&a.targets, &b.targets}, std::pair{&a.landmarks, &b.landmarks}}) {
    for (size_t i = 0; i < wa->size(); ++i) {
      const Observation& oa = (*wa)[i];
      const Observation& ob = (*wb)[i];
      EXPECT_EQ(oa.detection.seen, ob.detection.seen) << oa.detection.name;
      if (!oa.detection.seen) continue;
      ASSERT_TRUE(oa.stereo.valid && ob.stereo.valid) << oa.detection.name;
      EXPECT_NEAR(ob.range.range, oa.range.range, 0.01 * oa.range.range) << oa.detection.name;
      ++ranged;
    }
  }
  EXPECT_EQ(ranged, 3);
  // Outside the boxes (grown by the margin) there is no disparity.
  cv::Mat inside(left.size(), CV_8UC1, cv::Scalar(0));
  for (const auto* list : {&b.targets, &b.landmarks}) {
    for (const Observation& o : *list) {
      if (!o.detection.seen) continue;
      cv::Rect box = o.detection.blob.box;
      box -= cv::Point(roi_params.roi_margin, roi_params.roi_margin);
      box += cv::Size(2 * roi_params.roi_margin, 2 * roi_params.roi_margin);
      inside(box & cv::Rect(0, 0, left.cols, left.rows)).setTo(255);
    }
  }
  const cv::Mat valid_outside = (roi.disparity() >= 0) & (inside == 0);
  EXPECT_EQ(cv::countNonZero(valid_outside), 0);
  EXPECT_GT(cv::countNonZero(whole.disparity() >= 0), 10 * cv::countNonZero(roi.disparity() >= 0));
}

TEST_F(PipelineTest, SemiGlobalMatchingRangesTheTargetsToo) {
  RoverScene scene(world_, {-6, 0, 0});
  scene.moveMast(0.3, 0.0);
  cv::Mat left, right;
  scene.stereo(left, right);
  const StereoRig& rig = scene.rig();
  PipelineParams p;
  p.stereo.matcher = Matcher::kSemiGlobal;
  p.stereo.block_size = 5;
  StereoPipeline pipeline(rig, p);
  const FrameResult& r = pipeline.process(left, right, targets_, {});
  EXPECT_TRUE(r.landmarks.empty());
  for (size_t i = 0; i < targets_.size(); ++i) {
    ASSERT_TRUE(r.targets[i].range.valid) << targets_[i].name;
    const Eigen::Vector3d p3 = scene.inLeftCamera(test::centreOf(*world_.find(targets_[i].name)));
    // Half a pixel: semi-global matching's pixel locking (stereo_test).
    EXPECT_NEAR(r.targets[i].range.range, p3.norm(),
                0.5 * p3.squaredNorm() / rig.focalBaseline() + 0.05)
        << targets_[i].name;
  }
}

TEST_F(PipelineTest, OutsideDataIsRefusedBeforeAnyWork) {
  const StereoRig rig = test::roverRig();
  StereoPipeline pipeline(rig);
  const cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar::all(80));
  EXPECT_EQ(messageOf([&] { pipeline.process(rgb, rgb, targets_, landmarks_); }), "");
  EXPECT_NE(messageOf([&] {
              pipeline.process(cv::Mat(480, 640, CV_8UC1), rgb, targets_, {});
            }).find("left image must be CV_8UC3"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              pipeline.process(rgb, cv::Mat(240, 320, CV_8UC3), targets_, {});
            }).find("right image is 320 x 240"),
            std::string::npos);
  std::vector<TargetDescriptor> bad = targets_;
  bad[1].colour.hue_min = -5;
  EXPECT_NE(messageOf([&] { pipeline.process(rgb, rgb, bad, {}); }).find("target 'green_target'"),
            std::string::npos);
  PipelineParams p;
  p.roi_margin = -1;
  EXPECT_NE(messageOf([&] { StereoPipeline(rig, p); }).find("roi_margin"), std::string::npos);
  p = {};
  p.stereo.num_disparities = 0;
  EXPECT_NE(messageOf([&] { StereoPipeline(rig, p); }).find("num_disparities"), std::string::npos);
  EXPECT_NE(messageOf([&] {
              StereoPipeline(StereoRig{rig.camera, 0});
            }).find("baseline"),
            std::string::npos);
}

}  // namespace
}  // namespace sstar::vision
