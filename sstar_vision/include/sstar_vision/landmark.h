// Landmarks (thesis 3.1.5 and 5.5: "find landmark (A)"): upright patterned
// objects such as the target field's pillars A (yellow with a black
// checker) and B (white with magenta stripes), described by data (a
// LandmarkDescriptor: the pattern's two colours, its shape and size) and
// found by their pattern: pieces of the key colour close to each other,
// with the pattern colour between them. Plain C++17 with OpenCV, no ROS.
#ifndef SSTAR_VISION_LANDMARK_H
#define SSTAR_VISION_LANDMARK_H

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"
#include "sstar_vision/colour.h"
#include "sstar_vision/range.h"
#include "sstar_vision/target.h"

namespace sstar::vision {

/// A two-colour landmark, by data. The key colour is the one it is found
/// by: choose the more distinctive of the two (the yellow of A, the magenta
/// of B; not a white or a black, which walls, rocks and the sky share).
struct LandmarkDescriptor {
  std::string name;            // "A"
  ColourRange colour;          // the key colour
  ColourRange pattern_colour;  // the pattern's other colour
  PhysicalSize size{Shape::kUprightCylinder, 0, 0};
  int min_area = 40;                   // px: the landmark's box, at least
  int min_part_area = 3;               // px: smaller pieces of the key colour are ignored
  double part_gap = 1.5;               // pieces at most this many times their own size apart,
                                       // with the pattern colour between, are one landmark
                                       // (the pattern's gaps are one piece wide)
  double min_colour_fraction = 0.15;   // of the box in the key colour, at least
  double min_pattern_fraction = 0.15;  // of the box in the pattern colour, at least
  double min_cover = 0.6;              // of the box in either colour, at least

  /// Throws std::invalid_argument (naming the landmark) saying which field
  /// is wrong.
  void validate() const;
};

/// The landmark's best candidate in `image` (an RGB image in HSV of the
/// camera's size), or seen = false. The algorithm (docs/vision.md,
/// "Landmarks"): blobs of the key colour of at least min_part_area pixels
/// are grouped when their horizontal and vertical gaps are at most
/// part_gap times the larger piece's width and height and they touch or
/// the gap between them is at least half the pattern colour; each group's box
/// is extended up and down, by at most one median piece height, over rows
/// that are mostly either colour (the pattern's outermost bands may be the
/// other colour); a group is the landmark when its box has min_area
/// pixels and the fractions above hold; the one with most pattern pixels
/// wins. Throws std::invalid_argument for an invalid descriptor or camera,
/// or an image of another size.
Detection detectLandmark(const HsvImage& image, const LandmarkDescriptor& landmark,
                         const Intrinsics& camera);

/// Detects the landmark and ranges it (observe(), range.h): from
/// `disparity` (stereo.h; an empty Mat = no stereo) when valid, else from
/// its apparent size. Throws std::invalid_argument as detectLandmark() and
/// rangeFromStereo().
Observation observeLandmark(const HsvImage& image, const cv::Mat& disparity,
                            const LandmarkDescriptor& landmark, const StereoRig& rig,
                            const RangeParams& params = {});

}  // namespace sstar::vision

#endif  // SSTAR_VISION_LANDMARK_H
