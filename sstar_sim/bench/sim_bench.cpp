// The simulator's benchmark (issue 4, `make bench`): real-time factors of the
// whole simulation step (drive, mast, Bullet motion check, bumpers, sonars),
// headless and with the stereo cameras streaming, against the targets. A
// documented harness rather than Google Benchmark, because the figures are
// whole runs of simulated time.
//
//   sstar_sim_bench [--quick]
//
// 1. One rover, headless (no camera renders), 100 Hz step, 8 sonars at 10 Hz
//    and 4 bumpers every step, in the cluttered world (walls, boxes, rocks
//    around it, so the sonar cones and the motion checks find candidates),
//    driving a wander pattern: RTF target >= 1000.
// 2. 100 rovers, headless, in the empty 40 x 40 m field on a grid 1.5 m
//    apart, each driving its own circle (they meet and bump): RTF >= 10.
// 3. One rover streaming 640 x 480 stereo at 10 Hz in the target field
//    (both cameras rendered every 10th step): RTF >= 3. In the same run, the
//    same frames (the same camera poses and rover bodies) are rendered alone
//    by a second renderer, frame by frame: the time beyond raw rendering,
//    (sim - raw) / raw per frame (median), target <= 25%.
//
// Each figure is the median of several repetitions; the machine is shared,
// so read them with its noise in mind (the spread is printed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sstar_sim/render.h"
#include "sstar_sim/simulator.h"

using namespace sstar::sim;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

RoverModel roverModel() {
  RoverModel m;
  std::vector<std::string> errors;
  if (!loadRoverModel(SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover.urdf", m, errors)) {
    std::fprintf(stderr, "%s\n", errors.empty() ? "cannot load the rover" : errors[0].c_str());
    std::exit(1);
  }
  return m;
}

World loadNamed(const std::string& name) {
  World w;
  std::vector<WorldError> errors;
  if (!loadWorld(SSTAR_SIM_DIR "/worlds/" + name + ".world.yaml", w, errors)) {
    std::fprintf(stderr, "%s\n", errors.empty() ? "cannot load the world" : errors[0].str().c_str());
    std::exit(1);
  }
  return w;
}

// A wander pattern: forward, with a turn rate that changes every 2 s, and a
// back-off when the bumpers fire (what Wander and Collide do).
void wander(Rover& r, uint64_t step, std::size_t k) {
  if (step % 20 != 0) return;  // a command every 0.2 s keeps the 0.5 s timeout fed
  DriveCommand c;
  c.mode = DriveMode::kVelocity;
  if (r.bumpers() != 0) {
    c.linear = -0.2;
    c.angular = 0.8;
  } else {
    c.linear = 0.4;
    c.angular = 0.6 * std::sin(0.005 * static_cast<double>(step) + static_cast<double>(k));
  }
  r.drive().command(c);
}

struct Figure {
  double median = 0, low = 0, high = 0;
};

Figure summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

// RTF of `sim_seconds` of one simulator built by `make`.
template <typename Make>
double runHeadless(Make make, double sim_seconds) {
  auto sim = make();
  const uint64_t steps = static_cast<uint64_t>(sim_seconds / sim->options().step);
  const auto t0 = Clock::now();
  for (uint64_t s = 0; s < steps; ++s) {
    for (std::size_t k = 0; k < sim->roverCount(); ++k) wander(sim->rover(k), s, k);
    sim->step();
  }
  return sim_seconds / seconds(t0, Clock::now());
}

void report(const char* what, const Figure& f, double target, bool at_least, const char* unit) {
  const bool pass = at_least ? f.median >= target : f.median <= target;
  std::printf("  %-52s %10.1f %-3s (%.1f .. %.1f)  target %s %g  %s\n", what, f.median, unit, f.low, f.high,
              at_least ? ">=" : "<=", target, pass ? "PASS" : "FAIL");
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int reps = quick ? 1 : 5;
  pinSoftwareDriver();
  const RoverModel model = roverModel();
  const World cluttered = loadNamed("cluttered");
  const World empty = loadNamed("empty");
  const World field = loadNamed("target_field");
  std::printf("sstar_sim_bench: %d repetition(s) each, median (min .. max)\n", reps);

  // 1. One rover, headless.
  std::vector<double> one;
  for (int i = 0; i < reps; ++i)
    one.push_back(runHeadless(
        [&] {
          auto sim = std::make_unique<Simulator>(cluttered, SimOptions{});
          const RobotStart& s = cluttered.robots.at(0);
          sim->addRover(s.name, model, {s.x, s.y, s.yaw});
          return sim;
        },
        quick ? 60.0 : 600.0));
  report("RTF, 1 rover headless (sonar 8x10 Hz, bumpers 100 Hz)", summarise(one), 1000, true, "x");

  // 2. 100 rovers, headless.
  std::vector<double> hundred;
  for (int i = 0; i < reps; ++i)
    hundred.push_back(runHeadless(
        [&] {
          auto sim = std::make_unique<Simulator>(empty, SimOptions{});
          for (int k = 0; k < 100; ++k)
            sim->addRover("rover" + std::to_string(k), model,
                          {-7.5 + 1.5 * (k % 10), -7.5 + 1.5 * (k / 10), 0.3 * k});
          return sim;
        },
        quick ? 5.0 : 30.0));
  report("RTF, 100 rovers headless", summarise(hundred), 10, true, "x");

  // 3. Stereo streaming, and the same frames rendered alone.
  std::vector<double> stereo_rtf, overhead;
  for (int i = 0; i < reps; ++i) {
    Simulator sim(field, SimOptions{});
    const RobotStart& s = field.robots.at(0);
    Rover& r = sim.addRover(s.name, model, {s.x, s.y, s.yaw});
    const std::size_t left = static_cast<std::size_t>(r.model().left_camera);
    const std::size_t right = static_cast<std::size_t>(r.model().right_camera);
    Image img, raw_img;
    // The raw rendering: the same frames (camera poses and rover bodies)
    // rendered alone by a second renderer of the same world, interleaved
    // with the simulation frame by frame so that both see the same load on
    // a shared machine; its time is kept out of the simulation's.
    Renderer raw(field);
    const CameraModel& lc = r.model().cameras[left];
    const CameraModel& rc = r.model().cameras[right];
    const CameraIntrinsics k = CameraIntrinsics::fromHfov(lc.hfov, lc.width, lc.height, lc.near, lc.far);
    sim.renderCamera(0, left, img);  // create the contexts outside the timing
    raw.render(r.linkInWorld(lc.link) * lc.origin, k, raw_img);
    const double sim_seconds = quick ? 5.0 : 20.0;
    const uint64_t steps = static_cast<uint64_t>(sim_seconds / sim.options().step);
    // Per frame: the simulation's time since the previous frame (its steps
    // and its two renders) and the raw renders of the same frame. The
    // overhead is the median over frames of (sim - raw) / raw, which load
    // spikes from other processes do not move much; the RTF is the whole run's.
    double total = 0;
    std::vector<double> frame_overhead;
    auto t0 = Clock::now();
    for (uint64_t n = 0; n < steps; ++n) {
      wander(r, n, 0);
      sim.step();
      if (!sim.cameraDue(0, left)) continue;
      sim.renderCamera(0, left, img);
      sim.renderCamera(0, right, img);
      const auto t1 = Clock::now();
      const double in_sim = seconds(t0, t1);
      total += in_sim;
      raw.setBodies(sim.bodies());
      raw.render(r.linkInWorld(lc.link) * lc.origin, k, raw_img);
      raw.render(r.linkInWorld(rc.link) * rc.origin, k, raw_img);
      t0 = Clock::now();
      const double in_raw = seconds(t1, t0);
      frame_overhead.push_back(100.0 * (in_sim - in_raw) / in_raw);
    }
    total += seconds(t0, Clock::now());
    stereo_rtf.push_back(sim_seconds / total);
    overhead.push_back(summarise(frame_overhead).median);
  }
  report("RTF, 1 rover streaming 640x480 stereo at 10 Hz", summarise(stereo_rtf), 3, true, "x");
  report("time beyond raw rendering of the same frames", summarise(overhead), 25, false, "%");
  return 0;
}
