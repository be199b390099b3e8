#include "sstar_vision/laplacian.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

void LaplacianParams::validate() const {
  detail::requireRange(blur_sigma, 0.0, 20.0, "Laplacian blur_sigma (px)");
  if (aperture != 1 && aperture != 3 && aperture != 5 && aperture != 7) {
    fail("Laplacian aperture must be 1, 3, 5 or 7, found ", aperture);
  }
}

cv::Mat laplacian(const cv::Mat& image, const LaplacianParams& params) {
  params.validate();
  detail::requireImage(image, "Laplacian input image", CV_8UC1, CV_8UC3);
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
  } else {
    grey = image;
  }
  // Blur a float copy: blurring in 8 bits would quantise the smoothed image.
  cv::Mat source;
  grey.convertTo(source, CV_32F);
  if (params.blur_sigma > 0) {
    cv::GaussianBlur(source, source, cv::Size(0, 0), params.blur_sigma, params.blur_sigma,
                     cv::BORDER_REFLECT_101);
  }
  cv::Mat out;
  cv::Laplacian(source, out, CV_32F, params.aperture, 1.0, 0.0, cv::BORDER_REFLECT_101);
  return out;
}

cv::Mat laplacianPicture(const cv::Mat& lap, double gain) {
  detail::requireImage(lap, "Laplacian image", CV_32FC1);
  detail::requireRange(gain, 1e-9, 1000.0, "Laplacian picture gain");
  cv::Mat out;
  lap.convertTo(out, CV_8U, gain, 128.0);
  return out;
}

cv::Mat zeroCrossings(const cv::Mat& lap, double min_step) {
  detail::requireImage(lap, "Laplacian image", CV_32FC1);
  detail::requireRange(min_step, 0.0, 1e30, "zero-crossing min_step");
  cv::Mat out = cv::Mat::zeros(lap.size(), CV_8UC1);
  const auto mark = [&](int r0, int c0, int r1, int c1) {
    const float a = lap.at<float>(r0, c0);
    const float b = lap.at<float>(r1, c1);
    if (!((a < 0 && b > 0) || (a > 0 && b < 0))) return;
    if (std::fabs(a - b) < min_step) return;
    if (std::fabs(a) <= std::fabs(b)) {
      out.at<uchar>(r0, c0) = 255;
    } else {
      out.at<uchar>(r1, c1) = 255;
    }
  };
  for (int r = 0; r < lap.rows; ++r) {
    for (int c = 0; c < lap.cols; ++c) {
      if (c + 1 < lap.cols) mark(r, c, r, c + 1);
      if (r + 1 < lap.rows) mark(r, c, r + 1, c);
    }
  }
  return out;
}

}  // namespace sstar::vision
