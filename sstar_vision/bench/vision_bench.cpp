// The vision library's cost per 640 x 480 stereo frame, on ONE core (Google
// Benchmark). The stereo pairs are rendered once by the simulator in the
// target field: frame 0 from the rover's start, mast raised, the red, green
// and blue targets 10 to 11 m ahead; frame 1 the same with the mast turned
// 20 degrees left (red, green and landmark A at 9 m in view); frame 2 close
// to A (3 m: it fills two thirds of the image's height). Then each
// benchmark runs the library on them:
//
//   Disparity/<matcher>/<region>   the disparity image (whole frame, or only
//                                  over the three targets' boxes)
//   Hsv, DetectTargets, DetectLandmarks, RangeFromStereo   the steps
//   Pipeline/<matcher>/<region>    the whole per-frame pipeline: the left
//                                  image in HSV, the three targets detected,
//                                  the disparity, their ranges
//   PipelineWithLandmarks/<matcher>/<region>/<frame>   the same on frames
//                                  1 and 2, looking for A and B as well
//   Laplacian, Panorama, OccupancyUpdate   the other parts, for reference
//
// One core: cv::setNumThreads(1) before anything runs, so that OpenCV's
// parallel loops (StereoBM's stripes, the colour conversions) run on the
// calling thread; the CPU and wall times the table shows then agree. The
// issue's target is the whole pipeline in at most 15 ms a frame on one core;
// the summary at the end prints the figures and whether they pass.
//
//   sstar_vision_bench [--benchmark_filter=...] [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "../test/sim_fixture.h"
#include "sstar_vision/laplacian.h"
#include "sstar_vision/occupancy_grid.h"
#include "sstar_vision/panorama.h"
#include "sstar_vision/pipeline.h"

namespace sstar::vision {
namespace {

constexpr double kTargetMs = 15.0;

/// The frames and descriptors, built once in main().
struct Frames {
  StereoRig rig;
  cv::Mat left, right;                    // the three targets ahead
  cv::Mat landmark_left, landmark_right;  // frame 1, mast turned left: A, red and green
  cv::Mat near_left, near_right;          // frame 2, 3 m from A
  std::vector<TargetDescriptor> targets;
  std::vector<LandmarkDescriptor> landmarks;
  std::vector<cv::Rect> target_boxes;  // where the targets are, for the ROI disparity
  std::vector<Snapshot> snapshots;     // five mast yaws, 45 degrees apart
};
Frames* frames = nullptr;

StereoParams matcherParams(int matcher) {
  StereoParams p;
  if (matcher == 1) {
    p.matcher = Matcher::kSemiGlobal;
    p.block_size = 5;
  }
  return p;
}
const char* matcherName(int matcher) { return matcher == 0 ? "BM" : "SGBM"; }

void Disparity(benchmark::State& state) {
  StereoMatcher m(matcherParams(static_cast<int>(state.range(0))));
  const bool roi = state.range(1) != 0;
  cv::Mat out;
  for (auto _ : state) {
    if (roi) {
      m.computeRegions(frames->left, frames->right, frames->target_boxes, out);
    } else {
      m.compute(frames->left, frames->right, out);
    }
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel(std::string(matcherName(static_cast<int>(state.range(0)))) +
                 (roi ? ", the targets' boxes" : ", whole frame"));
}

void Hsv(benchmark::State& state) {
  HsvImage hsv;
  for (auto _ : state) {
    hsv.assign(frames->left);
    benchmark::DoNotOptimize(hsv.mat().data);
  }
}

void DetectTargets(benchmark::State& state) {
  const HsvImage hsv = HsvImage::fromRgb(frames->left);
  for (auto _ : state) {
    std::vector<Detection> d = detectTargets(hsv, frames->targets, frames->rig.camera);
    benchmark::DoNotOptimize(d.data());
  }
  state.SetLabel("3 targets, HSV given");
}

void DetectLandmarks(benchmark::State& state) {
  const HsvImage hsv = HsvImage::fromRgb(frames->landmark_left);
  for (auto _ : state) {
    for (const LandmarkDescriptor& l : frames->landmarks) {
      Detection d = detectLandmark(hsv, l, frames->rig.camera);
      benchmark::DoNotOptimize(d.bearing);
    }
  }
  state.SetLabel("A and B, A in view, HSV given");
}

void RangeFromStereo(benchmark::State& state) {
  const HsvImage hsv = HsvImage::fromRgb(frames->left);
  const std::vector<Detection> d = detectTargets(hsv, frames->targets, frames->rig.camera);
  const cv::Mat disparity = StereoMatcher().compute(frames->left, frames->right);
  for (auto _ : state) {
    for (size_t i = 0; i < d.size(); ++i) {
      RangeEstimate r = rangeFromStereo(disparity, d[i], frames->targets[i].size, frames->rig);
      benchmark::DoNotOptimize(r.range);
    }
  }
  state.SetLabel("3 targets");
}

void pipeline(benchmark::State& state, int frame) {
  PipelineParams p;
  p.stereo = matcherParams(static_cast<int>(state.range(0)));
  p.disparity_in_detections = state.range(1) != 0;
  StereoPipeline pipe(frames->rig, p);
  const std::vector<LandmarkDescriptor> none;
  const cv::Mat& left = frame == 0   ? frames->left
                        : frame == 1 ? frames->landmark_left
                                     : frames->near_left;
  const cv::Mat& right = frame == 0   ? frames->right
                         : frame == 1 ? frames->landmark_right
                                      : frames->near_right;
  int ranged = 0;
  for (auto _ : state) {
    const FrameResult& r =
        pipe.process(left, right, frames->targets, frame == 0 ? none : frames->landmarks);
    ranged = 0;
    for (const Observation& o : r.targets) ranged += o.range.valid;
    for (const Observation& o : r.landmarks) ranged += o.range.valid;
    benchmark::DoNotOptimize(ranged);
  }
  state.counters["ranged"] = ranged;  // how many it found and ranged (a check, not a speed)
  state.SetLabel(std::string(matcherName(static_cast<int>(state.range(0)))) +
                 (p.disparity_in_detections ? ", disparity over the detections" : ", whole frame"));
}
void Pipeline(benchmark::State& state) { pipeline(state, 0); }
void PipelineWithLandmarks(benchmark::State& state) {
  pipeline(state, static_cast<int>(state.range(2)));
}

void Laplacian(benchmark::State& state) {
  cv::Mat out;
  for (auto _ : state) {
    out = laplacian(frames->left);
    benchmark::DoNotOptimize(out.data);
  }
}

void Panorama(benchmark::State& state) {
  for (auto _ : state) {
    vision::Panorama p = buildPanorama(frames->snapshots, frames->rig.camera);
    benchmark::DoNotOptimize(p.image.data);
  }
  state.SetLabel("5 snapshots, nearest");
}

void OccupancyUpdate(benchmark::State& state) {
  OccupancyGrid grid(0.05, -10, -10, 400, 400);
  SonarReading s;
  s.half_angle = 0.2618;
  s.max_range = 4;
  s.range = 2.5;
  double yaw = 0;
  for (auto _ : state) {
    s.pose = {0, 0, yaw += 0.1};
    benchmark::DoNotOptimize(grid.update(s));
  }
  state.SetLabel("a 30-degree cone to 2.5 m, 5 cm cells");
}

BENCHMARK(Disparity)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"matcher", "roi"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(Hsv)->Unit(benchmark::kMillisecond);
BENCHMARK(DetectTargets)->Unit(benchmark::kMillisecond);
BENCHMARK(DetectLandmarks)->Unit(benchmark::kMillisecond);
BENCHMARK(RangeFromStereo)->Unit(benchmark::kMillisecond);
BENCHMARK(Pipeline)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"matcher", "roi"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(PipelineWithLandmarks)
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})
    ->ArgNames({"matcher", "roi", "frame"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(Laplacian)->Unit(benchmark::kMillisecond);
BENCHMARK(Panorama)->Unit(benchmark::kMillisecond);
BENCHMARK(OccupancyUpdate)->Unit(benchmark::kMicrosecond);

/// The console table, and the pipelines' wall times kept for the summary
/// (the mean when repetitions are asked for, else the single run).
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  // Colours only on a terminal (a custom reporter does not get the
  // library's own choice).
  SummaryReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      if (name.rfind("Pipeline", 0) != 0) continue;
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "mean") continue;
      const std::string key = r.run_name.str();
      if (!aggregate && seen_aggregate_.count(key)) continue;
      if (aggregate) seen_aggregate_[key] = true;
      wall_ms_[key] = r.GetAdjustedRealTime();  // Unit(kMillisecond)
      cpu_ms_[key] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void summary() const {
    std::cout << "\nPer-frame pipeline, 640 x 480 stereo, one core (cv::getNumThreads() = "
              << cv::getNumThreads() << "); the issue's target is <= " << kTargetMs << " ms:\n";
    for (const auto& [name, ms] : wall_ms_) {
      std::cout << "  " << std::left << std::setw(48) << name << std::right << std::fixed
                << std::setprecision(2) << std::setw(7) << ms << " ms wall, " << std::setw(7)
                << cpu_ms_.at(name) << " ms CPU  " << (ms <= kTargetMs ? "PASS" : "FAIL") << "\n";
    }
    const auto def = wall_ms_.find("Pipeline/matcher:0/roi:1");
    if (def != wall_ms_.end()) {
      std::cout << "The default pipeline (block matching over the detections, three targets): "
                << std::setprecision(2) << def->second
                << " ms per frame: " << (def->second <= kTargetMs ? "PASS" : "FAIL")
                << " (<= " << kTargetMs << " ms)\n";
    }
  }

 private:
  std::map<std::string, double> wall_ms_, cpu_ms_;
  std::map<std::string, bool> seen_aggregate_;
};

}  // namespace
}  // namespace sstar::vision

int main(int argc, char** argv) {
  using namespace sstar::vision;  // NOLINT
  cv::setNumThreads(1);           // one core: OpenCV's parallel loops run on the calling thread
  sstar::sim::pinSoftwareDriver();
  Frames f;
  {
    const sstar::sim::World world = test::packageWorld("target_field");
    test::RoverScene scene(world, {-6, 0, 0});
    f.rig = scene.rig();
    scene.moveMast(0.3, 0.0);
    scene.stereo(f.left, f.right);
    for (const char* name : {"red_target", "green_target", "blue_target"}) {
      f.targets.push_back(test::targetFor(*world.find(name)));
    }
    for (const char* name : {"A", "B"})
      f.landmarks.push_back(test::landmarkFor(*world.find(name), world));
    for (const Detection& d : detectTargets(HsvImage::fromRgb(f.left), f.targets, f.rig.camera)) {
      if (!d.seen) {
        std::cerr << "sstar_vision_bench: " << d.name << " is not in the benchmark's frame\n";
        return 1;
      }
      f.target_boxes.push_back(d.blob.box + cv::Size(16, 16) - cv::Point(8, 8));
    }
    for (const double yaw : {-1.5708, -0.7854, 0.0, 0.7854, 1.5708}) {
      scene.moveMast(0.3, yaw);
      cv::Mat l, r;
      scene.stereo(l, r);
      f.snapshots.push_back({l, yaw});
    }
    scene.moveMast(0.3, 0.35);
    scene.stereo(f.landmark_left, f.landmark_right);
    test::RoverScene near(world, {0, 3, 1.5});
    near.moveMast(0.3, 0.0);
    near.stereo(f.near_left, f.near_right);
  }
  frames = &f;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.summary();
  benchmark::Shutdown();
  return 0;
}
