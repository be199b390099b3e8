#include "sstar_vision/colour.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

void ColourRange::validate(const std::string& what) const {
  const std::string w = what + " ";
  detail::requireRange(hue_min, 0.0, 360.0, (w + "hue_min (degrees)").c_str());
  detail::requireRange(hue_max, 0.0, 360.0, (w + "hue_max (degrees)").c_str());
  detail::requireRange(sat_min, 0.0, 1.0, (w + "sat_min").c_str());
  detail::requireRange(sat_max, 0.0, 1.0, (w + "sat_max").c_str());
  detail::requireRange(val_min, 0.0, 1.0, (w + "val_min").c_str());
  detail::requireRange(val_max, 0.0, 1.0, (w + "val_max").c_str());
  if (sat_min > sat_max) fail(what, ": sat_min ", sat_min, " is above sat_max ", sat_max);
  if (val_min > val_max) fail(what, ": val_min ", val_min, " is above val_max ", val_max);
}

bool ColourRange::contains(double hue, double sat, double val) const {
  const bool in_hue =
      hue_min <= hue_max ? (hue >= hue_min && hue <= hue_max) : (hue >= hue_min || hue <= hue_max);
  return in_hue && sat >= sat_min && sat <= sat_max && val >= val_min && val <= val_max;
}

cv::Vec3d rgbToHsv(double r, double g, double b) {
  const double mx = std::max({r, g, b});
  const double mn = std::min({r, g, b});
  const double diff = mx - mn;
  double h = 0;
  if (diff > 0) {
    if (mx == r) {
      h = 60.0 * (g - b) / diff;
    } else if (mx == g) {
      h = 120.0 + 60.0 * (b - r) / diff;
    } else {
      h = 240.0 + 60.0 * (r - g) / diff;
    }
    if (h < 0) h += 360.0;
  }
  const double s = mx > 0 ? diff / mx : 0.0;
  return {h, s, mx};
}

ColourRange ColourRange::around(double r, double g, double b, const ColourTolerance& tol) {
  detail::requireRange(r, 0.0, 1.0, "colour red component");
  detail::requireRange(g, 0.0, 1.0, "colour green component");
  detail::requireRange(b, 0.0, 1.0, "colour blue component");
  detail::requireRange(tol.hue, 0.0, 180.0, "colour tolerance hue (degrees)");
  detail::requireRange(tol.saturation, 0.0, 1.0, "colour tolerance saturation");
  detail::requireRange(tol.min_light, 0.0, 10.0, "colour tolerance min_light");
  detail::requireRange(tol.max_light, tol.min_light, 10.0, "colour tolerance max_light");
  detail::requireRange(tol.value_slack, 0.0, 1.0, "colour tolerance value_slack");
  detail::requireRange(tol.grey, 0.0, 1.0, "colour tolerance grey");
  const cv::Vec3d hsv = rgbToHsv(r, g, b);
  ColourRange c;
  c.val_min = std::min(1.0, hsv[2] * tol.min_light);
  c.val_max = std::min(1.0, hsv[2] * tol.max_light + tol.value_slack);
  if (hsv[1] < tol.grey) {
    c.hue_min = 0;
    c.hue_max = 360;
    c.sat_min = 0;
    c.sat_max = std::min(1.0, hsv[1] + tol.grey);
  } else {
    if (tol.hue >= 180.0) {
      c.hue_min = 0;
      c.hue_max = 360;
    } else {
      c.hue_min = std::fmod(hsv[0] - tol.hue + 360.0, 360.0);
      c.hue_max = std::fmod(hsv[0] + tol.hue, 360.0);
    }
    c.sat_min = hsv[1] * (1.0 - tol.saturation);
    c.sat_max = 1;
  }
  return c;
}

HsvImage HsvImage::fromRgb(const cv::Mat& rgb) {
  HsvImage h;
  h.assign(rgb);
  return h;
}

void HsvImage::assign(const cv::Mat& rgb) {
  detail::requireImage(rgb, "colour image", CV_8UC3);
  cv::cvtColor(rgb, hsv_, cv::COLOR_RGB2HSV_FULL);
}

namespace {

// Bytes of OpenCV's 8-bit HSV: value x of a channel with `steps` levels per
// unit is stored as round(x * steps); a bound includes the bytes within
// half a step of it.
int lowerByte(double x, double steps) { return static_cast<int>(std::ceil(x * steps - 0.5)); }
int upperByte(double x, double steps) { return static_cast<int>(std::floor(x * steps + 0.5)); }

}  // namespace

cv::Mat HsvImage::mask(const ColourRange& range, const cv::Rect& roi) const {
  cv::Mat out;
  mask(range, out, roi);
  return out;
}

void HsvImage::mask(const ColourRange& range, cv::Mat& out, const cv::Rect& roi) const {
  if (hsv_.empty()) fail("the HSV image is empty (made from no image)");
  range.validate("colour range");
  const cv::Rect all(0, 0, hsv_.cols, hsv_.rows);
  const cv::Rect r = roi.empty() ? all : (roi & all);
  out.create(hsv_.size(), CV_8UC1);
  out.setTo(0);
  if (r.empty()) return;
  const double hue_steps = 256.0 / 360.0;
  const int s0 = std::clamp(lowerByte(range.sat_min, 255), 0, 255);
  const int s1 = std::clamp(upperByte(range.sat_max, 255), 0, 255);
  const int v0 = std::clamp(lowerByte(range.val_min, 255), 0, 255);
  const int v1 = std::clamp(upperByte(range.val_max, 255), 0, 255);
  const int h0 = std::clamp(lowerByte(range.hue_min, hue_steps), 0, 255);
  const int h1 = std::clamp(upperByte(range.hue_max, hue_steps), 0, 255);
  const cv::Mat src = hsv_(r);
  cv::Mat dst = out(r);
  if (range.hue_min <= range.hue_max) {
    cv::inRange(src, cv::Scalar(h0, s0, v0), cv::Scalar(h1, s1, v1), dst);
  } else {  // wraps through 0
    cv::Mat upper;
    cv::inRange(src, cv::Scalar(h0, s0, v0), cv::Scalar(255, s1, v1), dst);
    cv::inRange(src, cv::Scalar(0, s0, v0), cv::Scalar(h1, s1, v1), upper);
    cv::bitwise_or(dst, upper, dst);
  }
}

std::vector<Blob> findBlobs(const cv::Mat& mask, int min_area, int max_blobs) {
  detail::requireImage(mask, "blob mask", CV_8UC1);
  detail::requireIntRange(min_area, 1, 1LL << 30, "blob min_area (px)");
  detail::requireIntRange(max_blobs, 1, 1 << 20, "max_blobs");
  std::vector<Blob> blobs;
  // Label only the part of the mask that has set pixels: a rare colour
  // costs a scan, not a labelling of the whole image.
  const cv::Rect area = cv::boundingRect(mask);
  if (area.empty()) return blobs;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask(area), labels, stats, centroids, 8, CV_32S);
  std::vector<int> order;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= min_area) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const int aa = stats.at<int>(a, cv::CC_STAT_AREA), ab = stats.at<int>(b, cv::CC_STAT_AREA);
    return aa != ab ? aa > ab : a < b;
  });
  if (static_cast<int>(order.size()) > max_blobs) order.resize(max_blobs);
  for (const int i : order) {
    Blob b;
    b.area = stats.at<int>(i, cv::CC_STAT_AREA);
    const cv::Rect local(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                         stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    b.box = local + area.tl();
    b.centroid =
        cv::Point2d(centroids.at<double>(i, 0) + area.x, centroids.at<double>(i, 1) + area.y);
    b.mask = labels(local) == i;
    blobs.push_back(std::move(b));
  }
  return blobs;
}

}  // namespace sstar::vision
