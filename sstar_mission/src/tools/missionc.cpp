// sstar_missionc: the mission compiler on the command line (docs/missionc.md).
//
//   sstar_missionc check|ir|net [options] FILE|-
//
// Exit codes: 0 success (warnings allowed), 1 errors in the mission, a
// manifest or a symbol file, or the output could not be written, 2 usage
// errors (unknown command or option, missing or unreadable file, bad number).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sstar_mission/catalog.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/ir.h"
#include "sstar_mission/netplan.h"
#include "sstar_mission/network_file.h"
#include "sstar_mission/landmarks.h"
#include "sstar_mission/mapping.h"
#include "sstar_mission/robot.h"
#include "sstar_mission/targets.h"
#include "sstar_mission/source.h"

namespace {

using sstar::mission::Catalog;
using sstar::mission::CompileOptions;
using sstar::mission::CompileResult;
using sstar::mission::Diagnostics;
using sstar::mission::SourceFile;

constexpr const char* kProgram = "sstar_missionc";

constexpr const char* kUsage =
    R"(usage: sstar_missionc check|ir|net [options] FILE|-

Compiles an S* mission (FILE, or standard input for '-') against a catalog of
behaviours, representations and symbols, and prints diagnostics on stderr.

commands:
  check                   compile and report; exit 0 if there are no errors
                          (warnings allowed)
  ir --json | --dot       print the intermediate graph as JSON (schema
                          sstar_ir/1) or as Graphviz DOT
  net --dot [--optimise]  plan the behaviour network and print it as Graphviz
                          DOT; --optimise removes the Start/End
                          pseudo-behaviours where the ordering allows (5.2.2)

options:
  --manifest FILE         a manifest file (behaviours, representations, the
                          default behaviour); may be repeated
  --symbols FILE          a symbol file; may be repeated; read after every
                          manifest
  --robot                 the standard robot's behaviours, representations and
                          symbols, as the executive node knows them
                          (docs/executive.md); read before any manifest
  --network               FILE is a network file (docs/network_file.md), not a
                          mission: 'check' reads it against the catalog, 'net
                          --dot' draws it ('ir' and --optimise do not apply)
  --stats                 print sizes and the time of each phase on stderr
  --max-nodes N           the most nodes inlining may produce (default 4000000)
  --max-depth N           the most levels of phases and whiles one inside another
                          after inlining (default 256)
  -h, --help              print this help and exit

Without --manifest the catalog is empty, so every behaviour the mission names
is unknown: pass the manifest of your robot's behaviours (for the thesis's
missions, sstar_mission/missions/thesis.manifest.yaml). Options may also be
written --option=VALUE; '--' ends the options.

Output goes to stdout only when the mission compiled without errors.
exit status: 0 ok, 1 errors in the mission, a manifest or a symbol file (or
the output could not be written), 2 usage error.
)";

/// A usage error: one line, a hint, exit 2.
[[noreturn]] void usageError(const std::string& message) {
  std::cerr << kProgram << ": " << message << "\n"
            << "try '" << kProgram << " --help'\n";
  std::exit(2);
}

enum class Command { Check, Ir, Net };
enum class Format { None, Json, Dot };

struct Options {
  Command command = Command::Check;
  Format format = Format::None;
  bool optimise = false;
  bool stats = false;
  bool robot = false;
  bool network = false;
  std::vector<std::string> manifests;
  std::vector<std::string> symbols;
  std::optional<uint64_t> max_nodes;
  std::optional<uint32_t> max_depth;
  std::string file;
};

Options parseArguments(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // Help wins over any other problem on the line.
  for (const auto& a : args) {
    if (a == "--") break;
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::cout.flush();
      std::exit(std::cout ? 0 : 1);
    }
  }
  Options o;
  std::optional<std::string> command;
  std::optional<std::string> file;
  bool json = false, dot = false;
  auto positional = [&](const std::string& a) {
    if (!command) {
      command = a;
    } else if (!file) {
      file = a;
    } else {
      usageError("unexpected argument '" + a + "' (one mission file at a time)");
    }
  };
  bool options_done = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options_done || a == "-" || a.size() < 2 || a[0] != '-') {
      positional(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    // --name=value or --name value.
    std::string name = a;
    std::optional<std::string> inline_value;
    if (size_t eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      name = a.substr(0, eq);
      inline_value = a.substr(eq + 1);
    }
    auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) usageError("option '" + name + "' needs a value");
      return args[++i];
    };
    auto flag = [&]() {
      if (inline_value) usageError("option '" + name + "' takes no value");
    };
    // A whole number above 0 that fits in T.
    auto positiveOf = [&](const std::string& option, const std::string& v, auto n) {
      auto r = std::from_chars(v.data(), v.data() + v.size(), n);
      if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size() || n == 0) {
        usageError(option + " needs a positive whole number, not '" + v + "'");
      }
      return n;
    };
    if (name == "--json") {
      flag();
      json = true;
    } else if (name == "--dot") {
      flag();
      dot = true;
    } else if (name == "--optimise" || name == "--optimize") {
      flag();
      o.optimise = true;
    } else if (name == "--stats") {
      flag();
      o.stats = true;
    } else if (name == "--robot") {
      flag();
      o.robot = true;
    } else if (name == "--network") {
      flag();
      o.network = true;
    } else if (name == "--manifest") {
      o.manifests.push_back(value());
      if (o.manifests.back().empty()) usageError("option '--manifest' needs a file name");
    } else if (name == "--symbols") {
      o.symbols.push_back(value());
      if (o.symbols.back().empty()) usageError("option '--symbols' needs a file name");
    } else if (name == "--max-nodes") {
      o.max_nodes = positiveOf(name, value(), uint64_t{0});
    } else if (name == "--max-depth") {
      o.max_depth = positiveOf(name, value(), uint32_t{0});
    } else {
      usageError("unknown option '" + name + "'");
    }
  }

  if (!command) usageError("missing command (check, ir or net)");
  if (*command == "check") {
    o.command = Command::Check;
  } else if (*command == "ir") {
    o.command = Command::Ir;
  } else if (*command == "net") {
    o.command = Command::Net;
  } else {
    usageError("unknown command '" + *command + "' (check, ir or net)");
  }
  if (json && dot) usageError("--json and --dot cannot be used together");
  o.format = json ? Format::Json : dot ? Format::Dot : Format::None;
  switch (o.command) {
    case Command::Check:
      if (o.format != Format::None) usageError("'check' prints no output: drop --json/--dot");
      break;
    case Command::Ir:
      if (o.format == Format::None) usageError("'ir' needs --json or --dot");
      break;
    case Command::Net:
      if (o.format == Format::Json) usageError("'net' prints DOT only: use --dot");
      if (o.format == Format::None) usageError("'net' needs --dot");
      break;
  }
  if (o.optimise && o.command != Command::Net) usageError("--optimise applies to 'net' only");
  if (o.network && o.command == Command::Ir) usageError("a network file has no intermediate graph: use 'check' or 'net'");
  if (o.network && o.optimise) usageError("--optimise does not apply to a network file (it has no pseudo-behaviours)");
  if (!file) usageError("missing mission file (a path, or '-' for standard input)");
  o.file = *file;
  return o;
}

/// Reads at most `limit` bytes of `path` ("-" = standard input) in binary
/// mode. Reading stops there, so an over-long file reaches the compiler one
/// byte too long and it reports the size itself. A file that cannot be
/// read is a usage error.
std::string readInput(const std::string& path, size_t limit, const char* what) {
  const bool is_stdin = path == "-";
  std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    usageError("cannot open " + std::string(what) + " '" + path + "': " + std::strerror(errno));
  }
  std::string text;
  char buf[1 << 16];
  while (text.size() < limit) {
    const size_t want = std::min(sizeof buf, limit - text.size());
    const size_t n = std::fread(buf, 1, want, f);
    text.append(buf, n);
    if (n < want) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  if (!is_stdin) std::fclose(f);
  if (failed) {
    usageError("cannot read " + std::string(what) + " '" + (is_stdin ? "<stdin>" : path) +
               "': " + std::strerror(err));
  }
  return text;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// One catalog file with the diagnostics about it.
struct CatalogFile {
  std::unique_ptr<SourceFile> source;
  std::unique_ptr<Diagnostics> diags;
};

/// `--stats` lines on stderr: "stats: <name> <value>".
class Stats {
 public:
  explicit Stats(bool on) : on_(on) {}
  template <class T>
  void count(const char* name, const T& value) {
    if (!on_) return;
    std::ostringstream line;
    line << "stats: " << std::left << std::setw(16) << name << " " << value << "\n";
    std::cerr << line.str();
  }
  void ms(const char* phase, double value) {
    if (!on_) return;
    std::ostringstream v;
    v << std::fixed << std::setprecision(3) << value << " ms";
    count((std::string(phase) + " time").c_str(), v.str());
  }
  void ratio(const char* name, double value) {
    if (!on_) return;
    std::ostringstream v;
    v << std::fixed << std::setprecision(1) << value;
    count(name, v.str());
  }

 private:
  bool on_;
};

int run(const Options& o) {
  // Every file is read before anything is compiled, so an unreadable one is a
  // usage error (exit 2) whatever else is wrong. The lexer rejects a mission
  // over its limit; reading one byte more lets it see the file is too long.
  CompileOptions copts;
  if (o.max_nodes) copts.elaborate.max_nodes = *o.max_nodes;
  if (o.max_depth) copts.elaborate.max_depth = *o.max_depth;
  const size_t limit = copts.lexer.max_input_bytes + 1;
  std::string mission_text = readInput(o.file, limit, "mission file");
  std::vector<CatalogFile> catalog_files;
  auto readCatalog = [&](const std::string& path, const char* what) {
    CatalogFile c;
    // The catalog reader has a (smaller) limit of its own; the same cap
    // keeps reading bounded and lets it report the size.
    c.source = std::make_unique<SourceFile>(path, readInput(path, limit, what));
    c.diags = std::make_unique<Diagnostics>(*c.source);
    catalog_files.push_back(std::move(c));
  };
  for (const auto& m : o.manifests) readCatalog(m, "manifest file");
  for (const auto& s : o.symbols) readCatalog(s, "symbol file");

  Stats stats(o.stats);

  // The catalog: every manifest, then every symbol file (symbols refer to the
  // manifests' representations). Every file's problems are reported.
  auto t0 = std::chrono::steady_clock::now();
  Catalog catalog;
  if (o.robot) {
    // The executive's catalog (Executive's constructor does the same).
    sstar::BehaviourRegistry registry;
    sstar::robot::registerRobotBehaviours(registry);
    sstar::robot::registerTargetBehaviours(registry);
    sstar::robot::registerLandmarkBehaviours(registry);
    sstar::robot::registerMapBehaviours(registry);
    catalog = Catalog::fromRegistry(registry);
    sstar::robot::addRobotToCatalog(catalog);
    sstar::robot::addTargetsToCatalog(catalog, sstar::robot::targetFieldTargets());
    sstar::robot::addLandmarksToCatalog(catalog, sstar::robot::targetFieldLandmarks());
    sstar::robot::addMapToCatalog(catalog);  // the node builds the map by default
    catalog.default_behaviour = "Wander";
  }
  bool catalog_ok = true;
  for (size_t k = 0; k < catalog_files.size(); ++k) {
    CatalogFile& c = catalog_files[k];
    const bool ok = k < o.manifests.size() ? loadManifestFile(*c.source, catalog, *c.diags)
                                           : loadSymbolFile(*c.source, catalog, *c.diags);
    c.diags->render(std::cerr);
    if (!ok || c.diags->hasErrors()) catalog_ok = false;
  }
  const double catalog_ms = msSince(t0);
  if (!catalog_ok) {
    std::cerr << kProgram << ": the catalog has errors; the mission was not compiled\n";
    stats.ms("catalog", catalog_ms);
    return 1;
  }

  const SourceFile source(o.file == "-" ? "<stdin>" : o.file, std::move(mission_text));
  Diagnostics diags(source);
  if (o.network) {
    sstar::mission::NetworkFile nf;
    const bool ok = sstar::mission::loadNetworkFile(source, catalog, nf, diags);
    diags.render(std::cerr);
    std::cerr.flush();
    if (!ok) return 1;
    if (o.command == Command::Check) return 0;
    sstar::mission::writeNetworkDot(std::cout, nf.plan, catalog);
    std::cout.flush();
    if (!std::cout) {
      std::cerr << kProgram << ": cannot write the output\n";
      return 1;
    }
    return 0;
  }
  CompileResult result = sstar::mission::compileMission(source, catalog, diags, copts);
  diags.render(std::cerr);
  std::cerr.flush();

  const auto& s = result.stats;
  stats.count("bytes", s.bytes);
  stats.count("tokens", s.tokens);
  stats.count("definitions", s.elaborate.definitions);
  stats.count("uses", s.elaborate.uses);
  stats.count("calls", s.elaborate.calls);
  stats.count("nodes", s.nodes);
  stats.count("edges", s.edges);
  // Graph::memoryBytes() walks every node, so it is counted here, for
  // --stats only, rather than on every compile.
  const size_t graph_bytes = o.stats ? result.graph.memoryBytes() : 0;
  stats.count("graph bytes", graph_bytes);
  stats.ratio("bytes per node",
              s.nodes ? static_cast<double>(graph_bytes) / static_cast<double>(s.nodes) : 0.0);
  stats.ms("catalog", catalog_ms);
  stats.ms("lex", s.lex_ms);
  stats.ms("parse", s.parse_ms);
  stats.ms("elaborate", s.elaborate_ms);

  if (!result.ok || diags.hasErrors()) return 1;
  if (o.command == Command::Check) return 0;

  errno = 0;
  t0 = std::chrono::steady_clock::now();
  if (o.command == Command::Ir) {
    if (o.format == Format::Json) {
      sstar::mission::ir::writeJson(std::cout, result.graph, source);
    } else {
      sstar::mission::ir::writeDot(std::cout, result.graph);
    }
  } else {
    sstar::mission::PlanOptions popts;
    popts.optimise = o.optimise;
    sstar::mission::NetworkPlan plan = sstar::mission::planNetwork(result.graph, catalog, popts);
    stats.ms("plan", msSince(t0));
    stats.count("instances", plan.instances.size());
    stats.count("rules", plan.rules.size());
    stats.count("removed pseudo", plan.removed_pseudo);
    t0 = std::chrono::steady_clock::now();
    sstar::mission::writeNetworkDot(std::cout, plan, catalog);
  }
  std::cout.flush();
  const bool written = static_cast<bool>(std::cout);
  const int err = errno;
  stats.ms("output", msSince(t0));
  if (!written) {
    std::cerr << kProgram
              << ": cannot write the output: " << (err != 0 ? std::strerror(err) : "write error")
              << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const Options o = parseArguments(argc, argv);
  try {
    return run(o);
  } catch (const std::bad_alloc&) {
    std::cerr << kProgram << ": out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": internal error: " << e.what() << "\n";
  }
  return 1;
}
