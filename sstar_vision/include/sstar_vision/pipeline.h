// The per-frame stereo pipeline the vision behaviours run on every stereo
// pair (thesis 5.5.1: ScanForTarget, TrackTarget and GoToTarget read "the
// current stereo images"): the left image in HSV once, every target and
// landmark detected in it, the disparity, and each one's range. Plain C++17
// with OpenCV, no ROS.
#ifndef SSTAR_VISION_PIPELINE_H
#define SSTAR_VISION_PIPELINE_H

#include <vector>

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"
#include "sstar_vision/colour.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/range.h"
#include "sstar_vision/stereo.h"
#include "sstar_vision/target.h"

namespace sstar::vision {

struct PipelineParams {
  StereoParams stereo;  // the block matcher with 80 disparities by default
  RangeParams range;
  /// true (the default): the disparity only over the boxes of what was
  /// detected, each grown by roi_margin px (StereoMatcher::computeRegions):
  /// what the ranges need, and the same ranges (within 1%, tested), at a
  /// fraction of the cost; the rest of the disparity image is invalid.
  /// false: the disparity of the whole image (13 ms a 640 x 480 frame on
  /// one core with the block matcher, 40 ms with semi-global matching;
  /// docs/vision.md, "Performance"), for users of the whole map.
  bool disparity_in_detections = true;
  int roi_margin = 8;  // px, in [0, 1000]

  /// Throws std::invalid_argument saying which field is wrong.
  void validate() const;
};

/// One frame's results, in the descriptors' orders.
struct FrameResult {
  std::vector<Observation> targets;
  std::vector<Observation> landmarks;
};

/// Runs the pipeline on stereo pairs of one rig. It keeps its buffers (the
/// HSV image, the disparity) between frames; one instance is used from one
/// thread at a time.
class StereoPipeline {
 public:
  /// Throws std::invalid_argument for an invalid rig or parameters.
  StereoPipeline(const StereoRig& rig, const PipelineParams& params = {});

  /// One stereo pair (RGB CV_8UC3, both of the rig camera's size): detects
  /// every target and landmark in the left image, computes the disparity
  /// (of the whole image or of the detections' boxes) and ranges each one
  /// seen. Throws std::invalid_argument for images of another size or
  /// type, and for invalid descriptors (before any work is done).
  const FrameResult& process(const cv::Mat& left, const cv::Mat& right,
                             const std::vector<TargetDescriptor>& targets,
                             const std::vector<LandmarkDescriptor>& landmarks);

  /// The last frame's disparity (stereo.h) and HSV image.
  const cv::Mat& disparity() const { return disparity_; }
  const HsvImage& hsv() const { return hsv_; }
  const StereoRig& rig() const { return rig_; }
  const PipelineParams& params() const { return params_; }

 private:
  StereoRig rig_;
  PipelineParams params_;
  StereoMatcher matcher_;
  HsvImage hsv_;
  cv::Mat disparity_;
  FrameResult result_;
};

}  // namespace sstar::vision

#endif  // SSTAR_VISION_PIPELINE_H
