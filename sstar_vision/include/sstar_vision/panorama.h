// Panoramas (thesis 2.2 and the MAKE_PANORAMA phase of 3.1.5: "take
// snapshot; turn camera 45 degrees left; take snapshot; ..."): snapshots
// taken at known mast yaws, projected onto a cylinder about the vertical
// axis and put side by side. Plain C++17 with OpenCV, no ROS.
//
// The model: a level camera (no pitch or roll) turning about a vertical
// axis through its optical centre. The simulator's left camera sits about
// 0.1 m from the mast's yaw axis, so near things shift a little between
// snapshots (parallax: 0.1 m / distance rad); docs/vision.md, "Panorama".
#ifndef SSTAR_VISION_PANORAMA_H
#define SSTAR_VISION_PANORAMA_H

#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"

namespace sstar::vision {

/// One snapshot: an image (CV_8UC3 RGB or CV_8UC1 grey, of the camera's
/// size) and the yaw of the camera's optical axis when it was taken (rad,
/// REP 103: counter-clockwise about the vertical, e.g. the mast's yaw joint
/// angle, or that plus the rover's heading for a panorama in the world).
struct Snapshot {
  cv::Mat image;
  double yaw = 0;
};

enum class PanoramaBlend {
  kNearest,  // each pixel from the snapshot whose optical axis is nearest its yaw: no ghosts
  kFeather,  // a weighted mean, each weight its distance to its snapshot's edge: no seams
};

struct PanoramaParams {
  /// The yaw span covered, from yaw_left (column 0's left edge) down to
  /// yaw_right (the last column's right edge); yaw_left > yaw_right, at
  /// most 2 pi apart. Both NaN (the default): from the snapshots, their
  /// highest yaw plus half the field of view to their lowest minus half.
  double yaw_left = kAuto;
  double yaw_right = kAuto;
  /// The panorama's focal length (px per radian along the horizon, and its
  /// vertical scale); 0 = the camera's fx, so the horizon keeps the
  /// camera's resolution at the image centre.
  double focal = 0;
  PanoramaBlend blend = PanoramaBlend::kNearest;

  static constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();
};

/// A cylindrical panorama. Column u (centre; 0 = the leftmost column)
/// looks along yaw = yaw_left - (u + 0.5) / focal; row v along elevation
/// atan(-(v - cy) / focal). Its height is the camera's, scaled by focal /
/// fy, and cy is the camera's horizon row, scaled likewise.
struct Panorama {
  cv::Mat image;     // the snapshots' type; uncovered pixels 0
  cv::Mat coverage;  // CV_8UC1, 255 where some snapshot covers the pixel
  double yaw_left = 0;
  double focal = 0;  // px per radian
  double cy = 0;     // px, the horizon's row

  /// The yaw (rad) of column u's centre (fractional columns allowed).
  double yawOfColumn(double u) const { return yaw_left - (u + 0.5) / focal; }
  /// The column whose centre looks along `yaw`, which is taken within pi of
  /// the panorama's middle first; outside the image for yaws it does not
  /// cover.
  double columnOfYaw(double yaw) const;
  /// The elevation (rad, up positive) of row v.
  double elevationOfRow(double v) const;
  /// The yaw at the right edge of the last column.
  double yawRight() const { return yaw_left - image.cols / focal; }
};

/// Builds the panorama. Each snapshot's yaw is first unwrapped to within
/// pi of the first's, so snapshots across +-pi join up. Throws
/// std::invalid_argument when there are no snapshots (or more than 64), an
/// image is empty or not the camera's size and type, the images' types
/// differ, a yaw is not finite (or beyond 1000 rad), the span is not in (0, 2 pi] or would make
/// an image wider than 65536 px, or focal is not finite and >= 0.
Panorama buildPanorama(const std::vector<Snapshot>& snapshots, const Intrinsics& camera,
                       const PanoramaParams& params = {});

}  // namespace sstar::vision

#endif  // SSTAR_VISION_PANORAMA_H
