#include "sstar_vision/stereo.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

void StereoParams::validate() const {
  detail::requireIntRange(min_disparity, 0, 1024, "stereo min_disparity (px)");
  detail::requireIntRange(num_disparities, 16, 512, "stereo num_disparities (px)");
  if (num_disparities % 16 != 0) {
    fail("stereo num_disparities must be a multiple of 16, found ", num_disparities);
  }
  if (block_size % 2 == 0) fail("stereo block_size must be odd, found ", block_size);
  if (matcher == Matcher::kBlockMatching) {
    detail::requireIntRange(block_size, 5, 255, "stereo block_size (px) for block matching");
    detail::requireIntRange(texture_threshold, 0, 1 << 20, "stereo texture_threshold");
  } else if (matcher == Matcher::kSemiGlobal) {
    detail::requireIntRange(block_size, 1, 31, "stereo block_size (px) for semi-global matching");
    if (p1 != 0 || p2 != 0) {
      if (!(p1 > 0 && p2 > p1 && p2 <= 100000000)) {
        fail("stereo p1 and p2 must both be 0 (defaults) or 0 < p1 < p2 <= 1e8, found p1 = ", p1,
             ", p2 = ", p2);
      }
    }
    const int mode = static_cast<int>(sgbm_mode);
    if (mode < 0 || mode > 3) fail("stereo sgbm_mode is not a known mode (", mode, ")");
  } else {
    fail("stereo matcher is not a known matcher (", static_cast<int>(matcher), ")");
  }
  detail::requireIntRange(uniqueness_ratio, 0, 100, "stereo uniqueness_ratio (%)");
  detail::requireIntRange(speckle_window, 0, 1 << 20, "stereo speckle_window (px)");
  detail::requireRange(speckle_range, 0.0, 64.0, "stereo speckle_range (px)");
  detail::requireIntRange(disp12_max_diff, -1, 512, "stereo disp12_max_diff (px)");
  detail::requireIntRange(pre_filter_cap, 1, 63, "stereo pre_filter_cap");
}

struct StereoMatcher::Impl {
  cv::Ptr<cv::StereoBM> bm;
  cv::Ptr<cv::StereoSGBM> sgbm;
  cv::Mat grey_left, grey_right;  // RGB input taken to grey
  cv::Mat crop_left, crop_right;  // computeRoi's crops
  cv::Mat raw;                    // CV_16S, disparity * 16
  cv::Mat crop_out;               // computeRoi's result on the crop
};

StereoMatcher::StereoMatcher(const StereoParams& params) : params_(params), impl_(new Impl) {
  params_.validate();
  const StereoParams& p = params_;
  if (p.matcher == Matcher::kBlockMatching) {
    impl_->bm = cv::StereoBM::create(p.num_disparities, p.block_size);
    impl_->bm->setMinDisparity(p.min_disparity);
    impl_->bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
    impl_->bm->setPreFilterCap(p.pre_filter_cap);
    impl_->bm->setTextureThreshold(p.texture_threshold);
    impl_->bm->setUniquenessRatio(p.uniqueness_ratio);
    impl_->bm->setSpeckleWindowSize(p.speckle_window);
    // StereoBM filters speckles on its 1/16 px fixed-point output and does
    // not scale the range itself (StereoSGBM does).
    impl_->bm->setSpeckleRange(static_cast<int>(std::lround(p.speckle_range * 16)));
    impl_->bm->setDisp12MaxDiff(p.disp12_max_diff);
  } else {
    const int area = p.block_size * p.block_size;
    const int p1 = p.p1 != 0 ? p.p1 : 8 * area;
    const int p2 = p.p2 != 0 ? p.p2 : 32 * area;
    int mode = cv::StereoSGBM::MODE_SGBM;
    switch (p.sgbm_mode) {
      case SgbmMode::kFivePaths:
        mode = cv::StereoSGBM::MODE_SGBM;
        break;
      case SgbmMode::kEightPaths:
        mode = cv::StereoSGBM::MODE_HH;
        break;
      case SgbmMode::kThreeWay:
        mode = cv::StereoSGBM::MODE_SGBM_3WAY;
        break;
      case SgbmMode::kFourPaths:
        mode = cv::StereoSGBM::MODE_HH4;
        break;
    }
    impl_->sgbm = cv::StereoSGBM::create(p.min_disparity, p.num_disparities, p.block_size, p1, p2,
                                         p.disp12_max_diff, p.pre_filter_cap, p.uniqueness_ratio,
                                         p.speckle_window,
                                         static_cast<int>(std::lround(p.speckle_range)), mode);
  }
}

StereoMatcher::~StereoMatcher() = default;
StereoMatcher::StereoMatcher(StereoMatcher&&) noexcept = default;
StereoMatcher& StereoMatcher::operator=(StereoMatcher&&) noexcept = default;

void StereoMatcher::check(const cv::Mat& left, const cv::Mat& right) const {
  detail::requireImage(left, "left image", CV_8UC1, CV_8UC3);
  detail::requireImage(right, "right image", CV_8UC1, CV_8UC3);
  detail::requireSameSize(left, "the left image", right, "the right image");
  if (left.type() != right.type()) {
    fail("the left image (", detail::typeName(left.type()), ") and the right image (",
         detail::typeName(right.type()), ") must have the same type");
  }
  const int min_cols = params_.min_disparity + params_.num_disparities + params_.block_size;
  if (left.cols < min_cols || left.rows < params_.block_size) {
    fail("stereo images of ", left.cols, " x ", left.rows, " are too small for min_disparity ",
         params_.min_disparity, " + num_disparities ", params_.num_disparities, " and block_size ",
         params_.block_size, ": at least ", min_cols, " x ", params_.block_size, " needed");
  }
}

void StereoMatcher::match(const cv::Mat& left, const cv::Mat& right, cv::Mat& out) {
  // Both matchers are given grey images: StereoBM takes nothing else, and
  // SGBM on three channels costs three times as much for little gain here.
  const cv::Mat* l = &left;
  const cv::Mat* r = &right;
  if (left.channels() == 3) {
    cv::cvtColor(left, impl_->grey_left, cv::COLOR_RGB2GRAY);
    cv::cvtColor(right, impl_->grey_right, cv::COLOR_RGB2GRAY);
    l = &impl_->grey_left;
    r = &impl_->grey_right;
  }
  if (impl_->bm) {
    impl_->bm->compute(*l, *r, impl_->raw);
  } else {
    impl_->sgbm->compute(*l, *r, impl_->raw);
  }
  out.create(left.size(), CV_32FC1);
  const int invalid_below = params_.min_disparity * 16;
  for (int row = 0; row < impl_->raw.rows; ++row) {
    const auto* in = impl_->raw.ptr<int16_t>(row);
    auto* o = out.ptr<float>(row);
    for (int col = 0; col < impl_->raw.cols; ++col) {
      o[col] = in[col] < invalid_below ? kInvalidDisparity : static_cast<float>(in[col]) / 16.0F;
    }
  }
}

cv::Mat StereoMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat out;
  compute(left, right, out);
  return out;
}

void StereoMatcher::compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& out) {
  check(left, right);
  match(left, right, out);
}

void StereoMatcher::computeRoi(const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi,
                               cv::Mat& out) {
  computeRegions(left, right, std::vector<cv::Rect>{roi}, out);
}

void StereoMatcher::computeRegions(const cv::Mat& left, const cv::Mat& right,
                                   const std::vector<cv::Rect>& rois, cv::Mat& out) {
  check(left, right);
  out.create(left.size(), CV_32FC1);
  out.setTo(kInvalidDisparity);
  const cv::Rect image(0, 0, left.cols, left.rows);
  for (const cv::Rect& roi : rois) {
    const cv::Rect want = roi & image;
    if (want.empty()) continue;
    // The crop: the search reaches min_disparity + num_disparities - 1
    // columns to the left of a pixel, the block half a block around it,
    // and the prefilter a few pixels more.
    const int half = params_.block_size / 2 + 4;
    const int reach = params_.min_disparity + params_.num_disparities + half;
    int x0 = std::max(0, want.x - reach);
    int x1 = std::min(left.cols, want.x + want.width + half);
    int y0 = std::max(0, want.y - half);
    int y1 = std::min(left.rows, want.y + want.height + half);
    // The matchers need a crop at least as large as check() asks of whole
    // images; grow it inside the image (check() made sure that fits).
    const int min_cols = params_.min_disparity + params_.num_disparities + params_.block_size;
    if (x1 - x0 < min_cols) {
      x1 = std::min(left.cols, x0 + min_cols);
      x0 = std::max(0, x1 - min_cols);
    }
    if (y1 - y0 < params_.block_size) {
      y1 = std::min(left.rows, y0 + params_.block_size);
      y0 = std::max(0, y1 - params_.block_size);
    }
    const cv::Rect crop(x0, y0, x1 - x0, y1 - y0);
    left(crop).copyTo(impl_->crop_left);
    right(crop).copyTo(impl_->crop_right);
    match(impl_->crop_left, impl_->crop_right, impl_->crop_out);
    const cv::Rect inside(want.x - x0, want.y - y0, want.width, want.height);
    impl_->crop_out(inside).copyTo(out(want));
  }
}

cv::Mat depthFromDisparity(const cv::Mat& disparity, double fx, double baseline) {
  detail::requireImage(disparity, "disparity image", CV_32FC1);
  detail::requireRange(fx, 1e-9, 1e6, "fx (px)");
  detail::requireRange(baseline, 1e-9, 100.0, "stereo baseline (m)");
  const auto fb = static_cast<float>(fx * baseline);
  cv::Mat depth(disparity.size(), CV_32FC1);
  for (int row = 0; row < disparity.rows; ++row) {
    const auto* d = disparity.ptr<float>(row);
    auto* z = depth.ptr<float>(row);
    for (int col = 0; col < disparity.cols; ++col) {
      if (!(d[col] >= 0.0F)) {  // invalid, or NaN
        z[col] = std::numeric_limits<float>::quiet_NaN();
      } else if (d[col] == 0.0F) {
        z[col] = std::numeric_limits<float>::infinity();
      } else {
        z[col] = fb / d[col];
      }
    }
  }
  return depth;
}

double depthFromDisparity(double disparity, double fx, double baseline) {
  if (std::isnan(disparity)) fail("disparity must not be NaN");
  detail::requireRange(fx, 1e-9, 1e6, "fx (px)");
  detail::requireRange(baseline, 1e-9, 100.0, "stereo baseline (m)");
  if (disparity < 0) return std::numeric_limits<double>::quiet_NaN();
  if (disparity == 0) return std::numeric_limits<double>::infinity();
  return fx * baseline / disparity;
}

}  // namespace sstar::vision
