// Laplacian images (thesis 2.2, figure 4, middle row): the second
// derivative of a camera image's brightness, which is zero on flat regions
// and crosses zero on edges. Plain C++17 with OpenCV, no ROS.
#ifndef SSTAR_VISION_LAPLACIAN_H
#define SSTAR_VISION_LAPLACIAN_H

#include <opencv2/core.hpp>

namespace sstar::vision {

struct LaplacianParams {
  /// The Gaussian smoothing before the Laplacian (px, standard deviation);
  /// 0 = none. Smoothing first makes it a Laplacian of Gaussian (Marr and
  /// Hildreth), whose zero crossings are the edges. In [0, 20].
  double blur_sigma = 1.0;
  /// The aperture of cv::Laplacian: 1 (the 3 x 3 four-neighbour kernel),
  /// 3, 5 or 7.
  int aperture = 1;

  /// Throws std::invalid_argument saying which field is wrong.
  void validate() const;
};

/// The Laplacian of `image` (CV_8UC1 grey, or CV_8UC3 RGB, taken to grey
/// with ITU-R 601 weights): CV_32FC1 of the same size, in grey levels per
/// px^2 (signed: positive on the dark side of an edge). Borders are
/// reflected. Throws std::invalid_argument for an empty image, another type
/// or invalid parameters.
cv::Mat laplacian(const cv::Mat& image, const LaplacianParams& params = {});

/// A Laplacian as an 8-bit picture like the thesis's figure 4: 128 + gain *
/// value, saturated (flat regions mid-grey, edges a dark and a bright
/// line). Throws std::invalid_argument unless `lap` is CV_32FC1 and gain is
/// finite in (0, 1000].
cv::Mat laplacianPicture(const cv::Mat& lap, double gain = 4.0);

/// Where the Laplacian crosses zero with a step of at least `min_step`
/// between horizontal or vertical neighbours (CV_8UC1, 255 on the pixel of
/// the pair whose value is closer to zero): the edges. Throws
/// std::invalid_argument unless `lap` is CV_32FC1 and min_step is finite
/// and >= 0.
cv::Mat zeroCrossings(const cv::Mat& lap, double min_step);

}  // namespace sstar::vision

#endif  // SSTAR_VISION_LAPLACIAN_H
