#include "sstar_vision/panorama.h"

#include <algorithm>
#include <cmath>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

namespace {

constexpr int kMaxSnapshots = 64;
constexpr int kMaxWidth = 65536;

/// `a` wrapped into (-pi, pi].
double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

double Panorama::columnOfYaw(double yaw) const {
  const double mid = yaw_left - image.cols / (2 * focal);
  const double y = mid + wrap(yaw - mid);
  return (yaw_left - y) * focal - 0.5;
}

double Panorama::elevationOfRow(double v) const { return std::atan(-(v - cy) / focal); }

Panorama buildPanorama(const std::vector<Snapshot>& snapshots, const Intrinsics& camera,
                       const PanoramaParams& params) {
  camera.validate();
  if (snapshots.empty()) fail("a panorama needs at least one snapshot");
  if (static_cast<int>(snapshots.size()) > kMaxSnapshots) {
    fail("a panorama takes at most ", kMaxSnapshots, " snapshots, found ", snapshots.size());
  }
  const int type = snapshots[0].image.type();
  for (size_t i = 0; i < snapshots.size(); ++i) {
    const std::string what = "snapshot " + std::to_string(i);
    camera.checkImage(snapshots[i].image, what + " image");
    if (snapshots[i].image.type() != type) {
      fail(what, " is ", detail::typeName(snapshots[i].image.type()), " but snapshot 0 is ",
           detail::typeName(type));
    }
    if (!std::isfinite(snapshots[i].yaw) || std::fabs(snapshots[i].yaw) > 1e3) {
      fail(what, " yaw must be finite, within 1000 rad, found ", snapshots[i].yaw);
    }
  }
  if (params.blend != PanoramaBlend::kNearest && params.blend != PanoramaBlend::kFeather) {
    fail("panorama blend is not a known mode (", static_cast<int>(params.blend), ")");
  }
  if (!std::isfinite(params.focal) || params.focal < 0 || params.focal > 1e6) {
    fail("panorama focal must be finite in [0, 1e6] px (0 = the camera's fx), found ",
         params.focal);
  }
  // Yaws unwrapped to within pi of the first snapshot's.
  std::vector<double> yaws;
  yaws.reserve(snapshots.size());
  for (const auto& s : snapshots) yaws.push_back(snapshots[0].yaw + wrap(s.yaw - snapshots[0].yaw));
  const double to_left_edge = std::atan((camera.cx + 0.5) / camera.fx);
  const double to_right_edge = std::atan((camera.width - 0.5 - camera.cx) / camera.fx);
  double left = params.yaw_left;
  double right = params.yaw_right;
  const bool auto_left = std::isnan(left), auto_right = std::isnan(right);
  if (auto_left != auto_right) fail("panorama yaw_left and yaw_right must be given together");
  if (auto_left) {
    left = *std::max_element(yaws.begin(), yaws.end()) + to_left_edge;
    right = *std::min_element(yaws.begin(), yaws.end()) - to_right_edge;
    right = std::max(right, left - 2 * M_PI);
  } else {
    detail::requireRange(left, -1e3, 1e3, "panorama yaw_left (rad)");
    detail::requireRange(right, -1e3, 1e3, "panorama yaw_right (rad)");
    if (!(left > right) || left - right > 2 * M_PI + 1e-9) {
      fail("panorama yaw_left (", left, ") must be above yaw_right (", right, ") by at most 2 pi");
    }
  }
  Panorama pano;
  pano.yaw_left = left;
  pano.focal = params.focal > 0 ? params.focal : camera.fx;
  const double width_f = std::ceil((left - right) * pano.focal - 1e-9);
  if (width_f > kMaxWidth) {
    fail("the panorama would be ", width_f, " px wide (more than ", kMaxWidth,
         "); use a smaller focal or span");
  }
  const int width = std::max(1, static_cast<int>(width_f));
  const double scale = pano.focal / camera.fy;
  const int height = std::max(1, static_cast<int>(std::lround(camera.height * scale)));
  if (height > kMaxWidth) fail("the panorama would be ", height, " px high; use a smaller focal");
  pano.cy = (camera.cy + 0.5) * scale - 0.5;

  const int channels = CV_MAT_CN(type);
  const bool feather = params.blend == PanoramaBlend::kFeather;
  // Nearest: the winning snapshot's weight so far. Feather: the weights' sum.
  cv::Mat best(height, width, CV_32FC1, cv::Scalar(0));
  cv::Mat sum;  // feather: the weighted sum of each channel
  if (feather) sum = cv::Mat(height, width, CV_32FC(channels), cv::Scalar::all(0));
  pano.image = cv::Mat(height, width, type, cv::Scalar::all(0));
  pano.coverage = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));

  std::vector<double> src_u(width), cos_t(width);
  for (size_t i = 0; i < snapshots.size(); ++i) {
    const cv::Mat& img = snapshots[i].image;
    // Each column's angle to this snapshot's optical axis, and the
    // snapshot's column that looks along it.
    int u0 = width, u1 = -1;
    for (int u = 0; u < width; ++u) {
      const double theta = wrap(pano.yawOfColumn(u) - yaws[i]);
      cos_t[u] = std::cos(theta);
      src_u[u] = camera.cx - camera.fx * std::tan(theta);
      if (cos_t[u] < 0.01 || src_u[u] < -0.5 || src_u[u] > camera.width - 0.5) continue;
      u0 = std::min(u0, u);
      u1 = std::max(u1, u);
    }
    for (int v = 0; v < height; ++v) {
      auto* out = pano.image.ptr<uchar>(v);
      auto* b = best.ptr<float>(v);
      auto* cover = pano.coverage.ptr<uchar>(v);
      float* acc = feather ? sum.ptr<float>(v) : nullptr;
      for (int u = u0; u <= u1; ++u) {
        const double c = cos_t[u];
        const double su = src_u[u];
        if (c < 0.01 || su < -0.5 || su > camera.width - 0.5) continue;
        const double sv = camera.cy + camera.fy * (v - pano.cy) / (pano.focal * c);
        if (sv < -0.5 || sv > camera.height - 0.5) continue;
        double w;
        if (feather) {
          w = std::max(1e-3, std::min({su + 0.5, camera.width - 0.5 - su, sv + 0.5,
                                       camera.height - 0.5 - sv}));
        } else {
          w = c;
          if (w <= b[u]) continue;
        }
        // Bilinear, the edge pixels held within half a pixel of the edge.
        const double x = std::clamp(su, 0.0, camera.width - 1.0);
        const double y = std::clamp(sv, 0.0, camera.height - 1.0);
        const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
        const int x1 = std::min(x0 + 1, camera.width - 1), y1 = std::min(y0 + 1, camera.height - 1);
        const double ax = x - x0, ay = y - y0;
        const auto* p00 = img.ptr<uchar>(y0, x0);
        const auto* p01 = img.ptr<uchar>(y0, x1);
        const auto* p10 = img.ptr<uchar>(y1, x0);
        const auto* p11 = img.ptr<uchar>(y1, x1);
        for (int ch = 0; ch < channels; ++ch) {
          const double value = (1 - ay) * ((1 - ax) * p00[ch] + ax * p01[ch]) +
                               ay * ((1 - ax) * p10[ch] + ax * p11[ch]);
          if (feather) {
            acc[u * channels + ch] += static_cast<float>(w * value);
          } else {
            out[u * channels + ch] = cv::saturate_cast<uchar>(value);
          }
        }
        if (feather) {
          b[u] += static_cast<float>(w);
        } else {
          b[u] = static_cast<float>(w);
        }
        cover[u] = 255;
      }
    }
  }
  if (feather) {
    for (int v = 0; v < height; ++v) {
      auto* out = pano.image.ptr<uchar>(v);
      const auto* b = best.ptr<float>(v);
      const auto* acc = sum.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        if (b[u] <= 0) continue;
        for (int ch = 0; ch < channels; ++ch) {
          out[u * channels + ch] = cv::saturate_cast<uchar>(acc[u * channels + ch] / b[u]);
        }
      }
    }
  }
  return pano;
}

}  // namespace sstar::vision
