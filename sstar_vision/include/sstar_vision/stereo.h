// Stereo disparity of a rectified pair (thesis 2.2, figure 4, bottom row)
// with OpenCV's block matcher (StereoBM) or semi-global matcher
// (StereoSGBM), and depth from disparity. Plain C++17 with OpenCV, no ROS.
//
// The pair must be rectified: identical cameras, parallel optical axes, the
// right camera to the right of the left one along its x axis, so that a
// point is on the same row in both images and d = u_left - u_right >= 0.
// The simulator's stereo pair is exactly that (docs/simulator.md).
#ifndef SSTAR_VISION_STEREO_H
#define SSTAR_VISION_STEREO_H

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"

namespace sstar::vision {

/// The value of an invalid disparity pixel (no match, filtered out, or
/// outside the region asked for). Valid disparities are >= min_disparity
/// >= 0, so "less than min_disparity is invalid" (the rule of
/// stereo_msgs/DisparityImage) holds too.
constexpr float kInvalidDisparity = -1.0F;

/// Whether a disparity value is valid.
inline bool validDisparity(float d) { return d >= 0.0F; }

enum class Matcher {
  kBlockMatching,  // cv::StereoBM: sum of absolute differences over a block, fast
  kSemiGlobal,     // cv::StereoSGBM: block cost plus smoothness along paths, denser
};

/// cv::StereoSGBM's modes.
enum class SgbmMode {
  kFivePaths,   // MODE_SGBM: 5 directions, one pass (OpenCV's default)
  kEightPaths,  // MODE_HH: 8 directions, two passes, more memory
  kThreeWay,    // MODE_SGBM_3WAY: 3 directions in parallel stripes, fastest
  kFourPaths,   // MODE_HH4: 4 directions
};

/// Everything the matchers take. Defaults: the block matcher with 80
/// disparities, enough for depths from fx * B / 79 (0.84 m for the
/// simulator's rover: fx = 554.26 px, B = 0.12 m).
struct StereoParams {
  Matcher matcher = Matcher::kBlockMatching;
  int min_disparity = 0;      // px, >= 0 (parallel cameras see nothing at negative disparity)
  int num_disparities = 80;   // px, searched from min_disparity; a multiple of 16 in [16, 512]
  int block_size = 15;        // px, odd; BM: 5..255; SGBM: 1..31 (5 is typical)
  int uniqueness_ratio = 15;  // %, 0..100: the best cost must beat the second by this much
  int speckle_window = 100;   // px: connected regions of fewer pixels are invalidated; 0 = off
  double speckle_range = 2;   // px: the largest disparity change inside one region, in [0, 64]
  int disp12_max_diff = 1;    // px: left-right consistency tolerance; -1 = no check
  int pre_filter_cap = 31;    // 1..63: the clip of the prefiltered image (both matchers)
  // Block matching only.
  int texture_threshold = 10;  // >= 0: blocks with less texture than this are invalid
  // Semi-global only: the smoothness penalties for a disparity change of 1
  // and of more; 0 = 8 * block_size^2 and 32 * block_size^2 (OpenCV's
  // recommendation for one channel). P2 > P1.
  int p1 = 0, p2 = 0;
  SgbmMode sgbm_mode = SgbmMode::kFivePaths;

  /// Throws std::invalid_argument saying which field is wrong.
  void validate() const;
};

/// A configured matcher. It keeps OpenCV's matcher object and scratch
/// buffers between calls; one instance is used from one thread at a time.
class StereoMatcher {
 public:
  /// Throws std::invalid_argument for invalid parameters.
  explicit StereoMatcher(const StereoParams& params = {});
  ~StereoMatcher();
  StereoMatcher(StereoMatcher&&) noexcept;
  StereoMatcher& operator=(StereoMatcher&&) noexcept;
  StereoMatcher(const StereoMatcher&) = delete;
  StereoMatcher& operator=(const StereoMatcher&) = delete;

  const StereoParams& params() const { return params_; }

  /// The disparity of the left image (px, CV_32FC1, the left image's size;
  /// kInvalidDisparity where there is none; 1/16 px steps). Grey CV_8UC1 or
  /// RGB CV_8UC3 images; both must have the same size and type, at least
  /// min_disparity + num_disparities + block_size columns and block_size
  /// rows. Throws std::invalid_argument otherwise.
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right);
  /// The same into `out` (reused when it has the right size and type).
  void compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& out);

  /// The disparity only inside `roi` (a rectangle of the left image,
  /// clipped to it): the matcher runs on a crop holding the region plus the
  /// margins the search needs (num_disparities + min_disparity columns to
  /// the left, half a block and the prefilter's reach around), and
  /// everything outside `roi` is kInvalidDisparity. Block matching gives
  /// the same values as on the whole image except where the speckle filter
  /// sees a region cut by the crop; semi-global matching's paths start at
  /// the crop's edge, so it differs a little more. An empty `roi` (after
  /// clipping) gives an all-invalid image. Same checks as compute().
  void computeRoi(const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi, cv::Mat& out);
  /// The same for several regions, each matched on its own crop (where
  /// they overlap, the later one's values are kept).
  void computeRegions(const cv::Mat& left, const cv::Mat& right, const std::vector<cv::Rect>& rois,
                      cv::Mat& out);

 private:
  void check(const cv::Mat& left, const cv::Mat& right) const;
  void match(const cv::Mat& left, const cv::Mat& right, cv::Mat& out);

  StereoParams params_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Depth (m, along the optical axis) of a disparity image: CV_32FC1,
/// Z = fx * baseline / d; NaN where the disparity is invalid, +inf where it
/// is 0 (REP 118's depth image conventions). Throws std::invalid_argument
/// unless `disparity` is CV_32FC1 and fx and baseline are finite and > 0.
cv::Mat depthFromDisparity(const cv::Mat& disparity, double fx, double baseline);
/// One value: NaN for an invalid disparity, +inf for 0. Throws
/// std::invalid_argument for a NaN disparity or unusable fx and baseline.
double depthFromDisparity(double disparity, double fx, double baseline);

}  // namespace sstar::vision

#endif  // SSTAR_VISION_STEREO_H
