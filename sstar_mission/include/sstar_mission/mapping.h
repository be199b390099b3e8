// The occupancy map (thesis 2.2's "map building"): a Map representation
// holding an sstar_vision OccupancyGrid, and the supporting behaviour
// BuildMap that folds the sonar readings (ProximitySensor) in at the
// odometry pose (Pose). ROS-free; the executive adds both when map building
// is enabled (ExecutiveOptions::map), and its node publishes the grid as
// nav_msgs/OccupancyGrid (docs/executive.md, "The occupancy map").
//
// Frames (REP 105): the grid is in the odometry frame, the frame of the
// Pose representation, axis aligned, cell (0, 0)'s corner at (origin_x,
// origin_y). It is not moved into the map frame when a Localization
// correction exists: odometry is continuous and the grid stays consistent
// with it; a consumer that wants it in the map frame composes the map ->
// odom transform (the simulator publishes it; on a robot, its localiser).
//
// Where a reading comes from: each RangeReading carries the sensor's
// bearing in the base frame, not where the sensor sits nor how wide its
// cone is. Both come from a SonarMount of the reading's name (the sensor's
// frame id, as the executive node fills RangeReading::name): its position
// in base_footprint and the half-angle of its cone. The node records a
// mount per sonar from tf (base frame -> the Range message's frame) and the
// message's field_of_view the first time it can; a hand-built network
// passes them in MapOptions::sonars. A reading without a mount is not used:
// before its transform is known its bearing is a placeholder.
//
// BuildMap ("build map()"): supporting, reactive, triggered by
// ProximitySensor, continuous, no parameters. Each cycle, for every reading
// with a mount, it folds the reading into the grid with the sensor's pose in
// the odometry frame, Pose (+) (mount x, y, reading bearing), when that
// sensor has not been folded yet, or since it last was the rover has moved
// at least `min_travel`, turned at least `min_turn`, or the range has changed
// by a cell or more (or between return and no return). Without that gate a
// rover standing still would add the same evidence ten times a second until
// every cell it sees is certain. Nothing is folded before the first
// odometry. The pose is the latest odometry when the cycle runs, the range
// the sensor's latest: a reading is up to one sonar period (0.1 s) older
// than the pose, 3 cm at 0.3 m/s. A reading the grid refuses (its limits
// not 0 <= min_range < max_range, ...) is reported once per kind of problem
// as a runtime-error record and skipped. Not enumerated: the sensor
// enumeration of 5.3 never adds it; the executive adds it when asked.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_core/registry.h"
#include "sstar_mission/catalog.h"
#include "sstar_mission/robot.h"
#include "sstar_vision/occupancy_grid.h"

namespace sstar::robot {

/// Where a range sensor sits on the rover and how wide its cone is.
struct SonarMount {
  std::string name;      ///< the RangeReading::name it applies to (the sensor's frame id)
  double x = 0, y = 0;   ///< m, the sensor's origin in base_footprint
  double half_angle = 0; ///< rad, half the cone's opening (sensor_msgs/Range field_of_view / 2)
};

/// How the map is built (the executive's `map` option).
struct MapOptions {
  bool enabled = false;     ///< the executive adds the Map and BuildMap
  double resolution = 0.1;  ///< m per cell
  int width = 400, height = 400;  ///< cells
  /// m, cell (0, 0)'s corner in the odometry frame; NaN = the grid centred
  /// on the odometry frame's origin (where the rover started).
  double origin_x = std::numeric_limits<double>::quiet_NaN();
  double origin_y = std::numeric_limits<double>::quiet_NaN();
  double min_travel = 0.05;       ///< m, see BuildMap
  double min_turn = 5 * M_PI / 180;  ///< rad, see BuildMap
  vision::OccupancyParams sensor;  ///< the log-odds sensor model
  std::vector<SonarMount> sonars;  ///< mounts known at the start (more may be added later)

  /// The origin with NaN replaced by the centred default.
  double originX() const;
  double originY() const;
  /// Throws std::invalid_argument saying what is wrong (the grid's limits,
  /// docs/vision.md; min_travel and min_turn finite and >= 0; mounts with
  /// names, finite positions within 10 m, half-angles in [0, pi/2]).
  void validate() const;
};

/// The map (representation "Map"): the grid and what built it. Mirrored by
/// its metadata, never its cells.
struct Map {
  std::optional<vision::OccupancyGrid> grid;  ///< empty in a default-constructed value
  std::vector<SonarMount> sonars;             ///< the mounts BuildMap uses
  double min_travel = 0, min_turn = 0;        ///< MapOptions' (BuildMap's gate)
  uint64_t readings = 0;       ///< readings folded in so far
  uint64_t cells_changed = 0;  ///< cell updates so far (OccupancyGrid::update's counts)
  double stamp = 0;            ///< s, when a reading was last folded in
  /// The mount of that name, or null.
  const SonarMount* mount(const std::string& name) const;
  /// Adds `m`, or replaces the mount of its name; returns whether that changed anything.
  bool setMount(const SonarMount& m);
};

inline constexpr const char* kMap = "Map";

/// Adds the representation "Map" with an empty grid of `options` (throws
/// std::invalid_argument for invalid options, ConfigError if the name is taken).
std::shared_ptr<TypedRepresentation<Map>> addMapRepresentation(Network& net,
                                                               const MapOptions& options);

/// The Map for the compiler's catalog (role internal, with its fields).
void addMapToCatalog(mission::Catalog& catalog);

/// Registers BuildMap (idempotent). A network with BuildMap needs the Map
/// of addMapRepresentation.
void registerMapBehaviours(BehaviourRegistry& registry);

}  // namespace sstar::robot

namespace sstar {
template <>
struct RepresentationTraits<robot::Map> {
  static const char* typeName() { return "Map"; }
  static FieldTable<robot::Map> fields();
};
}  // namespace sstar
