// Colour classes and blobs: a range of hue, saturation and value that a
// target's pixels fall in, the HSV image they are looked up in, and the
// connected regions (blobs) of the pixels that match. Plain C++17 with
// OpenCV, no ROS.
#ifndef SSTAR_VISION_COLOUR_H
#define SSTAR_VISION_COLOUR_H

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sstar::vision {

/// How far a surface's observed colour may stray from its paint, for
/// ColourRange::around(). Lighting scales a colour's value (the simulator's
/// lights are white: c * (ambient + sum of intensity * cos)), keeps its hue
/// and saturation, and 8-bit rounding moves both a little on dark pixels.
struct ColourTolerance {
  double hue = 12.0;         // degrees either side
  double saturation = 0.35;  // saturation down to s * (1 - this), up to 1
  double min_light = 0.2;    // the darkest lighting factor (value >= v * min_light)
  double max_light = 1.2;    // the brightest (value <= v * max_light + value_slack)
  double value_slack = 0.1;  // added to the value's upper bound (dark paints such as black)
  double grey = 0.2;         // paints with saturation below this are achromatic: any hue,
                             // saturation up to s + this
};

/// A box in HSV space. Hue in degrees [0, 360]; when hue_min > hue_max the
/// range wraps through 0 (red: 340 to 20). Saturation and value in [0, 1]
/// (HSV of RGB scaled to [0, 1]: value = max(r, g, b), saturation =
/// (max - min) / max).
struct ColourRange {
  double hue_min = 0, hue_max = 360;
  double sat_min = 0, sat_max = 1;
  double val_min = 0, val_max = 1;

  /// Throws std::invalid_argument (naming `what`, e.g. "target 'red'
  /// colour") unless every bound is finite and in range and min <= max for
  /// saturation and value.
  void validate(const std::string& what) const;
  /// Whether a colour (hue in degrees, saturation and value in [0, 1]) is
  /// inside.
  bool contains(double hue, double sat, double val) const;
  /// The range of the colours a surface painted in linear RGB (r, g, b),
  /// each in [0, 1] (a world file's `colour`), shows under the tolerance.
  /// Throws std::invalid_argument for components outside [0, 1] or NaN, or
  /// an unusable tolerance.
  static ColourRange around(double r, double g, double b, const ColourTolerance& tolerance = {});
};

/// Hue (degrees), saturation and value ([0, 1]) of an RGB colour in [0, 1].
cv::Vec3d rgbToHsv(double r, double g, double b);

/// An RGB image in HSV, converted once and looked up by any number of
/// colour ranges. Stored as OpenCV's 8-bit full-range HSV (hue 0..255 for
/// 0..360 degrees), so hue is resolved to 1.4 degrees.
class HsvImage {
 public:
  HsvImage() = default;
  /// Throws std::invalid_argument unless `rgb` is a non-empty CV_8UC3 image.
  static HsvImage fromRgb(const cv::Mat& rgb);
  /// The same, reusing this object's buffer.
  void assign(const cv::Mat& rgb);

  const cv::Mat& mat() const { return hsv_; }
  int width() const { return hsv_.cols; }
  int height() const { return hsv_.rows; }
  bool empty() const { return hsv_.empty(); }

  /// CV_8UC1, 255 where the pixel is in `range`. `roi` limits the lookup
  /// (pixels outside are 0); an empty rect = the whole image.
  cv::Mat mask(const ColourRange& range, const cv::Rect& roi = cv::Rect()) const;
  /// The same into `out`.
  void mask(const ColourRange& range, cv::Mat& out, const cv::Rect& roi = cv::Rect()) const;

 private:
  cv::Mat hsv_;
};

/// A connected region of a mask (8-connected).
struct Blob {
  int area = 0;          // pixels
  cv::Rect box;          // bounding box (px)
  cv::Point2d centroid;  // mean of its pixels' (u, v)
  cv::Mat mask;          // CV_8UC1 of box's size, 255 on the blob's own pixels
};

/// The blobs of `mask` (CV_8UC1, non-zero = set) with at least `min_area`
/// pixels, largest first; at most `max_blobs` of them. Throws
/// std::invalid_argument for a mask of another type, an empty mask,
/// min_area < 1 or max_blobs < 1.
std::vector<Blob> findBlobs(const cv::Mat& mask, int min_area, int max_blobs = 16);

}  // namespace sstar::vision

#endif  // SSTAR_VISION_COLOUR_H
