#include "sstar_vision/pipeline.h"

#include "checks.h"

namespace sstar::vision {

void PipelineParams::validate() const {
  stereo.validate();
  range.validate();
  detail::requireIntRange(roi_margin, 0, 1000, "pipeline roi_margin (px)");
}

namespace {
const PipelineParams& validated(const StereoRig& rig, const PipelineParams& p) {
  rig.validate();
  p.validate();
  return p;
}
}  // namespace

StereoPipeline::StereoPipeline(const StereoRig& rig, const PipelineParams& params)
    : rig_(rig), params_(validated(rig, params)), matcher_(params.stereo) {}

const FrameResult& StereoPipeline::process(const cv::Mat& left, const cv::Mat& right,
                                           const std::vector<TargetDescriptor>& targets,
                                           const std::vector<LandmarkDescriptor>& landmarks) {
  for (const auto& t : targets) t.validate();
  for (const auto& l : landmarks) l.validate();
  rig_.camera.checkImage(left, "left image", false, true);
  rig_.camera.checkImage(right, "right image", false, true);

  hsv_.assign(left);
  std::vector<Detection> target_seen = detectTargets(hsv_, targets, rig_.camera);
  std::vector<Detection> landmark_seen;
  landmark_seen.reserve(landmarks.size());
  for (const auto& l : landmarks) landmark_seen.push_back(detectLandmark(hsv_, l, rig_.camera));

  if (params_.disparity_in_detections) {
    std::vector<cv::Rect> boxes;
    const int m = params_.roi_margin;
    for (const auto* list : {&target_seen, &landmark_seen}) {
      for (const Detection& d : *list) {
        if (d.seen)
          boxes.emplace_back(d.blob.box.x - m, d.blob.box.y - m, d.blob.box.width + 2 * m,
                             d.blob.box.height + 2 * m);
      }
    }
    matcher_.computeRegions(left, right, boxes, disparity_);
  } else {
    matcher_.compute(left, right, disparity_);
  }

  result_.targets.clear();
  result_.landmarks.clear();
  for (size_t i = 0; i < targets.size(); ++i) {
    result_.targets.push_back(
        observe(target_seen[i], disparity_, targets[i].size, rig_, params_.range));
  }
  for (size_t i = 0; i < landmarks.size(); ++i) {
    result_.landmarks.push_back(
        observe(landmark_seen[i], disparity_, landmarks[i].size, rig_, params_.range));
  }
  return result_;
}

}  // namespace sstar::vision
