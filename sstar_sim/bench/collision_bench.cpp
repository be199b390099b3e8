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

#include "../test/rover_parts.h"

namespace sstar::sim {
namespace {

using namespace fixtures;  // at, rover, sonarPose (sstar_sim/test/rover_parts.h)

std::vector<SonarSpec> sonars() {
  std::vector<SonarSpec> s(8);
  for (int i = 0; i < 8; ++i) s[i].pose = sonarPose(i);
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

// A rover in the cluttered arena, with the path of a wander through it.
struct ClutterWander {
  World world = load("cluttered.world.yaml");
  std::vector<PlanarPose> path = wander(world, 5000);
  CollisionWorld cw{world};
  int id = cw.addRobot(rover());
  size_t i = 0;
  /// Moves the rover to the path's next pose (setRobotPose: no motion check).
  void placeNext() {
    cw.setRobotPose(id, path[i].x, path[i].y, path[i].yaw);
    if (++i >= path.size()) i = 0;
  }
};

// A rover driven from (4, -2) into the arena's wall until it is blocked.
int pressedAgainstWall(CollisionWorld& cw) {
  const int id = cw.addRobot(rover(), "r", {4.0, -2.0, 0});
  while (cw.moveRobot(id, {cw.robotPose(id).x + 0.01, -2.0, 0}) >= 1.0) {
  }
  return id;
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
  ClutterWander c;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.cw.freeFraction(c.id, c.path[c.i], c.path[c.i + 1]));
    if (++c.i + 1 >= c.path.size()) c.i = 0;
  }
}
BENCHMARK(BM_MotionClutter);

// Pressed against a wall, pushing on (blocked) and sliding along it.
void BM_MotionAgainstWall(benchmark::State& state) {
  CollisionWorld cw(load("cluttered.world.yaml"));
  const int id = pressedAgainstWall(cw);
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
  ClutterWander c;
  for (auto _ : state) c.placeNext();
}
BENCHMARK(BM_PlaceClutter);

void BM_PlaceAndBumpersClutter(benchmark::State& state) {
  ClutterWander c;
  uint64_t touching = 0;
  for (auto _ : state) {
    c.placeNext();
    touching += c.cw.bumperContacts(c.id) != 0;
  }
  state.counters["touching_frac"] =
      static_cast<double>(touching) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlaceAndBumpersClutter);

void BM_BumpersAgainstWall(benchmark::State& state) {
  CollisionWorld cw(load("cluttered.world.yaml"));
  const int id = pressedAgainstWall(cw);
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
  ClutterWander c;
  const std::vector<SonarSpec> s = sonars();
  std::mt19937_64 rng(1);
  int k = 0;
  uint64_t heard = 0;
  for (auto _ : state) {
    if (k == 0) c.placeNext();  // a new pose every 8 cones (one setRobotPose, ~0.3 us, in 8 iterations)
    heard += std::isfinite(c.cw.sonarRange(c.id, s[k], rng));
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
