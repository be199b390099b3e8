// Benchmarks of the collision world (sstar_sim/collision.h) over the
// shipped worlds: one motion check, one bumper check, one sonar cone (in
// the open, against a wall, along a drive through clutter) and whole
// simulator-like steps for 1 and 100 rovers. The budget (real-time factor
// 1000 with one rover at 100 Hz, 10 with 100 rovers) is about 10 us per
// rover per step for everything; "per_rover_step" reports that figure.
#include "sstar_sim/collision.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace sstar::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d at(double x, double y, double z, double roll = 0, double pitch = 0,
                     double yaw = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

RobotPart part(RobotPart::Kind kind, const std::string& name, const Eigen::Vector3d& size, double r,
               double l, const Eigen::Isometry3d& pose, bool bumper = false) {
  RobotPart p;
  p.kind = kind;
  p.name = name;
  p.size = size;
  p.radius = r;
  p.length = l;
  p.pose = pose;
  p.bumper = bumper;
  return p;
}

// The collision elements of sstar_rover.urdf in base_footprint (mast retracted).
std::vector<RobotPart> rover() {
  using K = RobotPart::Kind;
  const double bl = 0.08;
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  std::vector<RobotPart> p;
  p.push_back(part(K::kBox, "base_link", {0.4, 0.3, 0.15}, 0, 0, at(-0.05, 0, bl + 0.035)));
  p.push_back(part(K::kCylinder, "left_wheel_link", none, 0.08, 0.04, at(0, 0.18, bl, kPi / 2)));
  p.push_back(part(K::kCylinder, "right_wheel_link", none, 0.08, 0.04, at(0, -0.18, bl, kPi / 2)));
  p.push_back(part(K::kSphere, "caster_link", none, 0.03, 0, at(-0.2, 0, bl - 0.05)));
  p.push_back(part(K::kBox, "bumper_front", {0.01, 0.44, 0.06}, 0, 0, at(0.155, 0, bl), true));
  p.push_back(part(K::kBox, "bumper_rear", {0.01, 0.44, 0.06}, 0, 0, at(-0.255, 0, bl), true));
  p.push_back(part(K::kBox, "bumper_left", {0.4, 0.01, 0.06}, 0, 0, at(-0.05, 0.215, bl), true));
  p.push_back(part(K::kBox, "bumper_right", {0.4, 0.01, 0.06}, 0, 0, at(-0.05, -0.215, bl), true));
  const double sx[8] = {0.15, 0.1, -0.05, -0.2, -0.25, -0.2, -0.05, 0.1};
  const double sy[8] = {0, 0.15, 0.15, 0.15, 0, -0.15, -0.15, -0.15};
  for (int i = 0; i < 8; ++i)
    p.push_back(part(K::kCylinder, "sonar_" + std::to_string(i), none, 0.02, 0.015,
                     at(sx[i], sy[i], bl + 0.09, 0, 0, i * kPi / 4) * at(0, 0, 0, 0, kPi / 2, 0)));
  p.push_back(part(K::kCylinder, "mast_base_link", none, 0.025, 0.45, at(0.05, 0, bl + 0.215)));
  return p;
}

std::vector<SonarSpec> sonars() {
  const double sx[8] = {0.15, 0.1, -0.05, -0.2, -0.25, -0.2, -0.05, 0.1};
  const double sy[8] = {0, 0.15, 0.15, 0.15, 0, -0.15, -0.15, -0.15};
  std::vector<SonarSpec> s(8);
  for (int i = 0; i < 8; ++i) s[i].pose = at(sx[i], sy[i], 0.17, 0, 0, i * kPi / 4);
  for (auto& x : s) x.noise_stddev = 0.01;
  return s;
}

World load(const std::string& name) {
  World w;
  std::vector<WorldError> errors;
  if (!loadWorld(std::string(SSTAR_SIM_DIR) + "/worlds/" + name, w, errors)) {
    for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.str().c_str());
    std::abort();
  }
  return w;
}

// A rover's driving policy: a speed and turn rate changed every half
// second; when blocked, the next of four escapes (back, turn left, turn
// right, forward), each straight or in place, since a rectangular rover
// flush against a wall can only move along it or away.
struct Driver {
  std::mt19937_64 rng;
  double v = 0.5, w = 0;
  int phase = 0, escape = 0;
  explicit Driver(uint64_t seed) : rng(seed) {}
  PlanarPose next(const PlanarPose& p, bool was_blocked, int step, double vmax) {
    if (was_blocked) {
      static const double kEscape[4][2] = {{-0.2, 0}, {0, 1.5}, {0, -1.5}, {0.2, 0}};
      v = kEscape[escape][0];
      w = kEscape[escape][1];
      escape = (escape + 1) % 4;
    } else if ((step + phase) % 50 == 0) {
      std::uniform_real_distribution<double> speed(0.1, vmax), turn(-2.0, 2.0);
      v = speed(rng);
      w = turn(rng);
    }
    const double dt = 0.01;
    return {p.x + v * dt * std::cos(p.yaw), p.y + v * dt * std::sin(p.yaw), p.yaw + w * dt};
  }
};

// A pose trajectory of a rover wandering in `world` (for replaying single
// queries along a realistic path).
std::vector<PlanarPose> wander(const World& w, int steps) {
  CollisionWorld cw(w);
  const RobotStart& s = w.robots.front();
  const int id = cw.addRobot(rover(), s.name, {s.x, s.y, s.yaw});
  Driver d(7);
  std::vector<PlanarPose> out;
  bool blocked = false;
  d.v = 0.5;
  for (int i = 0; i < steps; ++i) {
    blocked = cw.moveRobot(id, d.next(cw.robotPose(id), blocked, i, 1.0)) < 1.0;
    out.push_back(cw.robotPose(id));
  }
  return out;
}

// --- single queries -------------------------------------------------------

void BM_MotionOpen(benchmark::State& state) {
  CollisionWorld cw(load("empty.world.yaml"));
  const int id = cw.addRobot(rover());
  const PlanarPose from{0, 0, 0}, to{0.005, 0.0, 0.01};
  for (auto _ : state) benchmark::DoNotOptimize(cw.freeFraction(id, from, to));
}
BENCHMARK(BM_MotionOpen);

// Along a wander through the cluttered arena: near misses all the time.
void BM_MotionClutter(benchmark::State& state) {
  const World w = load("cluttered.world.yaml");
  const std::vector<PlanarPose> path = wander(w, 5000);
  CollisionWorld cw(w);
  const int id = cw.addRobot(rover());
  size_t i = 0;
  for (auto _ : state) {
    const PlanarPose& a = path[i];
    const PlanarPose& b = path[i + 1];
    benchmark::DoNotOptimize(cw.freeFraction(id, a, b));
    if (++i + 1 >= path.size()) i = 0;
  }
}
BENCHMARK(BM_MotionClutter);

// Pressed against a wall, pushing on (blocked) and sliding along it.
void BM_MotionAgainstWall(benchmark::State& state) {
  CollisionWorld cw(load("cluttered.world.yaml"));
  const int id = cw.addRobot(rover(), "r", {4.0, -2.0, 0});
  while (cw.moveRobot(id, {cw.robotPose(id).x + 0.01, -2.0, 0}) >= 1.0) {
  }
  const PlanarPose p = cw.robotPose(id);
  const PlanarPose push{p.x + 0.005, p.y, p.yaw}, slide{p.x, p.y + 0.005, p.yaw};
  bool flip = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cw.freeFraction(id, p, flip ? push : slide));
    flip = !flip;
  }
}
BENCHMARK(BM_MotionAgainstWall);

void BM_BumpersOpen(benchmark::State& state) {
  CollisionWorld cw(load("empty.world.yaml"));
  const int id = cw.addRobot(rover());
  for (auto _ : state) benchmark::DoNotOptimize(cw.bumperContacts(id));
}
BENCHMARK(BM_BumpersOpen);

// setRobotPose alone, then with the bumper check, along a wander through
// clutter (the difference is the bumper check).
void BM_PlaceClutter(benchmark::State& state) {
  const World w = load("cluttered.world.yaml");
  const std::vector<PlanarPose> path = wander(w, 5000);
  CollisionWorld cw(w);
  const int id = cw.addRobot(rover());
  size_t i = 0;
  for (auto _ : state) {
    cw.setRobotPose(id, path[i].x, path[i].y, path[i].yaw);
    if (++i >= path.size()) i = 0;
  }
}
BENCHMARK(BM_PlaceClutter);

void BM_PlaceAndBumpersClutter(benchmark::State& state) {
  const World w = load("cluttered.world.yaml");
  const std::vector<PlanarPose> path = wander(w, 5000);
  CollisionWorld cw(w);
  const int id = cw.addRobot(rover());
  size_t i = 0;
  uint64_t touching = 0;
  for (auto _ : state) {
    cw.setRobotPose(id, path[i].x, path[i].y, path[i].yaw);
    touching += cw.bumperContacts(id) != 0;
    if (++i >= path.size()) i = 0;
  }
  state.counters["touching_frac"] =
      static_cast<double>(touching) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlaceAndBumpersClutter);

void BM_BumpersAgainstWall(benchmark::State& state) {
  CollisionWorld cw(load("cluttered.world.yaml"));
  const int id = cw.addRobot(rover(), "r", {4.0, -2.0, 0});
  while (cw.moveRobot(id, {cw.robotPose(id).x + 0.01, -2.0, 0}) >= 1.0) {
  }
  for (auto _ : state) benchmark::DoNotOptimize(cw.bumperContacts(id));
}
BENCHMARK(BM_BumpersAgainstWall);

void BM_SonarOpen(benchmark::State& state) {
  CollisionWorld cw(load("empty.world.yaml"));
  const int id = cw.addRobot(rover());
  const std::vector<SonarSpec> s = sonars();
  std::mt19937_64 rng(1);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cw.sonarRange(id, s[k], rng));
    k = (k + 1) & 7;
  }
}
BENCHMARK(BM_SonarOpen);

// Facing the arena wall 1 m away: every ray of the front cone hits it.
void BM_SonarWall(benchmark::State& state) {
  CollisionWorld cw(load("cluttered.world.yaml"));
  const int id = cw.addRobot(rover(), "r", {3.8, -4.0, 0});
  const std::vector<SonarSpec> s = sonars();
  std::mt19937_64 rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(cw.sonarRange(id, s[0], rng));
}
BENCHMARK(BM_SonarWall);

// All eight cones in turn along a wander through clutter.
void BM_SonarClutter(benchmark::State& state) {
  const World w = load("cluttered.world.yaml");
  const std::vector<PlanarPose> path = wander(w, 5000);
  CollisionWorld cw(w);
  const int id = cw.addRobot(rover());
  const std::vector<SonarSpec> s = sonars();
  std::mt19937_64 rng(1);
  size_t i = 0;
  int k = 0;
  uint64_t heard = 0;
  for (auto _ : state) {
    if (k == 0) {  // a new pose every 8 cones (one setRobotPose, ~0.3 us, in 8 iterations)
      cw.setRobotPose(id, path[i].x, path[i].y, path[i].yaw);
      if (++i >= path.size()) i = 0;
    }
    heard += std::isfinite(cw.sonarRange(id, s[k], rng));
    k = (k + 1) & 7;
  }
  state.counters["heard_frac"] =
      static_cast<double>(heard) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SonarClutter);

// --- whole steps ----------------------------------------------------------

// Rovers placed on a grid, skipping places that are not clear.
std::vector<int> placeRovers(CollisionWorld& cw, const World& w, int n, double spacing) {
  std::vector<int> ids;
  if (n == 1 && !w.robots.empty()) {
    const RobotStart& s = w.robots.front();
    ids.push_back(cw.addRobot(rover(), s.name, {s.x, s.y, s.yaw}));
    return ids;
  }
  const int side = static_cast<int>(std::ceil(std::sqrt(n * 1.6)));
  for (int j = 0; j < side && static_cast<int>(ids.size()) < n; ++j) {
    for (int i = 0; i < side && static_cast<int>(ids.size()) < n; ++i) {
      const double x = (i - (side - 1) / 2.0) * spacing, y = (j - (side - 1) / 2.0) * spacing;
      const int id =
          cw.addRobot(rover(), "r" + std::to_string(cw.robotCount()), {x, y, 0.3 * (i + j)});
      if (cw.clearance(id, 0.1) < 0.05) {
        cw.setRobotPose(id, 1e3 + 10.0 * cw.robotCount(), 1e3,
                        0);  // parked far away, out of the run
        continue;
      }
      ids.push_back(id);
    }
  }
  return ids;
}

// One simulator step per iteration: every rover checks and makes its
// motion, senses its bumpers, and 8 sonars at 10 Hz fire spread over the
// 10 steps of their period (0.8 cones per rover per step).
void stepBench(benchmark::State& state, const char* world_file, int n, double spacing,
               double vmax) {
  const World w = load(world_file);
  CollisionWorld cw(w);
  const std::vector<int> ids = placeRovers(cw, w, n, spacing);
  const std::vector<SonarSpec> s = sonars();
  std::vector<Driver> drivers;
  for (size_t k = 0; k < ids.size(); ++k)
    drivers.emplace_back(100 + k), drivers.back().phase = static_cast<int>(k);
  std::vector<uint8_t> blocked(ids.size(), 0);
  std::mt19937_64 rng(3);
  int step = 0;
  uint64_t contacts = 0, blocks = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < ids.size(); ++k) {
      const int id = ids[k];
      const PlanarPose to = drivers[k].next(cw.robotPose(id), blocked[k] != 0, step, vmax);
      blocked[k] = cw.moveRobot(id, to) < 1.0;
      blocks += blocked[k];
      contacts += cw.bumperContacts(id) != 0;
      const int slot = static_cast<int>((step + k) % 10);
      if (slot < 8) benchmark::DoNotOptimize(cw.sonarRange(id, s[slot], rng));
    }
    ++step;
  }
  state.counters["rovers"] = static_cast<double>(ids.size());
  state.counters["per_rover_step"] =
      benchmark::Counter(static_cast<double>(state.iterations() * ids.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["blocked_frac"] =
      static_cast<double>(blocks) / static_cast<double>(state.iterations() * ids.size());
  state.counters["touching_frac"] =
      static_cast<double>(contacts) / static_cast<double>(state.iterations() * ids.size());
}

void BM_Step1_Empty(benchmark::State& st) { stepBench(st, "empty.world.yaml", 1, 0, 1.0); }
void BM_Step1_TargetField(benchmark::State& st) {
  stepBench(st, "target_field.world.yaml", 1, 0, 1.0);
}
void BM_Step1_Cluttered(benchmark::State& st) { stepBench(st, "cluttered.world.yaml", 1, 0, 1.0); }
void BM_Step1_Cluttered2ms(benchmark::State& st) {
  stepBench(st, "cluttered.world.yaml", 1, 0, 2.0);
}
void BM_Step100_Empty(benchmark::State& st) { stepBench(st, "empty.world.yaml", 100, 1.5, 1.0); }
void BM_Step100_TargetField(benchmark::State& st) {
  stepBench(st, "target_field.world.yaml", 100, 1.3, 1.0);
}
void BM_Step100_Cluttered(benchmark::State& st) {
  stepBench(st, "cluttered.world.yaml", 100, 0.9, 1.0);
}
BENCHMARK(BM_Step1_Empty);
BENCHMARK(BM_Step1_TargetField);
BENCHMARK(BM_Step1_Cluttered);
BENCHMARK(BM_Step1_Cluttered2ms);
BENCHMARK(BM_Step100_Empty)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step100_TargetField)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step100_Cluttered)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sstar::sim

BENCHMARK_MAIN();
