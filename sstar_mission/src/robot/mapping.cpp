// The occupancy map: the Map representation and BuildMap (mapping.h, whose
// comment block says what BuildMap does and why).
#include "sstar_mission/mapping.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "behaviour_util.h"

namespace sstar {

using namespace robot;

FieldTable<Map> RepresentationTraits<Map>::fields() {
  // Metadata only: the cells stay out of predicates and mirrors.
  auto grid = [](double (*f)(const vision::OccupancyGrid&)) {
    return [f](const Map& m) { return Value(m.grid ? f(*m.grid) : 0.0); };
  };
  return FieldTable<Map>()
      .add("resolution", grid([](const vision::OccupancyGrid& g) { return g.resolution(); }))
      .add("width", [](const Map& m) { return Value(static_cast<int64_t>(m.grid ? m.grid->width() : 0)); })
      .add("height",
           [](const Map& m) { return Value(static_cast<int64_t>(m.grid ? m.grid->height() : 0)); })
      .add("origin_x", grid([](const vision::OccupancyGrid& g) { return g.originX(); }))
      .add("origin_y", grid([](const vision::OccupancyGrid& g) { return g.originY(); }))
      .add("sonars", [](const Map& m) { return Value(static_cast<int64_t>(m.sonars.size())); })
      .add("readings", &Map::readings)
      .add("cells_changed", &Map::cells_changed)
      .add("stamp", &Map::stamp);
}

namespace robot {

using namespace behaviour_util;

// --- options and the representation ------------------------------------------------

double MapOptions::originX() const {
  return std::isnan(origin_x) ? -0.5 * width * resolution : origin_x;
}
double MapOptions::originY() const {
  return std::isnan(origin_y) ? -0.5 * height * resolution : origin_y;
}

namespace {

void validateMount(const SonarMount& s) {
  if (s.name.empty()) throw std::invalid_argument("map: a sonar mount needs a name");
  if (!(std::abs(s.x) <= 10) || !(std::abs(s.y) <= 10))
    throw std::invalid_argument("map: sonar '" + s.name + "' must be within 10 m of the base");
  if (!(s.half_angle >= 0 && s.half_angle <= M_PI / 2))
    throw std::invalid_argument("map: sonar '" + s.name + "' half-angle must be in [0, pi/2] rad");
}

}  // namespace

void MapOptions::validate() const {
  if (width < 1 || width > 65536 || height < 1 || height > 65536)
    throw std::invalid_argument("map: width and height must be 1 to 65536 cells, not " +
                                std::to_string(width) + " x " + std::to_string(height));
  if (static_cast<long long>(width) * height > (1LL << 26))
    throw std::invalid_argument("map: at most 2^26 cells, not " + std::to_string(width) + " x " +
                                std::to_string(height));
  if (!(min_travel >= 0 && std::isfinite(min_travel)))
    throw std::invalid_argument("map: min_travel must be finite and >= 0 m");
  if (!(min_turn >= 0 && std::isfinite(min_turn)))
    throw std::invalid_argument("map: min_turn must be finite and >= 0 rad");
  for (const auto& s : sonars) validateMount(s);
  // The grid's own checks of the resolution, origin and sensor model, on one cell.
  vision::OccupancyGrid(resolution, originX(), originY(), 1, 1, sensor);
}

const SonarMount* Map::mount(const std::string& name) const {
  for (const auto& s : sonars) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool Map::setMount(const SonarMount& m) {
  validateMount(m);
  for (auto& s : sonars) {
    if (s.name != m.name) continue;
    if (s.x == m.x && s.y == m.y && s.half_angle == m.half_angle) return false;
    s = m;
    return true;
  }
  sonars.push_back(m);
  return true;
}

std::shared_ptr<TypedRepresentation<Map>> addMapRepresentation(Network& net,
                                                               const MapOptions& options) {
  options.validate();
  Map m;
  m.grid.emplace(options.resolution, options.originX(), options.originY(), options.width,
                 options.height, options.sensor);
  for (const auto& s : options.sonars) m.setMount(s);
  m.min_travel = options.min_travel;
  m.min_turn = options.min_turn;
  return net.add<Map>(kMap, std::move(m));
}

void addMapToCatalog(mission::Catalog& catalog) {
  mission::RepresentationInfo info;
  info.name = kMap;
  info.type = "Map";
  info.role = mission::RepresentationRole::Internal;
  info.description =
      "The occupancy grid built from the sonar readings at the odometry pose (odometry frame)";
  info.fields = {{"resolution", "double", "m", "Cell size"},
                 {"width", "int", "", "Cells along x"},
                 {"height", "int", "", "Cells along y"},
                 {"origin_x", "double", "m", "Cell (0, 0)'s corner, odometry frame"},
                 {"origin_y", "double", "m", ""},
                 {"sonars", "int", "", "Range sensors whose mount is known"},
                 {"readings", "int", "", "Readings folded in so far"},
                 {"cells_changed", "int", "", "Cell updates so far"},
                 {"stamp", "double", "s", "When a reading was last folded in"}};
  catalog.addRepresentation(std::move(info));
}

namespace {

// --- BuildMap -------------------------------------------------------------------------

/// The supporting behaviour that builds the map (mapping.h).
class BuildMap final : public PureBehaviour {
 public:
  enum In { kProximityIn, kPoseIn, kMapIn };
  enum Out { kMapOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "BuildMap";
    m.description = "Fold each sonar reading into the occupancy map at the odometry pose";
    m.inputs = {slot("proximity", "Proximity", kProximitySensor, true, "The sonar readings"),
                slot("pose", "Pose", kPose, false, "Odometry: where the readings are taken"),
                slot("map", "Map", kMap, false, "The sensors' mounts and the gate")};
    m.outputs = {slot("map", "Map", kMap, false)};
    m.termination = Termination::Continuous;
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    m.enumerated = false;  // the executive adds it when map building is enabled
    return m;
  }
  explicit BuildMap(const InstanceConfig&) {}

  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.input(kPoseIn).version() == 0) return CycleResult::Continue;  // no odometry yet
    const Proximity prox = ctx.get<Proximity>(kProximityIn);
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);

    // What is due, decided under a read (the mounts and the gate); written after.
    std::vector<std::pair<const RangeReading*, vision::SonarReading>> due;
    {
      auto map = ctx.read<Map>(kMapIn);
      if (!map->grid) return CycleResult::Continue;
      const double cell = map->grid->resolution();
      const double c = std::cos(pose.theta), s = std::sin(pose.theta);
      for (const auto& r : prox.readings) {
        const SonarMount* mount = map->mount(r.name);
        if (mount == nullptr) continue;
        auto last = last_.find(r.name);
        if (last != last_.end() && !changed(last->second, r, pose, map->min_travel, map->min_turn, cell))
          continue;
        vision::SonarReading v;
        v.pose.x = pose.x + c * mount->x - s * mount->y;
        v.pose.y = pose.y + s * mount->x + c * mount->y;
        v.pose.yaw = pose.theta + r.bearing;
        v.range = r.range;
        v.half_angle = mount->half_angle;
        v.min_range = r.min_range;
        v.max_range = r.max_range;
        due.emplace_back(&r, v);
      }
    }
    if (due.empty()) return CycleResult::Continue;

    std::vector<std::string> errors;
    {
      auto map = ctx.write<Map>(kMapOut);
      if (!map->grid) return CycleResult::Continue;
      for (const auto& [r, v] : due) {
        // Taken as seen even when refused: a reading that cannot be used is
        // not tried again until something changes.
        last_[r->name] = Last{pose, r->range, returned(*r)};
        try {
          map->cells_changed += static_cast<uint64_t>(map->grid->update(v));
          ++map->readings;
        } catch (const std::invalid_argument& e) {
          errors.push_back(r->name + ": " + e.what());
        }
      }
      map->stamp = toSeconds(ctx.now());
    }
    // Said once per kind of problem, not every reading; after the write is
    // committed (no representation lock held).
    for (const auto& e : errors) {
      if (reported_.size() < kMaxReported && reported_.insert(e).second)
        ctx.raise(ExceptionKind::RuntimeError, "sonar reading not mapped: " + e);
    }
    return CycleResult::Continue;
  }

 private:
  struct Last {
    Pose2D pose;
    double range = 0;
    bool returned = false;
  };
  static bool returned(const RangeReading& r) {
    return std::isfinite(r.range) && r.range < r.max_range;
  }
  /// Whether the reading says something new: the rover has moved or turned
  /// enough since the sensor was last folded in, or the range changed by a
  /// cell (or between a return and none).
  static bool changed(const Last& last, const RangeReading& r, const Pose2D& pose,
                      double min_travel, double min_turn, double cell) {
    if (std::hypot(pose.x - last.pose.x, pose.y - last.pose.y) >= min_travel) return true;
    if (std::abs(std::remainder(pose.theta - last.pose.theta, 2 * M_PI)) >= min_turn) return true;
    if (returned(r) != last.returned) return true;
    return returned(r) && std::abs(r.range - last.range) >= cell;
  }

  static constexpr size_t kMaxReported = 32;  // distinct problems reported, at most

  std::unordered_map<std::string, Last> last_;
  std::set<std::string> reported_;
};

}  // namespace

void registerMapBehaviours(BehaviourRegistry& registry) {
  registerMissing<BuildMap>(registry);
}

}  // namespace robot
}  // namespace sstar
