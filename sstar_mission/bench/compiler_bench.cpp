// Benchmark harness of the mission compiler (make bench). For generated
// missions of 1k, 10k, 100k and 1M behaviour occurrences (phases, whiles,
// every connector, numbers with units, representation arguments, ensure
// clauses) it measures, in one run:
//   - the baseline: a raw scan of the same text (memchr for ';'), in MB/s;
//   - parse + check + intermediate graph (compileMission), in MB/s;
//   - network construction (planNetwork + instantiate into an sstar_core
//     network), in occurrences/s;
//   - memory: graph bytes per IR node (Graph::memoryBytes) and the peak RSS
//     growth per occurrence of the first compile of each size
//     (/proc/self/status VmHWM after resetting it through /proc/self/clear_refs);
//   - time per occurrence, 1M against 1k (linear scaling);
//   - the machine's first-touch memory bandwidth (see below).
//
// Cold and warm. On a VM where the kernel hands out fresh pages slowly (a
// page fault costs microseconds), the first compile of a big mission is
// dominated by faulting in memory, not by the compiler. The harness models a
// long-running executive that compiles missions repeatedly: it keeps freed
// memory in the process (mallopt: no mmap for big blocks, no trimming of the
// heap), so later repetitions reuse pages the process already has. Every
// figure is reported twice: cold, the first compile (or build) of each size,
// which has to fault in whatever the earlier, smaller sizes did not leave
// behind; and warm, the best of the repetitions. A mission of 100
// occurrences is compiled and built once before anything is measured, so that
// the first use of the code itself is in neither. The targets are judged on
// the warm figures, and the cold ones are printed next to them with their own
// verdict. The exit status is 0 either way (a noisy VM must not break make
// bench), so read the table.
//
// `sstar_mission_bench N` stops at N occurrences; `sstar_mission_bench
// --profile-compile N [R]` only compiles the N-occurrence mission, R times
// (default 20), and prints the best MB/s: what to run under `perf record`;
// `--profile-network N [R]` does the same for network construction (plan and
// instantiate, R times, default 10).
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "sstar_core/network.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/netplan.h"

struct Landmark {
  double x = 0, y = 0;
};
template <>
struct sstar::RepresentationTraits<Landmark> {
  static const char* typeName() { return "Landmark"; }
  static sstar::FieldTable<Landmark> fields() {
    return sstar::FieldTable<Landmark>().add("x", &Landmark::x).add("y", &Landmark::y);
  }
};

namespace {

using namespace sstar::mission;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A terminating behaviour that does nothing (the benchmark never runs the network).
class Step : public sstar::PureBehaviour {
 public:
  sstar::CycleResult cycle(sstar::CycleContext&) override { return sstar::CycleResult::Succeeded; }
};

struct World {
  World() {
    auto add = [&](const char* name, sstar::Termination t, std::vector<sstar::ParamSpec> params,
                   std::vector<sstar::SlotSpec> inputs) {
      sstar::BehaviourManifest m;
      m.name = name;
      m.termination = t;
      m.params = std::move(params);
      m.inputs = std::move(inputs);
      registry.add(m, [](const sstar::InstanceConfig&) { return std::make_unique<Step>(); });
    };
    using sstar::kNumberArg;
    using sstar::kRepresentationArg;
    using sstar::Termination;
    add("Move", Termination::Terminating, {{"distance", "distance", kNumberArg, "m", 1.0, ""}},
        {{"distance", "number", "", false, ""}});
    add("Turn", Termination::Terminating, {{"angle", "angle", kNumberArg, "deg", 0.0, ""}},
        {{"angle", "number", "", false, ""}});
    add("Wait", Termination::Terminating, {{"duration", "duration", kNumberArg, "s", 1.0, ""}},
        {{"duration", "number", "", false, ""}});
    add("Look", Termination::Terminating, {}, {});
    add("Track", Termination::Continuous,
        {{"landmark", "landmark", kRepresentationArg, "", std::nullopt, ""}},
        {{"landmark", "Landmark", "A", false, ""}});
    add("Idle", Termination::Continuous, {}, {});
    catalog = Catalog::fromRegistry(registry);
    for (const char* name : {"A", "B"}) {
      RepresentationInfo r;
      r.name = name;
      r.type = "Landmark";
      catalog.addRepresentation(r);
    }
    RepresentationInfo level;
    level.name = "Level";
    level.type = "number";
    level.fields = {FieldInfo{"value", "double", "m", ""}};
    catalog.addRepresentation(level);
  }
  sstar::BehaviourRegistry registry;
  Catalog catalog;
};

/// A mission of `occurrences` behaviour occurrences (a multiple of 10):
/// phases of 10, alternating two shapes that between them use every
/// connector and both lists, grouped ten at a time in while blocks with an
/// ensure clause, declared first and run in sequence.
std::string generate(size_t occurrences) {
  const char* shapes[] = {
      "Move(1.5m) starts with Look(); Turn(45deg) within Track(A); Wait(2s) during Look(); "
      "Move(10cm) starts after 1s Wait(0.5); [Wait(0.5), Look())",
      "Track(A) ends with Wait(1); Track(B) ends during Wait(2); (Track(A), Wait(1)]; "
      "Move(0.5m); Turn(90deg); Look(); Look()",
  };
  size_t phases = occurrences / 10;
  std::string out;
  out.reserve(occurrences * 24);
  for (size_t p = 0; p < phases; ++p) {
    out += "phase P" + std::to_string(p) + " { " + shapes[p % 2] + " }\n";
  }
  size_t whiles = (phases + 9) / 10;
  for (size_t w = 0; w < whiles; ++w) {
    out += "while W" + std::to_string(w) + " {";
    for (size_t p = w * 10; p < std::min(phases, w * 10 + 10); ++p) {
      out += " P" + std::to_string(p) + ";";
    }
    out += " } ensure (0.5s Level >= 1cm && !Idle())\n";
  }
  out += "start\n";
  for (size_t w = 0; w < whiles; ++w) out += "  W" + std::to_string(w) + ";\n";
  out += "end\n";
  return out;
}

long statusKiB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  size_t n = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  }
  return -1;
}
void resetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

/// Fresh anonymous memory touched once per 4 KiB page, in GB/s: what a
/// first allocation of that size costs here before the program writes a byte.
double firstTouchGBs() {
  const size_t bytes = size_t{256} << 20;
  double best = 0;
  for (int r = 0; r < 2; ++r) {
    auto t0 = Clock::now();
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return 0;
    auto* c = static_cast<volatile char*>(p);
    for (size_t i = 0; i < bytes; i += 4096) c[i] = 1;
    best = std::max(best, bytes / secondsSince(t0) / 1e9);
    munmap(p, bytes);
  }
  return best;
}

/// A cold (first) and a warm (best) time of one measurement.
struct Timing {
  double cold = 0, warm = 1e30;
  void add(double s, bool first) {
    if (first) cold = s;
    warm = std::min(warm, s);
  }
};

struct Row {
  size_t occurrences = 0;
  double mb = 0;
  double scan_mbs = 0;
  Timing compile, build;
  double lex_ms = 0, parse_ms = 0, elaborate_ms = 0, plan_ms = 0, instantiate_ms = 0;
  size_t nodes = 0, instances = 0, rules = 0;
  double bytes_per_node = 0, peak_per_occurrence = 0;
  int reps = 0;
  double compileMBs(bool warm) const { return mb / (warm ? compile.warm : compile.cold); }
  double buildOccs(bool warm) const { return occurrences / (warm ? build.warm : build.cold); }
};

sstar::NetworkOptions networkOptions(World& world) {
  sstar::NetworkOptions o;
  o.clock = std::make_shared<sstar::ManualClock>();
  o.registry = &world.registry;
  o.workers = 1;
  return o;
}
/// The representations the generated missions read.
void addRepresentations(sstar::Network& net) {
  net.add<Landmark>("A");
  net.add<Landmark>("B");
  net.add<double>("Level", 0);
}

Row measure(World& world, size_t occurrences) {
  Row row;
  row.occurrences = occurrences;
  std::string text = generate(occurrences);
  row.mb = text.size() / 1e6;
  // The big sizes need two repetitions before one runs on memory the process
  // already has (the one before is kept while the next is made).
  int reps = occurrences >= 1000000 ? 4 : occurrences >= 100000 ? 5 : 10;
  row.reps = reps;

  // Baseline: a raw scan of the same bytes.
  double best = 1e30;
  size_t found = 0;
  for (int r = 0; r < std::max(reps, 5); ++r) {
    auto t0 = Clock::now();
    const char* p = text.data();
    const char* end = p + text.size();
    size_t n = 0;
    while ((p = static_cast<const char*>(std::memchr(p, ';', end - p))) != nullptr) {
      ++n;
      ++p;
    }
    best = std::min(best, secondsSince(t0));
    found += n;
  }
  row.scan_mbs = row.mb / best;

  // Parse + check + IR.
  CompileResult kept;
  for (int r = 0; r < reps; ++r) {
    SourceFile source("bench.sstar", text);
    Diagnostics diags(source);
    resetPeak();
    long before = statusKiB("VmRSS:");
    auto t0 = Clock::now();
    CompileResult c = compileMission(source, world.catalog, diags);
    double s = secondsSince(t0);
    long peak = statusKiB("VmHWM:");
    if (!c.ok) {
      std::fprintf(stderr, "generated mission does not compile:\n%s\n",
                   diags.rendered().substr(0, 2000).c_str());
      std::exit(1);
    }
    if (r == 0) row.peak_per_occurrence = (peak - before) * 1024.0 / occurrences;
    if (s < row.compile.warm) {
      row.lex_ms = c.stats.lex_ms;
      row.parse_ms = c.stats.parse_ms;
      row.elaborate_ms = c.stats.elaborate_ms;
    }
    row.compile.add(s, r == 0);
    if (r + 1 == reps) kept = std::move(c);
  }
  row.nodes = kept.graph.nodes().size();
  row.bytes_per_node = static_cast<double>(kept.graph.memoryBytes()) / row.nodes;

  // Network construction: plan, then instances and rules in a real network.
  for (int r = 0; r < reps; ++r) {
    auto net = std::make_unique<sstar::Network>(networkOptions(world));
    addRepresentations(*net);
    auto t0 = Clock::now();
    NetworkPlan plan = planNetwork(kept.graph, world.catalog);
    double planned = secondsSince(t0);
    const size_t instances = plan.instances.size(), rules = plan.rules.size();
    // As an executive does: the plan is not needed once the network is made.
    instantiate(std::move(plan), *net);
    double s = secondsSince(t0);
    if (s < row.build.warm) {
      row.plan_ms = planned * 1e3;
      row.instantiate_ms = (s - planned) * 1e3;
      row.instances = instances;
      row.rules = rules;
    }
    row.build.add(s, r == 0);
  }
  if (found == 0) std::exit(1);  // keeps the scan from being optimised away
  return row;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

/// The figures the targets are judged on, warm or cold.
struct Summary {
  double min_mbs = 1e30, min_occ = 1e30, compile_ratio = 0, build_ratio = 0;
  bool mbs_ok() const { return min_mbs >= 50; }
  bool occ_ok() const { return min_occ >= 500000; }
  bool linear_ok() const { return compile_ratio <= 2 && build_ratio <= 2; }
};
Summary summarise(const std::vector<Row>& rows, bool warm) {
  Summary s;
  for (const Row& r : rows) {
    s.min_mbs = std::min(s.min_mbs, r.compileMBs(warm));
    s.min_occ = std::min(s.min_occ, r.buildOccs(warm));
  }
  const Row& small = rows.front();
  const Row& big = rows.back();
  auto perOccurrence = [&](const Row& r, const Timing& t) {
    return (warm ? t.warm : t.cold) / r.occurrences;
  };
  s.compile_ratio = perOccurrence(big, big.compile) / perOccurrence(small, small.compile);
  s.build_ratio = perOccurrence(big, big.build) / perOccurrence(small, small.build);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  size_t largest = 1000000;
  if (argc > 2 && std::strcmp(argv[1], "--profile-compile") == 0) {
    // For a profiler (perf record): only compiles, 20 times, of one size.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    World world;
    const std::string text = generate(std::strtoul(argv[2], nullptr, 10));
    const int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 20;
    double best = 1e30, best_parse = 1e30, best_elaborate = 1e30;
    for (int r = 0; r < reps; ++r) {
      SourceFile source("bench.sstar", text);
      Diagnostics diags(source);
      auto t0 = Clock::now();
      CompileResult c = compileMission(source, world.catalog, diags);
      best = std::min(best, secondsSince(t0));
      best_parse = std::min(best_parse, (c.stats.lex_ms + c.stats.parse_ms) / 1e3);
      best_elaborate = std::min(best_elaborate, c.stats.elaborate_ms / 1e3);
      if (!c.ok) return 1;
    }
    std::printf("%.1f MB/s (best of %d); best: lex+parse %.1f MB/s, check+IR %.1f MB/s\n",
                text.size() / best / 1e6, reps, text.size() / best_parse / 1e6,
                text.size() / best_elaborate / 1e6);
    return 0;
  }
  if (argc > 2 && std::strcmp(argv[1], "--profile-network") == 0) {
    // The same for network construction: compiles once, then plans and
    // instantiates R times.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    World world;
    const size_t occurrences = std::strtoul(argv[2], nullptr, 10);
    SourceFile source("bench.sstar", generate(occurrences));
    Diagnostics diags(source);
    CompileResult c = compileMission(source, world.catalog, diags);
    if (!c.ok) return 1;
    const int reps = argc > 3 ? std::max(1, std::atoi(argv[3])) : 10;
    double best = 1e30, best_plan = 1e30, best_instantiate = 1e30;
    for (int r = 0; r < reps; ++r) {
      sstar::Network net(networkOptions(world));
      addRepresentations(net);
      auto t0 = Clock::now();
      NetworkPlan plan = planNetwork(c.graph, world.catalog);
      const double planned = secondsSince(t0);
      instantiate(std::move(plan), net);
      const double s = secondsSince(t0);
      best = std::min(best, s);
      best_plan = std::min(best_plan, planned);
      best_instantiate = std::min(best_instantiate, s - planned);
    }
    std::printf("%.0f occ/s (best of %d); per occurrence, best: plan %.0f ns, instantiate %.0f ns\n",
                occurrences / best, reps, best_plan / occurrences * 1e9,
                best_instantiate / occurrences * 1e9);
    return 0;
  }
  if (argc > 1) largest = std::strtoul(argv[1], nullptr, 10);
  // Measured before the heap is set up to keep its pages (see the top).
  const double touch_gbs = firstTouchGBs();
  // A long-running executive keeps its heap between missions: big blocks come
  // from the heap instead of fresh mmaps, and freed memory is not trimmed.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  World world;
  // One small mission compiled and built first, untimed: the first use of
  // the code (its pages, lazy symbol binding) is not what "cold" is about.
  measure(world, 100);
  std::vector<Row> rows;
  for (size_t n = 1000; n <= largest; n *= 10) rows.push_back(measure(world, n));

  std::printf("\nsstar_mission compiler benchmark (one core)\n");
  std::printf("machine: first touch of fresh memory %.2f GB/s (%.1f us per 4 KiB page)\n",
              touch_gbs, touch_gbs > 0 ? 4096 / (touch_gbs * 1e3) : 0.0);
  std::printf(
      "cold = first compile/build of each size; warm = best of the repetitions, the heap\n"
      "kept between them as in a long-running executive\n\n");
  std::printf("%10s %8s %10s %11s %11s %12s %12s %5s\n", "occurr.", "MB", "scan MB/s", "IR MB/s",
              "IR MB/s", "net occ/s", "net occ/s", "reps");
  std::printf("%10s %8s %10s %11s %11s %12s %12s %5s\n", "", "", "", "warm", "cold", "warm", "cold",
              "");
  for (const Row& r : rows) {
    std::printf("%10zu %8.2f %10.0f %11.1f %11.1f %12.0f %12.0f %5d\n", r.occurrences, r.mb,
                r.scan_mbs, r.compileMBs(true), r.compileMBs(false), r.buildOccs(true),
                r.buildOccs(false), r.reps);
  }
  std::printf("\n%10s %9s %9s %9s %10s %12s\n", "occurr.", "IR nodes", "inst.", "rules",
              "B/IR node", "peak B/occ");
  for (const Row& r : rows) {
    std::printf("%10zu %9zu %9zu %9zu %10.0f %12.0f\n", r.occurrences, r.nodes, r.instances,
                r.rules, r.bytes_per_node, r.peak_per_occurrence);
  }
  std::printf("(peak B/occ: resident memory growth while compiling, first compile of the size)\n");
  std::printf("\nwhere the time goes, warm (ms): lex+parse, check+IR | plan, instantiate\n");
  for (const Row& r : rows) {
    std::printf("%10zu %9.1f %9.1f | %9.1f %9.1f\n", r.occurrences, r.lex_ms + r.parse_ms,
                r.elaborate_ms, r.plan_ms, r.instantiate_ms);
  }

  double max_node = 0;
  for (const Row& r : rows) max_node = std::max(max_node, r.bytes_per_node);
  const Summary warm = summarise(rows, true);
  const Summary cold = summarise(rows, false);
  const Row& small = rows.front();
  const Row& big = rows.back();
  std::printf(
      "\ntargets (issue 3), judged warm; cold in brackets with its own verdict; the scan\n"
      "is the limit measured in the same run:\n");
  std::printf(
      "  parse+check+IR >= 50 MB/s:           slowest %.1f MB/s (cold %.1f) "
      "(scan %.0f MB/s)  %s (cold %s)\n",
      warm.min_mbs, cold.min_mbs, big.scan_mbs, verdict(warm.mbs_ok()), verdict(cold.mbs_ok()));
  std::printf(
      "  network construction >= 500k occ/s:  slowest %.0f occ/s (cold %.0f)  %s (cold %s)\n",
      warm.min_occ, cold.min_occ, verdict(warm.occ_ok()), verdict(cold.occ_ok()));
  std::printf(
      "  time per occurrence, %zu vs %zu, within 2x:  compile %.2fx, network %.2fx "
      "(cold %.2fx, %.2fx)  %s (cold %s)\n",
      big.occurrences, small.occurrences, warm.compile_ratio, warm.build_ratio, cold.compile_ratio,
      cold.build_ratio, verdict(warm.linear_ok()), verdict(cold.linear_ok()));
  std::printf("  <= 1 KiB per IR node:                largest %.0f B  %s\n", max_node,
              verdict(max_node <= 1024));
  return 0;
}
