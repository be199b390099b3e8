// The camera model the vision code works with: pinhole intrinsics (the K of
// ROS sensor_msgs/CameraInfo and OpenCV), a rectified stereo rig, the
// directions of pixels, and the checks every image from outside goes
// through. Plain C++17 with OpenCV, no ROS.
//
// Conventions (docs/vision.md, "Frames and units"):
// - A point (X, Y, Z) of the camera's optical frame (REP 103: z forward,
//   x right, y down) is seen at u = fx X / Z + cx, v = fy Y / Z + cy, where
//   (u, v) = (0, 0) is the CENTRE of the top-left pixel (as the simulator's
//   renderer draws it, docs/simulator.md "Camera model").
// - Bearings are REP 103 angles about the camera's vertical: 0 along the
//   optical axis, positive to the LEFT (counter-clockwise seen from above).
//   Elevations are positive UP. Radians.
// - Colour images are RGB, 8 bits a channel (CV_8UC3, the simulator's and
//   the sim node's "rgb8"); grey images are CV_8UC1.
#ifndef SSTAR_VISION_CAMERA_H
#define SSTAR_VISION_CAMERA_H

#include <string>

#include <opencv2/core.hpp>

namespace sstar::vision {

/// Pinhole intrinsics of one camera (pixels). No distortion: the images are
/// rectified (the simulator's are, by construction).
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0;  // focal lengths (px)
  double cx = 0, cy = 0;  // principal point (px; (0, 0) = centre of the top-left pixel)

  /// A centred camera with square pixels whose horizontal field of view
  /// `hfov` (rad) spans the image edge to edge, with the simulator's
  /// formula (sstar::sim::CameraIntrinsics::fromHfov): fx = fy =
  /// (width / 2) / tan(hfov / 2), cx = (width - 1) / 2, cy = (height - 1) / 2.
  /// Throws std::invalid_argument unless 0 < hfov < pi and the size is usable.
  static Intrinsics fromHfov(double hfov, int width, int height);

  /// Throws std::invalid_argument saying what is wrong unless: width and
  /// height in 1..16384, fx and fy finite in (0, 1e6], cx and cy finite
  /// with |cx| <= 2 * width and |cy| <= 2 * height.
  void validate() const;

  /// Throws std::invalid_argument unless `image` is non-empty, has this
  /// camera's size and is CV_8UC1 (when `allow_grey`) or CV_8UC3 (when
  /// `allow_colour`). `what` names the image in the message ("left image").
  void checkImage(const cv::Mat& image, const std::string& what, bool allow_grey = true,
                  bool allow_colour = true) const;

  /// The bearing of column u (and of every pixel in it): -atan((u - cx) / fx).
  double bearing(double u) const;
  /// The elevation of pixel (u, v): atan2(-(v - cy) / fy, hypot(1, (u - cx) / fx)).
  double elevation(double u, double v) const;
  /// The bearing difference between the left edge of column `u0` and the
  /// right edge of column `u1` (u0 <= u1).
  double angularWidth(double u0, double u1) const;
  /// The elevation difference between the top edge of row `v0` and the
  /// bottom edge of row `v1` (v0 <= v1), along column `u` (off the image's
  /// centre column the same rows span a smaller angle).
  double angularHeight(double v0, double v1, double u) const;
  /// The ray through pixel (u, v) in the optical frame, with Z = 1.
  cv::Vec3d ray(double u, double v) const;
  /// The horizontal field of view, edge to edge (rad).
  double hfov() const;
};

/// A rectified stereo pair: two identical cameras with parallel optical
/// axes, the right one `baseline` metres to the right of the left one (the
/// simulator's pair, and stereo_image_proc's output). Disparity d (px) of a
/// point at depth Z (m): d = fx * baseline / Z.
struct StereoRig {
  Intrinsics camera;
  double baseline = 0;  // m

  /// Throws std::invalid_argument unless the camera is valid and the
  /// baseline is finite in (0, 100] m.
  void validate() const;
  /// fx * baseline (px m): depth = focalBaseline() / disparity.
  double focalBaseline() const { return camera.fx * baseline; }
};

}  // namespace sstar::vision

#endif  // SSTAR_VISION_CAMERA_H
