// An occupancy grid built from sonar ranges and odometry (thesis 2.2: "map
// building and handling"): log-odds cells updated by sonar cones, exported
// with nav_msgs/OccupancyGrid's data convention. Plain C++17, no ROS: the
// ROS glue copies data() into the message as it is.
//
// Frames: the map frame is REP 103's (x east, y north); the grid is axis
// aligned with it. Cell (i, j) (column i along x, row j along y) covers
// [origin_x + i * resolution, + resolution) x [origin_y + j * resolution,
// + resolution); its index in the data is j * width + i, row-major from
// the origin (nav_msgs/MapMetaData: origin = the pose of cell (0, 0)'s
// corner, here with no rotation).
#ifndef SSTAR_VISION_OCCUPANCY_GRID_H
#define SSTAR_VISION_OCCUPANCY_GRID_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sstar::vision {

/// A planar pose in the map frame (m, rad; yaw counter-clockwise from x).
struct Pose2D {
  double x = 0, y = 0, yaw = 0;
};

/// One sonar reading, with the sensor's pose in the map frame (odometry
/// composed with the sensor's mounting: its cone's axis is the pose's x,
/// sensor_msgs/Range's convention). `range` follows REP 117: +inf = no
/// return within max_range (it only clears), -inf = something closer than
/// min_range (nothing is learnt); a finite range >= max_range counts as
/// no return.
struct SonarReading {
  Pose2D pose;
  double range = 0;       // m
  double half_angle = 0;  // rad, half the cone's opening (sensor_msgs/Range field_of_view / 2)
  double min_range = 0;   // m
  double max_range = 0;   // m
};

/// The sensor model (log-odds increments; logit(p) = ln(p / (1 - p))).
struct OccupancyParams {
  double hit = 0.85;                         // added to cells at the range (p = 0.70)
  double miss = -0.4;                        // added to cells the cone passes through (p = 0.40)
  double clamp_min = -4.0, clamp_max = 4.0;  // the log-odds stay within (p 0.018 to 0.982)
  /// The depth of the occupied band at the range (m); 0 = one cell. A cell
  /// whose centre is within half of it from the range is "at the range".
  double hit_thickness = 0;

  /// Throws std::invalid_argument saying which field is wrong.
  void validate() const;
};

class OccupancyGrid {
 public:
  /// A grid of width x height cells of `resolution` metres with cell
  /// (0, 0)'s corner at (origin_x, origin_y), every cell unknown. Throws
  /// std::invalid_argument unless resolution is finite in [1e-4, 1000] m,
  /// the origin is finite within 1e7 m, width and height are in
  /// 1..65536 and the grid has at most 2^26 cells, and the parameters are
  /// valid.
  OccupancyGrid(double resolution, double origin_x, double origin_y, int width, int height,
                const OccupancyParams& params = {});

  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const OccupancyParams& params() const { return params_; }

  /// Whether cell (i, j) is in the grid.
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  /// The cell holding the map point (x, y), or false when it is outside
  /// the grid (or not finite).
  bool cellOf(double x, double y, int& i, int& j) const;
  /// The centre of cell (i, j) (any i, j: no bounds check needed).
  double cellCentreX(int i) const { return origin_x_ + (i + 0.5) * resolution_; }
  double cellCentreY(int j) const { return origin_y_ + (j + 0.5) * resolution_; }

  /// A cell's log-odds (0 = unknown or undecided) and whether any reading
  /// touched it; the probability 1 / (1 + exp(-log-odds)). Throws
  /// std::out_of_range for a cell outside the grid.
  float logOdds(int i, int j) const;
  bool known(int i, int j) const;
  double probability(int i, int j) const;

  /// Folds a reading in: every cell whose centre is inside the cone (within
  /// half_angle of its axis, widened by half a cell at that distance so a
  /// narrow cone still reaches the cells on its axis) gets `miss` when it
  /// is nearer than the range less half the hit band, and `hit` when it is
  /// within half the band of the range and the reading is a return; a
  /// reading without a return clears up to max_range. Cells outside the
  /// grid are skipped: a pose or a cone outside (even far outside) writes
  /// nothing out of bounds, and the work is bounded by the cells of the
  /// grid that the cone's box covers. Returns the number of cells changed.
  /// Throws std::invalid_argument for a NaN range, a pose that is not
  /// finite (or beyond 1e9 m), a half_angle outside [0, pi/2], or ranges
  /// not 0 <= min_range < max_range <= 1e4 m; nothing is written then.
  int update(const SonarReading& reading);

  /// The cells in nav_msgs/OccupancyGrid's convention: row-major from the
  /// origin (index j * width + i), -1 for unknown, else the probability
  /// 0..100 (rounded).
  std::vector<int8_t> data() const;
  /// Clears every cell to unknown.
  void clear();

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width_ + i; }

  double resolution_;
  double origin_x_, origin_y_;
  int width_, height_;
  OccupancyParams params_;
  std::vector<float> log_odds_;
  std::vector<uint8_t> known_;
};

}  // namespace sstar::vision

#endif  // SSTAR_VISION_OCCUPANCY_GRID_H
