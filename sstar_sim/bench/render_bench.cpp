// Frames per second of the offscreen renderer (Google Benchmark): one
// 640x480 camera frame, a stereo pair and the bird's-eye view, in the
// shipped target_field and cluttered worlds, each frame including the
// readback into an RGB8 Image. Issue 4 asks for 640x480 stereo at 10 Hz at a
// real-time factor of 3, i.e. 60 frames/s.
//
// Before the benchmarks it writes sample images to /tmp/render_samples/
// (left and right camera of each world's first rover, and the bird's-eye
// view) so that the output can be looked at.
//
//   sstar_sim_render_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sstar_sim/render.h"

namespace sstar::sim {
namespace {

const std::string kWorlds = std::string(SSTAR_SIM_DIR) + "/worlds/";
const double kHfov = 1.0472, kBaseline = 0.12, kCameraHeight = 0.625;

/// A loaded world and its renderer, built once per world.
struct Scene {
  World world;
  std::unique_ptr<Renderer> renderer;
};

// Owned by main(), so that the Renderers are destroyed before main returns
// rather than at some point of static destruction.
std::map<std::string, Scene>* scenes = nullptr;

Scene& scene(const std::string& name) {
  auto it = scenes->find(name);
  if (it != scenes->end()) return it->second;
  Scene s;
  std::vector<WorldError> errors;
  if (!loadWorld(kWorlds + name + ".world.yaml", s.world, errors)) {
    for (const auto& e : errors) std::cerr << e.str() << "\n";
    std::exit(1);
  }
  s.renderer = std::make_unique<Renderer>(s.world);
  std::vector<VisualShape> bodies;
  // Every rover, roughly as the core will draw it from its URDF visuals:
  // body, four bumpers, two wheels, caster, mast, camera bar, two cameras.
  for (const RobotStart& r : s.world.robots) {
    const Eigen::Isometry3d base = Eigen::Translation3d(r.x, r.y, 0.08) *
                                   Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ());
    auto box = [&](Eigen::Vector3d at, Eigen::Vector3d size, Colour c) {
      VisualShape v;
      v.kind = VisualShape::Kind::kBox;
      v.size = size;
      v.pose = base * Eigen::Translation3d(at);
      v.colour = c;
      bodies.push_back(v);
    };
    auto cylinder = [&](Eigen::Vector3d at, double radius, double length, bool across) {
      VisualShape v;
      v.kind = VisualShape::Kind::kCylinder;
      v.radius = radius;
      v.length = length;
      v.pose = base * Eigen::Translation3d(at);
      if (across) v.pose.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
      v.colour = Colour{0.1, 0.1, 0.1};
      bodies.push_back(v);
    };
    const Colour body{0.8, 0.5, 0.1}, grey{0.5, 0.5, 0.5};
    box({-0.05, 0, 0.035}, {0.4, 0.3, 0.15}, body);
    box({0.175, 0, 0}, {0.01, 0.44, 0.06}, grey);
    box({-0.275, 0, 0}, {0.01, 0.44, 0.06}, grey);
    box({-0.05, 0.215, 0}, {0.4, 0.01, 0.06}, grey);
    box({-0.05, -0.215, 0}, {0.4, 0.01, 0.06}, grey);
    cylinder({0, 0.18, 0}, 0.08, 0.04, true);
    cylinder({0, -0.18, 0}, 0.08, 0.04, true);
    VisualShape caster;
    caster.kind = VisualShape::Kind::kSphere;
    caster.radius = 0.03;
    caster.pose = base * Eigen::Translation3d(-0.2, 0, -0.05);
    bodies.push_back(caster);
    cylinder({0.05, 0, 0.25}, 0.025, 0.45, false);
    box({0.13, 0, 0.545}, {0.03, 0.18, 0.03}, grey);
    box({0.15, 0.06, 0.545}, {0.04, 0.06, 0.04}, grey);
    box({0.15, -0.06, 0.545}, {0.04, 0.06, 0.04}, grey);
  }
  s.renderer->setBodies(bodies);
  return scenes->emplace(name, std::move(s)).first->second;
}

/// The optical frame of the first rover's left (side = +1) or right (-1)
/// camera, turned `pan` from the rover's heading, just ahead of its body
/// (the rover's own body is out of view there).
Eigen::Isometry3d camera(const World& w, int side, double pan = 0) {
  const RobotStart& r = w.robots.front();
  const double yaw = r.yaw + pan;
  const Eigen::Vector3d fwd(std::cos(yaw), std::sin(yaw), 0), left(-fwd.y(), fwd.x(), 0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = -left;                    // x right
  t.linear().col(1) = -Eigen::Vector3d::UnitZ();  // y down
  t.linear().col(2) = fwd;                      // z forward
  t.translation() = Eigen::Vector3d(r.x, r.y, kCameraHeight) + 0.18 * fwd +
                    side * kBaseline / 2 * left;
  return t;
}

BirdsEyeView birdsEye(const World& w) {
  BirdsEyeView v;
  v.width = 400;
  v.height = 400;
  v.metres_per_pixel = std::max(w.ground.size_x, w.ground.size_y) / 400;
  return v;
}

void BM_Frame(benchmark::State& state, const std::string& world) {
  Scene& s = scene(world);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  Image img;
  int i = 0;
  for (auto _ : state) {
    // The camera pans a little every frame, as on a moving rover.
    s.renderer->render(camera(s.world, 1, 0.3 * std::sin(0.05 * i++)), k, img);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["frames/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

void BM_StereoPair(benchmark::State& state, const std::string& world) {
  Scene& s = scene(world);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  Image left, right;
  int i = 0;
  for (auto _ : state) {
    const double pan = 0.3 * std::sin(0.05 * i++);
    s.renderer->render(camera(s.world, 1, pan), k, left);
    s.renderer->render(camera(s.world, -1, pan), k, right);
    benchmark::DoNotOptimize(left.data.data());
    benchmark::DoNotOptimize(right.data.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(2.0 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["pairs/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

void BM_BirdsEye(benchmark::State& state, const std::string& world) {
  Scene& s = scene(world);
  const BirdsEyeView v = birdsEye(s.world);
  Image img;
  for (auto _ : state) {
    s.renderer->renderBirdsEye(v, img);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.counters["frames/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

/// A stereo pair and, every 10th pair, the bird's-eye view (which changes
/// the framebuffer size twice), as a node publishing both might do.
void BM_StereoWithBirdsEye(benchmark::State& state, const std::string& world) {
  Scene& s = scene(world);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  const BirdsEyeView v = birdsEye(s.world);
  Image left, right, top;
  int i = 0;
  for (auto _ : state) {
    s.renderer->render(camera(s.world, 1), k, left);
    s.renderer->render(camera(s.world, -1), k, right);
    if (i++ % 10 == 0) s.renderer->renderBirdsEye(v, top);
  }
  state.counters["pairs/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}

// Wall-clock time (UseRealTime): llvmpipe rasterises on its own threads,
// so the calling thread's CPU time would flatter it.
#define SSTAR_RENDER_BENCH(fn, world) \
  BENCHMARK_CAPTURE(fn, world, std::string(#world))->Unit(benchmark::kMillisecond)->UseRealTime()
// The empty world: ground and sky only, the fixed cost of a frame (clear,
// ground, readback).
SSTAR_RENDER_BENCH(BM_Frame, empty);
SSTAR_RENDER_BENCH(BM_Frame, target_field);
SSTAR_RENDER_BENCH(BM_Frame, cluttered);
SSTAR_RENDER_BENCH(BM_StereoPair, target_field);
SSTAR_RENDER_BENCH(BM_StereoPair, cluttered);
SSTAR_RENDER_BENCH(BM_BirdsEye, target_field);
SSTAR_RENDER_BENCH(BM_BirdsEye, cluttered);
SSTAR_RENDER_BENCH(BM_StereoWithBirdsEye, cluttered);

void save(const Image& img, const std::string& path) {
  cv::Mat bgr(img.height, img.width, CV_8UC3);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const std::uint8_t* p = img.pixel(u, v);
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(p[2], p[1], p[0]);
    }
  if (!cv::imwrite(path, bgr)) std::cerr << "cannot write " << path << "\n";
}

void writeSamples() {
  const std::string dir = "/tmp/render_samples";
  std::filesystem::create_directories(dir);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  for (const std::string world : {"target_field", "cluttered"}) {
    Scene& s = scene(world);
    Image img;
    s.renderer->render(camera(s.world, 1), k, img);
    save(img, dir + "/" + world + "_left.png");
    s.renderer->render(camera(s.world, -1), k, img);
    save(img, dir + "/" + world + "_right.png");
    s.renderer->renderBirdsEye(birdsEye(s.world), img);
    save(img, dir + "/" + world + "_birdseye.png");
  }
  // The textured landmarks of the target field: the left camera panned to
  // pillar A (checker) and to pillar B (stripes).
  Scene& s = scene("target_field");
  const RobotStart& r = s.world.robots.front();
  for (const char* name : {"A", "B"}) {
    const Object* o = s.world.find(name);
    if (!o) continue;
    Image img;
    s.renderer->render(camera(s.world, 1, std::atan2(o->y - r.y, o->x - r.x) - r.yaw), k, img);
    save(img, dir + "/target_field_left_towards_" + name + ".png");
  }
  std::cerr << "sample images in " << dir << "/ (" << scene("target_field").renderer->glRenderer()
            << "; target_field: " << scene("target_field").renderer->staticTriangles()
            << " static triangles)\n";
}

}  // namespace
}  // namespace sstar::sim

int main(int argc, char** argv) {
  sstar::sim::pinSoftwareDriver();
  std::map<std::string, sstar::sim::Scene> scenes;
  sstar::sim::scenes = &scenes;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  sstar::sim::writeSamples();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  scenes.clear();
  return 0;
}
