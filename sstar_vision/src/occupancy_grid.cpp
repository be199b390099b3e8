#include "sstar_vision/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "checks.h"

namespace sstar::vision {

using detail::fail;

namespace {

constexpr long long kMaxCells = 1LL << 26;

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

void OccupancyParams::validate() const {
  detail::requireRange(hit, 0.0, 100.0, "occupancy hit (log-odds)");
  detail::requireRange(miss, -100.0, 0.0, "occupancy miss (log-odds)");
  detail::requireRange(clamp_min, -100.0, 0.0, "occupancy clamp_min (log-odds)");
  detail::requireRange(clamp_max, 0.0, 100.0, "occupancy clamp_max (log-odds)");
  detail::requireRange(hit_thickness, 0.0, 1e4, "occupancy hit_thickness (m)");
}

OccupancyGrid::OccupancyGrid(double resolution, double origin_x, double origin_y, int width,
                             int height, const OccupancyParams& params)
    : resolution_(resolution),
      origin_x_(origin_x),
      origin_y_(origin_y),
      width_(width),
      height_(height),
      params_(params) {
  detail::requireRange(resolution, 1e-4, 1000.0, "occupancy grid resolution (m)");
  detail::requireRange(origin_x, -1e7, 1e7, "occupancy grid origin x (m)");
  detail::requireRange(origin_y, -1e7, 1e7, "occupancy grid origin y (m)");
  detail::requireIntRange(width, 1, 65536, "occupancy grid width (cells)");
  detail::requireIntRange(height, 1, 65536, "occupancy grid height (cells)");
  if (static_cast<long long>(width) * height > kMaxCells) {
    fail("an occupancy grid of ", width, " x ", height, " cells is larger than ", kMaxCells,
         " cells");
  }
  params_.validate();
  log_odds_.assign(static_cast<size_t>(width) * height, 0.0F);
  known_.assign(static_cast<size_t>(width) * height, 0);
}

bool OccupancyGrid::cellOf(double x, double y, int& i, int& j) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  const double fi = std::floor((x - origin_x_) / resolution_);
  const double fj = std::floor((y - origin_y_) / resolution_);
  if (fi < 0 || fj < 0 || fi >= width_ || fj >= height_) return false;
  i = static_cast<int>(fi);
  j = static_cast<int>(fj);
  return true;
}

float OccupancyGrid::logOdds(int i, int j) const {
  if (!contains(i, j)) throw std::out_of_range("occupancy grid cell outside the grid");
  return log_odds_[index(i, j)];
}

bool OccupancyGrid::known(int i, int j) const {
  if (!contains(i, j)) throw std::out_of_range("occupancy grid cell outside the grid");
  return known_[index(i, j)] != 0;
}

double OccupancyGrid::probability(int i, int j) const {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(logOdds(i, j))));
}

int OccupancyGrid::update(const SonarReading& s) {
  if (!std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.yaw)) {
    fail("sonar pose must be finite, found (", s.pose.x, ", ", s.pose.y, ", ", s.pose.yaw, ")");
  }
  detail::requireRange(s.pose.x, -1e9, 1e9, "sonar pose x (m)");
  detail::requireRange(s.pose.y, -1e9, 1e9, "sonar pose y (m)");
  if (std::isnan(s.range)) fail("sonar range is NaN");
  detail::requireRange(s.half_angle, 0.0, M_PI / 2, "sonar half_angle (rad)");
  detail::requireRange(s.max_range, 0.0, 1e4, "sonar max_range (m)");
  detail::requireRange(s.min_range, 0.0, 1e4, "sonar min_range (m)");
  if (!(s.min_range < s.max_range)) {
    fail("sonar min_range (", s.min_range, ") must be below max_range (", s.max_range, ")");
  }
  if (s.range < s.min_range) return 0;  // -inf or too close: nothing is learnt
  const bool hit = s.range < s.max_range;
  const double band = params_.hit_thickness > 0 ? params_.hit_thickness : resolution_;
  const double reach = hit ? s.range + band / 2 : s.max_range;
  const double free_to = hit ? s.range - band / 2 : s.max_range;

  // The cone's bounding box: its apex, the ends of its edges and the arc's
  // extremes along x and y that lie within it; one cell more all round for
  // the widening.
  const double yaw = wrap(s.pose.yaw);
  const double a0 = yaw - s.half_angle, a1 = yaw + s.half_angle;
  double x0 = s.pose.x, x1 = s.pose.x, y0 = s.pose.y, y1 = s.pose.y;
  const auto add = [&](double a) {
    const double x = s.pose.x + reach * std::cos(a), y = s.pose.y + reach * std::sin(a);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  add(a0);
  add(a1);
  for (int k = -4; k <= 4; ++k) {
    const double a = k * M_PI / 2;
    if (a > a0 && a < a1) add(a);
  }
  const double margin = 1.5 * resolution_;
  const auto cell = [&](double v, double origin, int n) {
    return static_cast<int>(
        std::clamp(std::floor((v - origin) / resolution_), -1.0, static_cast<double>(n)));
  };
  const int i0 = std::max(0, cell(x0 - margin, origin_x_, width_));
  const int i1 = std::min(width_ - 1, cell(x1 + margin, origin_x_, width_));
  const int j0 = std::max(0, cell(y0 - margin, origin_y_, height_));
  const int j1 = std::min(height_ - 1, cell(y1 + margin, origin_y_, height_));

  int changed = 0;
  for (int j = j0; j <= j1; ++j) {
    const double dy = cellCentreY(j) - s.pose.y;
    for (int i = i0; i <= i1; ++i) {
      const double dx = cellCentreX(i) - s.pose.x;
      const double rho = std::hypot(dx, dy);
      if (rho > reach) continue;
      if (rho > 1e-9) {
        const double off = std::fabs(wrap(std::atan2(dy, dx) - yaw));
        if (off > s.half_angle + std::atan(0.5 * resolution_ / rho)) continue;
      }
      double increment;
      if (hit && rho >= free_to) {
        increment = params_.hit;
      } else if (rho <= free_to) {
        increment = params_.miss;
      } else {
        continue;
      }
      const size_t k = index(i, j);
      const float before = log_odds_[k];
      const auto after = static_cast<float>(std::clamp(static_cast<double>(before) + increment,
                                                       params_.clamp_min, params_.clamp_max));
      if (after != before || known_[k] == 0) ++changed;
      log_odds_[k] = after;
      known_[k] = 1;
    }
  }
  return changed;
}

std::vector<int8_t> OccupancyGrid::data() const {
  std::vector<int8_t> out(log_odds_.size());
  for (size_t k = 0; k < out.size(); ++k) {
    if (known_[k] == 0) {
      out[k] = -1;
    } else {
      const double p = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds_[k])));
      out[k] = static_cast<int8_t>(std::lround(100.0 * p));
    }
  }
  return out;
}

void OccupancyGrid::clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0F);
  std::fill(known_.begin(), known_.end(), 0);
}

}  // namespace sstar::vision
