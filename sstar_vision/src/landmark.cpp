#include "sstar_vision/landmark.h"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

void LandmarkDescriptor::validate() const {
  if (name.empty()) fail("a landmark descriptor needs a name");
  const std::string what = "landmark '" + name + "'";
  colour.validate(what + " colour");
  pattern_colour.validate(what + " pattern_colour");
  size.validate(what);
  detail::requireIntRange(min_area, 1, 100000000, (what + " min_area (px)").c_str());
  detail::requireIntRange(min_part_area, 1, 100000000, (what + " min_part_area (px)").c_str());
  detail::requireRange(part_gap, 0.0, 100.0, (what + " part_gap").c_str());
  detail::requireRange(min_colour_fraction, 0.0, 1.0, (what + " min_colour_fraction").c_str());
  detail::requireRange(min_pattern_fraction, 0.0, 1.0, (what + " min_pattern_fraction").c_str());
  detail::requireRange(min_cover, 0.0, 1.0, (what + " min_cover").c_str());
}

namespace {

// The most pieces grouped: bounds the pairwise grouping's time.
constexpr int kMaxParts = 400;

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// The gap between two intervals [a0, a1) and [b0, b1): 0 when they overlap.
int gap(int a0, int a1, int b0, int b1) { return std::max(0, std::max(a0, b0) - std::min(a1, b1)); }

struct Candidate {
  cv::Rect box;
  int key = 0, other = 0, either = 0;
};

// Whether row y of the `either` mask is mostly set across the middle half
// of `box`'s columns (an upright cylinder's rims curve away at its sides).
bool mostlySet(const cv::Mat& either, const cv::Rect& box, int y) {
  const int x0 = box.x + box.width / 4;
  const int w = std::max(1, box.width / 2);
  return 2 * cv::countNonZero(either(cv::Rect(x0, y, w, 1))) >= w;
}

}  // namespace

Detection detectLandmark(const HsvImage& image, const LandmarkDescriptor& lm,
                         const Intrinsics& camera) {
  lm.validate();
  camera.validate();
  if (image.empty()) fail("the colour image is empty");
  if (image.width() != camera.width || image.height() != camera.height) {
    fail("the colour image is ", image.width(), " x ", image.height(),
         " but the camera's intrinsics are for ", camera.width, " x ", camera.height);
  }
  Detection d;
  d.name = lm.name;
  const cv::Mat key = image.mask(lm.colour);
  const std::vector<Blob> parts = findBlobs(key, lm.min_part_area, kMaxParts);
  if (parts.empty()) return d;
  const cv::Mat other = image.mask(lm.pattern_colour);
  cv::Mat either;
  cv::bitwise_or(key, other, either);
  const cv::Rect all(0, 0, camera.width, camera.height);

  // Group the pieces (union-find over pairs; kMaxParts bounds the cost):
  // two pieces near each other are one landmark when they touch or when
  // the gap between them is mostly the pattern colour (the white band
  // between two magenta ones, the black square between two yellow ones),
  // so that something of the key colour beside the landmark stays apart.
  const int n = static_cast<int>(parts.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {
    const cv::Rect& a = parts[i].box;
    for (int j = i + 1; j < n; ++j) {
      const cv::Rect& b = parts[j].box;
      const int gx = gap(a.x, a.x + a.width, b.x, b.x + b.width);
      const int gy = gap(a.y, a.y + a.height, b.y, b.y + b.height);
      if (gx > lm.part_gap * std::max(a.width, b.width) ||
          gy > lm.part_gap * std::max(a.height, b.height)) {
        continue;
      }
      if (gx > 0 || gy > 0) {
        // The gap: between the boxes along an axis where they are apart,
        // their overlap along an axis where they are not.
        const int x0 = gx > 0 ? std::min(a.x + a.width, b.x + b.width) : std::max(a.x, b.x);
        const int x1 = gx > 0 ? std::max(a.x, b.x) : std::min(a.x + a.width, b.x + b.width);
        const int y0 = gy > 0 ? std::min(a.y + a.height, b.y + b.height) : std::max(a.y, b.y);
        const int y1 = gy > 0 ? std::max(a.y, b.y) : std::min(a.y + a.height, b.y + b.height);
        const cv::Rect between(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0));
        if (2 * cv::countNonZero(other(between & all)) < between.area()) continue;
      }
      parent[find(parent, i)] = find(parent, j);
    }
  }
  std::vector<std::vector<int>> groups(n);
  for (int i = 0; i < n; ++i) groups[find(parent, i)].push_back(i);

  Candidate best;
  for (const auto& members : groups) {
    if (members.empty()) continue;
    cv::Rect box = parts[members[0]].box;
    std::vector<int> heights;
    for (const int i : members) {
      box |= parts[i].box;
      heights.push_back(parts[i].box.height);
    }
    std::nth_element(heights.begin(), heights.begin() + static_cast<long>(heights.size() / 2),
                     heights.end());
    const int reach = heights[heights.size() / 2];
    // The outermost bands may be the pattern colour: grow up and down over
    // rows that are mostly either colour, by at most one piece's height.
    for (int k = 0; k < reach && box.y > 0; ++k) {
      if (!mostlySet(either, box, box.y - 1)) break;
      box.y -= 1;
      box.height += 1;
    }
    for (int k = 0; k < reach && box.y + box.height < all.height; ++k) {
      if (!mostlySet(either, box, box.y + box.height)) break;
      box.height += 1;
    }
    Candidate c;
    c.box = box;
    c.key = cv::countNonZero(key(box));
    c.other = cv::countNonZero(other(box));
    c.either = cv::countNonZero(either(box));
    const double area = box.area();
    if (area < lm.min_area) continue;
    if (c.key < lm.min_colour_fraction * area || c.other < lm.min_pattern_fraction * area ||
        c.either < lm.min_cover * area) {
      continue;
    }
    if (c.either > best.either) best = c;
  }
  if (best.either == 0) return d;
  d.seen = true;
  d.blob.box = best.box;
  d.blob.mask = either(best.box).clone();
  d.blob.area = best.either;
  const cv::Moments m = cv::moments(d.blob.mask, true);
  d.blob.centroid = cv::Point2d(best.box.x + m.m10 / m.m00, best.box.y + m.m01 / m.m00);
  describeBlob(camera, d);
  return d;
}

Observation observeLandmark(const HsvImage& image, const cv::Mat& disparity,
                            const LandmarkDescriptor& landmark, const StereoRig& rig,
                            const RangeParams& params) {
  rig.validate();
  return observe(detectLandmark(image, landmark, rig.camera), disparity, landmark.size, rig,
                 params);
}

}  // namespace sstar::vision
