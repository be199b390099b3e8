// The range to something detected in the left image of a stereo pair: from
// the disparities inside its blob (robust: their median), or from its
// apparent size when its physical size is known. Plain C++17 with OpenCV,
// no ROS.
//
// A range is a distance in metres from the left camera's optical centre,
// along the detection's line of sight (target.h, Detection), to the object's
// reference point: its centre for a sphere, its axis for an upright
// cylinder, its face for a flat target (target.h, Shape). Stereo measures
// the visible surface; the shape says how far behind it the reference
// point is (docs/vision.md, "Ranges").
#ifndef SSTAR_VISION_RANGE_H
#define SSTAR_VISION_RANGE_H

#include <opencv2/core.hpp>

#include "sstar_vision/camera.h"
#include "sstar_vision/target.h"

namespace sstar::vision {

enum class RangeSource {
  kNone,          // no range
  kStereo,        // the median disparity inside the blob
  kApparentSize,  // the physical size over the apparent size
};

/// "none", "stereo", "apparent size".
const char* rangeSourceName(RangeSource source);

struct RangeEstimate {
  bool valid = false;
  RangeSource source = RangeSource::kNone;
  double range = 0;         // m, to the reference point (valid only)
  double depth = 0;         // m, along the optical axis, of the surface measured (median)
  double disparity = 0;     // px, the median (stereo)
  double spread = 0;        // px, the median absolute deviation of the disparities (stereo)
  int samples = 0;          // valid disparities used (stereo)
  const char* reason = "";  // why it is not valid (a static string), "" when valid
};

struct RangeParams {
  int min_samples = 20;             // valid disparities needed, at least
  double min_valid_fraction = 0.1;  // of the blob's (eroded) pixels that must have one
  int erode = 1;                    // px: the blob's rim is left out (it mixes the background)
  double min_depth = 0.05;          // m: plausible depths; outside is not valid
  double max_depth = 100.0;

  /// Throws std::invalid_argument saying which field is wrong.
  void validate() const;
};

/// The range from the disparity image (stereo.h: px, CV_32FC1, the left
/// image's size, kInvalidDisparity where invalid) inside the detection's
/// blob (its mask eroded by params.erode): every valid disparity d > 0 is
/// a point of the visible surface at depth fx * baseline / d, and gives the
/// range of the reference point on the detection's line of sight that the
/// shape implies (a sphere of the size's width: the centre at radius r
/// from the point; an upright cylinder: the axis, likewise in the
/// horizontal plane; flat: the point's depth along the line). The range is
/// the median of those, the depth the median surface depth, `disparity`
/// and `spread` the median disparity and its median absolute deviation.
/// With an unknown width the radius is taken as 0 (the surface itself).
/// Not valid (with a reason) when the detection was not seen, fewer than
/// min_samples (or min_valid_fraction of the pixels) have a disparity, or
/// the depth is outside [min_depth, max_depth]. Throws
/// std::invalid_argument for a disparity image of another type or size
/// than the rig's camera, invalid parameters or size, or a detection whose
/// box lies outside the image, whose mask does not fit it, or whose angles
/// are not finite (bearing and elevation within +-pi/2, sizes in [0, pi)).
RangeEstimate rangeFromStereo(const cv::Mat& disparity, const Detection& detection,
                              const PhysicalSize& size, const StereoRig& rig,
                              const RangeParams& params = {});

/// The range from the apparent size. A sphere of diameter w filling a cone
/// of half-angle a is at w / 2 / sin(a), a from its angular height along
/// its line of sight's column or from its angular width less the widening
/// of bearings away from the horizon, whichever is larger (the smaller may
/// be occluded). A cylinder or flat face of height H spanning h rows has
/// its front at depth fy * H / h (exact for a level camera), and a
/// cylinder's axis is half its width further; when the height is cut off
/// or unknown, a cylinder of diameter W whose silhouette spans the bearings
/// w has its axis at the horizontal distance W / 2 / sin(w / 2), and a flat
/// face of width W spanning w columns is at depth fx * W / w. Sizes cut by
/// the image's edge are not used. Not valid (with a reason) when nothing
/// usable is known or seen. Throws std::invalid_argument for an invalid
/// camera or size, or a detection as rangeFromStereo() refuses it.
RangeEstimate rangeFromSize(const Detection& detection, const PhysicalSize& size,
                            const Intrinsics& camera);

/// What one image (and its disparity) says about a target or landmark.
struct Observation {
  Detection detection;      // where it is seen (seen = false: not in view)
  RangeEstimate range;      // stereo when that is valid, else from the apparent size
  RangeEstimate stereo;     // the stereo estimate, valid or why not
  RangeEstimate from_size;  // the apparent-size estimate, valid or why not
};

/// Ranges a detection: from `disparity` (an empty Mat = no stereo) when
/// valid, else from its apparent size. Throws as rangeFromStereo() and
/// rangeFromSize().
Observation observe(const Detection& detection, const cv::Mat& disparity, const PhysicalSize& size,
                    const StereoRig& rig, const RangeParams& params = {});

}  // namespace sstar::vision

#endif  // SSTAR_VISION_RANGE_H
