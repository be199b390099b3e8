#include "sstar_vision/target.h"

#include <cmath>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

void PhysicalSize::validate(const std::string& what) const {
  if (shape != Shape::kFlat && shape != Shape::kSphere && shape != Shape::kUprightCylinder) {
    fail(what, " shape is not a known shape (", static_cast<int>(shape), ")");
  }
  detail::requireRange(width, 0.0, 1000.0, (what + " width (m)").c_str());
  detail::requireRange(height, 0.0, 1000.0, (what + " height (m)").c_str());
}

void TargetDescriptor::validate() const {
  if (name.empty()) fail("a target descriptor needs a name");
  const std::string what = "target '" + name + "'";
  colour.validate(what + " colour");
  detail::requireIntRange(min_area, 1, 100000000, (what + " min_area (px)").c_str());
  size.validate(what);
}

void describeBlob(const Intrinsics& camera, Detection& d) {
  // The line of sight halfway between the box's edges, in angle: the
  // silhouettes of spheres and upright cylinders are symmetric in angle
  // about their centre's line of sight (in pixels they are not, off the
  // image's centre). Level camera: image columns are vertical planes.
  const cv::Rect& b = d.blob.box;
  const double left = camera.bearing(b.x - 0.5), right = camera.bearing(b.x + b.width - 0.5);
  d.bearing = (left + right) / 2;
  d.angular_width = left - right;
  const double u = camera.cx - camera.fx * std::tan(d.bearing);
  const double top = camera.elevation(u, b.y - 0.5);
  const double bottom = camera.elevation(u, b.y + b.height - 0.5);
  d.elevation = (top + bottom) / 2;
  d.angular_height = top - bottom;
  d.cut_horizontally = b.x <= 0 || b.x + b.width >= camera.width;
  d.cut_vertically = b.y <= 0 || b.y + b.height >= camera.height;
}

namespace {

void checkInputs(const HsvImage& image, const Intrinsics& camera) {
  camera.validate();
  if (image.empty()) fail("the colour image is empty");
  if (image.width() != camera.width || image.height() != camera.height) {
    fail("the colour image is ", image.width(), " x ", image.height(),
         " but the camera's intrinsics are for ", camera.width, " x ", camera.height);
  }
}

Detection detectChecked(const HsvImage& image, const TargetDescriptor& target,
                        const Intrinsics& camera, cv::Mat& mask) {
  Detection d;
  d.name = target.name;
  image.mask(target.colour, mask);
  std::vector<Blob> blobs = findBlobs(mask, target.min_area, 1);
  if (blobs.empty()) return d;
  d.seen = true;
  d.blob = std::move(blobs.front());
  describeBlob(camera, d);
  return d;
}

}  // namespace

Detection detectTarget(const HsvImage& image, const TargetDescriptor& target,
                       const Intrinsics& camera) {
  target.validate();
  checkInputs(image, camera);
  cv::Mat mask;
  return detectChecked(image, target, camera, mask);
}

Detection detectTarget(const cv::Mat& rgb, const TargetDescriptor& target,
                       const Intrinsics& camera) {
  camera.validate();
  camera.checkImage(rgb, "colour image", false, true);
  return detectTarget(HsvImage::fromRgb(rgb), target, camera);
}

std::vector<Detection> detectTargets(const HsvImage& image,
                                     const std::vector<TargetDescriptor>& targets,
                                     const Intrinsics& camera) {
  for (const auto& t : targets) t.validate();
  checkInputs(image, camera);
  std::vector<Detection> out;
  out.reserve(targets.size());
  cv::Mat mask;
  for (const auto& t : targets) out.push_back(detectChecked(image, t, camera, mask));
  return out;
}

}  // namespace sstar::vision
