// Checks of outside data shared by the sources (not installed): each throws
// std::invalid_argument with a message that names the value and says what
// was expected and what was found.
#ifndef SSTAR_VISION_SRC_CHECKS_H
#define SSTAR_VISION_SRC_CHECKS_H

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace sstar::vision::detail {

/// "CV_8UC3", "CV_32FC1", ... for messages.
inline std::string typeName(int type) { return cv::typeToString(type); }

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  throw std::invalid_argument(s.str());
}

/// `value` must be finite and within [lo, hi].
inline void requireRange(double value, double lo, double hi, const char* what) {
  if (!std::isfinite(value)) fail(what, " must be a finite number, found ", value);
  if (value < lo || value > hi) fail(what, " must be in [", lo, ", ", hi, "], found ", value);
}

/// An integer within [lo, hi].
inline void requireIntRange(long long value, long long lo, long long hi, const char* what) {
  if (value < lo || value > hi) fail(what, " must be in [", lo, ", ", hi, "], found ", value);
}

/// A non-empty image of one of two types.
inline void requireImage(const cv::Mat& image, const std::string& what, int type_a,
                         int type_b = -1) {
  if (image.empty()) fail(what, " is empty");
  if (image.dims != 2) fail(what, " must be a 2-D image, found ", image.dims, " dimensions");
  if (image.type() != type_a && image.type() != type_b) {
    if (type_b < 0) fail(what, " must be ", typeName(type_a), ", found ", typeName(image.type()));
    fail(what, " must be ", typeName(type_a), " or ", typeName(type_b), ", found ",
         typeName(image.type()));
  }
}

/// Two images of the same size.
inline void requireSameSize(const cv::Mat& a, const char* what_a, const cv::Mat& b,
                            const char* what_b) {
  if (a.size() != b.size()) {
    fail(what_a, " (", a.cols, " x ", a.rows, ") and ", what_b, " (", b.cols, " x ", b.rows,
         ") must have the same size");
  }
}

}  // namespace sstar::vision::detail

#endif  // SSTAR_VISION_SRC_CHECKS_H
