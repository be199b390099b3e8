#include "sstar_vision/range.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "checks.h"
#include "sstar_vision/stereo.h"

namespace sstar::vision {

using detail::fail;

const char* rangeSourceName(RangeSource source) {
  switch (source) {
    case RangeSource::kNone:
      return "none";
    case RangeSource::kStereo:
      return "stereo";
    case RangeSource::kApparentSize:
      return "apparent size";
  }
  return "?";
}

void RangeParams::validate() const {
  detail::requireIntRange(min_samples, 1, 100000000, "range min_samples");
  detail::requireRange(min_valid_fraction, 0.0, 1.0, "range min_valid_fraction");
  detail::requireIntRange(erode, 0, 100, "range erode (px)");
  detail::requireRange(min_depth, 0.0, 1e6, "range min_depth (m)");
  detail::requireRange(max_depth, min_depth, 1e6, "range max_depth (m)");
}

namespace {

/// The detection's line of sight as a ray with Z = 1 (optical frame).
cv::Vec3d lineOfSight(const Detection& d) {
  // Unit vector (-sin b cos e, -sin e, cos b cos e), divided by its Z.
  return {-std::tan(d.bearing), -std::tan(d.elevation) / std::cos(d.bearing), 1.0};
}

/// |line of sight|: the range of a point of depth 1 on it.
double rayLength(const Detection& d) {
  const cv::Vec3d r = lineOfSight(d);
  return std::sqrt(r.dot(r));
}

RangeEstimate invalid(RangeSource source, const char* reason) {
  RangeEstimate e;
  e.source = source;
  e.reason = reason;
  return e;
}

void checkBlob(const Detection& d, const Intrinsics& k) {
  if (!std::isfinite(d.bearing) || !std::isfinite(d.elevation) ||
      std::fabs(d.bearing) >= M_PI / 2 || std::fabs(d.elevation) >= M_PI / 2) {
    fail("detection '", d.name, "': its bearing (", d.bearing, ") and elevation (", d.elevation,
         ") must be finite and within (-pi/2, pi/2)");
  }
  if (!(d.angular_width >= 0 && d.angular_width < M_PI) ||
      !(d.angular_height >= 0 && d.angular_height < M_PI)) {
    fail("detection '", d.name, "': its angular width (", d.angular_width, ") and height (",
         d.angular_height, ") must be in [0, pi)");
  }
  const cv::Rect image(0, 0, k.width, k.height);
  const cv::Rect& box = d.blob.box;
  if (box.empty() || (box & image) != box) {
    fail("detection '", d.name, "': its box (", box.x, ", ", box.y, ", ", box.width, " x ",
         box.height, ") is not inside the ", k.width, " x ", k.height, " image");
  }
  if (!d.blob.mask.empty() && (d.blob.mask.type() != CV_8UC1 || d.blob.mask.size() != box.size())) {
    fail("detection '", d.name, "': its mask must be CV_8UC1 of its box's size (", box.width, " x ",
         box.height, "), found ", detail::typeName(d.blob.mask.type()), " ", d.blob.mask.cols,
         " x ", d.blob.mask.rows);
  }
}

}  // namespace

RangeEstimate rangeFromStereo(const cv::Mat& disparity, const Detection& d,
                              const PhysicalSize& size, const StereoRig& rig,
                              const RangeParams& params) {
  rig.validate();
  params.validate();
  size.validate("target '" + d.name + "'");
  detail::requireImage(disparity, "disparity image", CV_32FC1);
  const Intrinsics& k = rig.camera;
  if (disparity.cols != k.width || disparity.rows != k.height) {
    fail("the disparity image is ", disparity.cols, " x ", disparity.rows,
         " but the camera's intrinsics are for ", k.width, " x ", k.height);
  }
  if (!d.seen) return invalid(RangeSource::kStereo, "not seen");
  checkBlob(d, k);
  const cv::Rect& box = d.blob.box;
  cv::Mat mask;
  if (d.blob.mask.empty()) {
    mask = cv::Mat(box.size(), CV_8UC1, cv::Scalar(255));
  } else {
    mask = d.blob.mask;
  }
  if (params.erode > 0) {
    cv::Mat eroded;
    const int s = 2 * params.erode + 1;
    cv::erode(mask, eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(s, s)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    if (cv::countNonZero(eroded) > 0) mask = eroded;  // a thin blob keeps its pixels
  }
  // Each valid pixel is a point S of the surface (optical frame); the
  // reference point lies on the detection's line of sight (unit vector c).
  // A sphere of radius r: the centre is at t + sqrt(r^2 - e^2) along it,
  // where t = S . c and e is S's distance from the line. An upright
  // cylinder: the same in the horizontal (x, z) plane for its axis. A flat
  // face: its depth, along the line.
  const double fb = rig.focalBaseline();
  const double r = size.width / 2;
  const cv::Vec3d ray_c = lineOfSight(d);
  const double len_c = std::sqrt(ray_c.dot(ray_c));
  const cv::Vec3d c = ray_c / len_c;
  const double len_h = std::hypot(ray_c[0], 1.0);
  const double ch_x = ray_c[0] / len_h, ch_z = 1.0 / len_h;
  std::vector<float> disparities, ranges;
  int pixels = 0;
  for (int row = 0; row < box.height; ++row) {
    const auto* m = mask.ptr<uchar>(row);
    const auto* dp = disparity.ptr<float>(box.y + row) + box.x;
    for (int col = 0; col < box.width; ++col) {
      if (m[col] == 0) continue;
      ++pixels;
      const float dv = dp[col];
      if (!(std::isfinite(dv) && dv > 0.0F)) continue;
      const double z = fb / dv;
      const cv::Vec3d p = k.ray(box.x + col, box.y + row) * z;
      double range = 0;
      if (size.shape == Shape::kSphere) {
        const double t = p.dot(c);
        const double e2 = std::max(0.0, p.dot(p) - t * t);
        range = t + std::sqrt(std::max(0.0, r * r - e2));
      } else if (size.shape == Shape::kUprightCylinder) {
        const double t = p[0] * ch_x + p[2] * ch_z;
        const double e2 = std::max(0.0, p[0] * p[0] + p[2] * p[2] - t * t);
        range = (t + std::sqrt(std::max(0.0, r * r - e2))) * len_c / len_h;
      } else {
        range = z * len_c;
      }
      disparities.push_back(dv);
      ranges.push_back(static_cast<float>(range));
    }
  }
  RangeEstimate e;
  e.source = RangeSource::kStereo;
  e.samples = static_cast<int>(disparities.size());
  if (e.samples < params.min_samples) {
    e.reason = "too few valid disparities";
    return e;
  }
  if (e.samples < params.min_valid_fraction * pixels) {
    e.reason = "too small a fraction of the blob has a disparity";
    return e;
  }
  const auto mid = static_cast<long>(disparities.size() / 2);
  std::nth_element(disparities.begin(), disparities.begin() + mid, disparities.end());
  e.disparity = disparities[mid];
  for (float& v : disparities) v = std::fabs(v - static_cast<float>(e.disparity));
  std::nth_element(disparities.begin(), disparities.begin() + mid, disparities.end());
  e.spread = disparities[mid];
  e.depth = fb / e.disparity;
  if (e.depth < params.min_depth || e.depth > params.max_depth) {
    e.reason = "the depth is outside [min_depth, max_depth]";
    return e;
  }
  std::nth_element(ranges.begin(), ranges.begin() + mid, ranges.end());
  e.range = ranges[mid];
  e.valid = true;
  return e;
}

RangeEstimate rangeFromSize(const Detection& d, const PhysicalSize& size, const Intrinsics& k) {
  k.validate();
  size.validate("target '" + d.name + "'");
  if (!d.seen) return invalid(RangeSource::kApparentSize, "not seen");
  checkBlob(d, k);
  RangeEstimate e;
  e.source = RangeSource::kApparentSize;
  const cv::Rect& box = d.blob.box;
  const double ray = rayLength(d);
  if (size.shape == Shape::kSphere) {
    if (!(size.width > 0)) return invalid(RangeSource::kApparentSize, "the size is unknown");
    // The sphere fills a cone of half-angle a about its centre's line of
    // sight. Along that line's column its elevations span 2a; its
    // bearings span more, by 1 / cos(elevation), away from the horizon.
    double half = 0;
    if (!d.cut_horizontally) {
      half = std::max(
          half, std::asin(std::min(1.0, std::sin(d.angular_width / 2) * std::cos(d.elevation))));
    }
    if (!d.cut_vertically) half = std::max(half, d.angular_height / 2);
    if (!(half > 0)) return invalid(RangeSource::kApparentSize, "cut off by the image's edge");
    e.range = size.width / 2 / std::sin(half);
    e.depth = e.range / ray;
  } else {
    // From the height, the depth is the front's (the top and bottom rims
    // nearest the camera); from the width, a flat face's, or a cylinder's
    // axis from the bearings of its silhouette.
    double offset = 0;
    if (size.height > 0 && !d.cut_vertically) {
      e.depth = k.fy * size.height / box.height;
      if (size.shape == Shape::kUprightCylinder) offset = size.width / 2;
    } else if (size.width > 0 && !d.cut_horizontally) {
      if (size.shape == Shape::kUprightCylinder) {
        // The silhouette's bearings are asin(r / D) either side of the
        // axis, D its horizontal distance.
        const cv::Vec3d los = lineOfSight(d);
        const double len_h = std::hypot(los[0], 1.0);
        const double horizontal = size.width / 2 / std::sin(d.angular_width / 2);
        e.depth = horizontal / len_h;
        e.range = horizontal * ray / len_h;
        e.valid = true;
        return e;
      }
      e.depth = k.fx * size.width / box.width;
    } else if (size.height > 0 || size.width > 0) {
      return invalid(RangeSource::kApparentSize, "cut off by the image's edge");
    } else {
      return invalid(RangeSource::kApparentSize, "the size is unknown");
    }
    e.range = e.depth * ray + offset;
  }
  e.valid = true;
  return e;
}

Observation observe(const Detection& detection, const cv::Mat& disparity, const PhysicalSize& size,
                    const StereoRig& rig, const RangeParams& params) {
  Observation o;
  o.detection = detection;
  if (disparity.empty()) {
    rig.validate();
    params.validate();
    o.stereo.source = RangeSource::kStereo;
    o.stereo.reason = "no disparity image";
  } else {
    o.stereo = rangeFromStereo(disparity, detection, size, rig, params);
  }
  o.from_size = rangeFromSize(detection, size, rig.camera);
  o.range = o.stereo.valid ? o.stereo : o.from_size;
  return o;
}

}  // namespace sstar::vision
