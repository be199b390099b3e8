// Colour targets (thesis 5.5.1: "the current target is red"): a target is
// described by data (a TargetDescriptor: its name, its colour as an HSV
// range, its smallest blob, its shape and size) and found in a camera image
// as the largest blob of its colour, with the blob's centroid, bearing,
// elevation and apparent size. Plain C++17 with OpenCV, no ROS.
#ifndef SSTAR_VISION_TARGET_H
#define SSTAR_VISION_TARGET_H

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"
#include "sstar_vision/colour.h"

namespace sstar::vision {

/// What a target looks like in space, for ranges (range.h).
enum class Shape {
  kFlat,             // a flat face towards the camera: the range is to the face
  kSphere,           // a ball: the range is to its centre
  kUprightCylinder,  // a pillar standing on the ground: the range is to its axis
};

/// A target's shape and size (m); 0 = unknown. A sphere's size is its
/// diameter (`width`; its height is the same); a cylinder's its diameter
/// and height; a flat face's width and height.
struct PhysicalSize {
  Shape shape = Shape::kFlat;
  double width = 0;
  double height = 0;

  /// Throws std::invalid_argument (naming `what`) for a size that is NaN,
  /// negative or above 1000 m, or an unknown shape.
  void validate(const std::string& what) const;
};

/// Where something was seen in one image. The angles are in the camera's
/// frame (camera.h): bearing from the optical axis, positive to the left;
/// elevation positive up. Its line of sight is halfway, in angle, between
/// the edges of its bounding box, left and right and then top and bottom
/// along that line's column: the silhouettes of spheres and upright
/// cylinders are symmetric in angle about the line to their centre or axis
/// (in pixels they are not, away from the image's centre, so the centroid
/// would be off by up to a few milliradians). Level camera assumed (no roll):
/// image columns are then vertical planes.
struct Detection {
  std::string name;
  bool seen = false;
  Blob blob;                  // area (px), bounding box, centroid (px), the pixels' mask
  double bearing = 0;         // rad, of the line of sight
  double elevation = 0;       // rad, of the line of sight
  double angular_width = 0;   // rad, the bearings spanned by the box
  double angular_height = 0;  // rad, the elevations spanned along the line of sight's column
  /// The box reaches the image's left or right / top or bottom edge: the
  /// object may be cut off, so its width / height in the image is a lower
  /// bound.
  bool cut_horizontally = false;
  bool cut_vertically = false;
};

/// A colour target, by data.
struct TargetDescriptor {
  std::string name;    // what the mission calls it ("red", "red_target")
  ColourRange colour;  // its pixels' colours
  int min_area = 20;   // px: smaller blobs are not it (noise, or too far to trust)
  PhysicalSize size{Shape::kSphere, 0, 0};

  /// Throws std::invalid_argument (naming the target) for an empty name, an
  /// invalid colour range or size, or min_area outside [1, 1e8].
  void validate() const;
};

/// The target's largest blob of at least min_area pixels in `image` (an
/// RGB image in HSV, of the camera's size), or seen = false. Throws
/// std::invalid_argument for an invalid descriptor or camera, or an image
/// of another size.
Detection detectTarget(const HsvImage& image, const TargetDescriptor& target,
                       const Intrinsics& camera);
/// The same on an RGB image (CV_8UC3), converted here; to look for several
/// targets in one image, convert it once and use the HsvImage overloads.
Detection detectTarget(const cv::Mat& rgb, const TargetDescriptor& target,
                       const Intrinsics& camera);
/// Every target in one image, in the descriptors' order.
std::vector<Detection> detectTargets(const HsvImage& image,
                                     const std::vector<TargetDescriptor>& targets,
                                     const Intrinsics& camera);

/// Fills a Detection's angles from its blob (used by the detectors; public
/// for code that finds blobs its own way, such as the panorama's users).
void describeBlob(const Intrinsics& camera, Detection& detection);

}  // namespace sstar::vision

#endif  // SSTAR_VISION_TARGET_H
