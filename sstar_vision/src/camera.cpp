#include "sstar_vision/camera.h"

#include <cmath>

#include "checks.h"

namespace sstar::vision {

using detail::fail;
using detail::requireRange;

namespace {
constexpr int kMaxImageSide = 16384;
}

Intrinsics Intrinsics::fromHfov(double hfov, int width, int height) {
  requireRange(hfov, 1e-6, M_PI - 1e-6, "hfov (rad)");
  detail::requireIntRange(width, 1, kMaxImageSide, "image width");
  detail::requireIntRange(height, 1, kMaxImageSide, "image height");
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = (width / 2.0) / std::tan(hfov / 2.0);
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

void Intrinsics::validate() const {
  detail::requireIntRange(width, 1, kMaxImageSide, "camera width");
  detail::requireIntRange(height, 1, kMaxImageSide, "camera height");
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy) || fx > 1e6 || fy > 1e6) {
    fail("camera focal lengths must be finite in (0, 1e6] px, found fx = ", fx, ", fy = ", fy);
  }
  requireRange(cx, -2.0 * width, 2.0 * width, "camera cx (px)");
  requireRange(cy, -2.0 * height, 2.0 * height, "camera cy (px)");
}

void Intrinsics::checkImage(const cv::Mat& image, const std::string& what, bool allow_grey,
                            bool allow_colour) const {
  if (allow_grey && allow_colour) {
    detail::requireImage(image, what, CV_8UC3, CV_8UC1);
  } else if (allow_colour) {
    detail::requireImage(image, what, CV_8UC3);
  } else {
    detail::requireImage(image, what, CV_8UC1);
  }
  if (image.cols != width || image.rows != height) {
    fail(what, " is ", image.cols, " x ", image.rows, " but the camera's intrinsics are for ",
         width, " x ", height);
  }
}

double Intrinsics::bearing(double u) const { return -std::atan((u - cx) / fx); }

double Intrinsics::elevation(double u, double v) const {
  return std::atan2(-(v - cy) / fy, std::hypot(1.0, (u - cx) / fx));
}

double Intrinsics::angularWidth(double u0, double u1) const {
  return std::atan((u1 + 0.5 - cx) / fx) - std::atan((u0 - 0.5 - cx) / fx);
}

double Intrinsics::angularHeight(double v0, double v1, double u) const {
  return elevation(u, v0 - 0.5) - elevation(u, v1 + 0.5);
}

cv::Vec3d Intrinsics::ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }

double Intrinsics::hfov() const {
  return std::atan((width - 0.5 - cx) / fx) - std::atan((-0.5 - cx) / fx);
}

void StereoRig::validate() const {
  camera.validate();
  requireRange(baseline, 1e-6, 100.0, "stereo baseline (m)");
}

}  // namespace sstar::vision
