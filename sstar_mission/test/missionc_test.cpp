// The command-line compiler sstar_missionc, run as a process (SSTAR_MISSIONC),
// on the thesis's missions (SSTAR_MISSION_DIR/missions): exit codes, where
// diagnostics and output go, the JSON and DOT exports (checked with graphviz
// when it is installed), and writeNetworkDot on hand-built plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sstar_mission/catalog.h"
#include "sstar_mission/netplan.h"

extern char** environ;

namespace sstar::mission {
namespace {

namespace fs = std::filesystem;

const std::string kTool = SSTAR_MISSIONC;
const std::string kMissions = std::string(SSTAR_MISSION_DIR) + "/missions";
const char* kDot = "/usr/bin/dot";

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeAll(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

struct Result {
  int status = -1;  ///< exit status; -1 if the process did not exit normally
  std::string out;
  std::string err;
};

/// A scratch directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "missionc_test.XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Runs `args` (args[0] is the program) with stdin from `stdin_path`
/// ("" = /dev/null) and stdout to `stdout_path` ("" = captured); stdout and
/// stderr are captured separately through files.
Result runProcess(const std::vector<std::string>& args, const std::string& stdin_path = "",
                  const std::string& stdout_path = "") {
  TempDir dir;
  const std::string out_path = stdout_path.empty() ? dir.file("stdout") : stdout_path;
  const std::string err_path = dir.file("stderr");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(
      &actions, 0, stdin_path.empty() ? "/dev/null" : stdin_path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  Result r;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.err = std::string("posix_spawn failed: ") + std::strerror(rc);
    return r;
  }
  int wstatus = 0;
  while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(wstatus)) r.status = WEXITSTATUS(wstatus);
  if (stdout_path.empty()) r.out = readAll(out_path);
  r.err = readAll(err_path);
  return r;
}

/// Runs sstar_missionc with `args`.
Result missionc(const std::vector<std::string>& args, const std::string& stdin_path = "",
                const std::string& stdout_path = "") {
  std::vector<std::string> all = {kTool};
  all.insert(all.end(), args.begin(), args.end());
  return runProcess(all, stdin_path, stdout_path);
}

std::string mission(const std::string& name) { return kMissions + "/" + name; }

/// The catalog options for a thesis mission: figure 9 has its own.
/// Missions written for the executive's robot rather than printed in the
/// thesis: they use behaviours the thesis's manifest does not have.
const std::set<std::string> kRobotOnly = {"bump_and_turn_fig8"};

std::vector<std::string> catalogFor(const std::string& file) {
  const std::string stem = fs::path(file).stem().string();
  if (kRobotOnly.count(stem)) return {"--robot"};
  const std::string base = stem == "figure9" ? "figure9" : "thesis";
  return {"--manifest", mission(base + ".manifest.yaml"), "--symbols",
          mission(base + ".symbols.yaml")};
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The thesis 3.1.5 mission as printed has a syntax error, on purpose.
const std::set<std::string> kFailOnPurpose = {"panorama_3_1_5.sstar"};

/// Every mission in missions/ that is meant to compile.
std::vector<std::string> thesisMissions() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kMissions)) {
    if (e.path().extension() != ".sstar") continue;
    if (kFailOnPurpose.count(e.path().filename().string())) continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool hasCaretLine(const std::string& text) {
  static const std::regex caret(R"((^|\n)[ \t]*\^~*\n)");
  return std::regex_search(text, caret);
}

std::string withoutSpace(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c != ' ' && c != '\n' && c != '\t' && c != '\r') out += c;
  }
  return out;
}

bool haveDot() { return access(kDot, X_OK) == 0; }

/// Renders `dot_text` with `dot -Tsvg`; returns dot's stderr, "" on success.
std::string renderSvg(const std::string& dot_text) {
  TempDir dir;
  writeAll(dir.file("in.dot"), dot_text);
  Result r = runProcess({kDot, "-Tsvg", dir.file("in.dot")});
  if (r.status != 0) return "dot exited with " + std::to_string(r.status) + ": " + r.err;
  if (r.out.find("<svg") == std::string::npos) return "no <svg> in dot's output";
  return "";
}

void expectUsageError(const std::vector<std::string>& args) {
  SCOPED_TRACE(::testing::PrintToString(args));
  Result r = missionc(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("sstar_missionc: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("try 'sstar_missionc --help'"), std::string::npos) << r.err;
  // One line of message, one line of hint.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
}

// ---------------------------------------------------------------------------
// The thesis's missions

TEST(Missionc, ThesisMissionsCheck) {
  const std::vector<std::string> files = thesisMissions();
  // The missions of the thesis this repository carries (more may be added).
  std::set<std::string> names;
  for (const auto& f : files) names.insert(fs::path(f).filename().string());
  for (const char* expected :
       {"figure9.sstar", "panorama_3_1_5_fixed.sstar", "tracking_5_5_3_explicit.sstar",
        "tracking_5_5_3_phase.sstar", "tracking_5_5_3_symbols.sstar",
        "ensure_5_5_5_behaviour.sstar", "ensure_5_5_5_predicate.sstar", "modern_form.sstar"}) {
    EXPECT_TRUE(names.count(expected)) << expected << " is missing from " << kMissions;
  }
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    Result r = missionc(with(with({"check"}, catalogFor(f)), {f}));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.find(": error: "), std::string::npos) << r.err;
    // And with the executive's own catalog, which the rostests run them
    // with (figure 9's behaviours B1... are the thesis's placeholders).
    if (fs::path(f).stem() == "figure9") continue;
    r = missionc({"check", "--robot", f});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find(": error: "), std::string::npos) << r.err;
  }
}

TEST(Missionc, PanoramaAsPrintedIsRejectedAtTheMissingSemicolon) {
  const std::string f = mission("panorama_3_1_5.sstar");
  Result r = missionc(with(with({"check"}, catalogFor(f)), {f}));
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("panorama_3_1_5.sstar:5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
  EXPECT_TRUE(hasCaretLine(r.err)) << r.err;
}

TEST(Missionc, NoOutputWhenTheMissionHasErrors) {
  const std::string f = mission("panorama_3_1_5.sstar");
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"ir", "--json"}, {"ir", "--dot"}, {"net", "--dot"}}) {
    SCOPED_TRACE(cmd[0] + " " + cmd[1]);
    Result r = missionc(with(with(cmd, catalogFor(f)), {f}));
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
    EXPECT_NE(r.err.find("panorama_3_1_5.sstar:5:"), std::string::npos) << r.err;
  }
}

TEST(Missionc, WarningsGoToStderrAndDoNotStopTheOutput) {
  // The fixed 3.1.5 mission redefines W1 (a warning).
  const std::string f = mission("panorama_3_1_5_fixed.sstar");
  Result r = missionc(with(with({"ir", "--json"}, catalogFor(f)), {f}));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(": warning: "), std::string::npos) << r.err;
  EXPECT_EQ(withoutSpace(r.out).rfind("{\"schema\"", 0), 0u) << r.out.substr(0, 200);
  EXPECT_EQ(r.out.find("warning"), std::string::npos);
}

TEST(Missionc, IrJsonStartsWithTheSchema) {
  for (const auto& f : thesisMissions()) {
    SCOPED_TRACE(f);
    Result r = missionc(with(with({"ir", "--json"}, catalogFor(f)), {f}));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(withoutSpace(r.out).rfind("{\"schema\":\"sstar_ir/1\"", 0), 0u)
        << r.out.substr(0, 200);
    EXPECT_EQ(r.out.back(), '\n');
  }
}

TEST(Missionc, DotOutputsRenderWithGraphviz) {
  if (!haveDot()) GTEST_SKIP() << kDot << " is not installed";
  for (const auto& f : thesisMissions()) {
    for (const std::vector<std::string>& cmd : {std::vector<std::string>{"ir", "--dot"},
                                                {"net", "--dot"},
                                                {"net", "--dot", "--optimise"}}) {
      std::string what = f;
      for (const auto& c : cmd) what += " " + c;
      SCOPED_TRACE(what);
      Result r = missionc(with(with(cmd, catalogFor(f)), {f}));
      ASSERT_EQ(r.status, 0) << r.err;
      ASSERT_EQ(r.out.rfind("digraph", 0) == 0 || r.out.rfind("//", 0) == 0, true)
          << r.out.substr(0, 200);
      EXPECT_EQ(renderSvg(r.out), "");
    }
  }
}

// The network files of networks/ (figures 10 and 11): checked against the
// robot, drawn as the figure (behaviours, the representations they read and
// write, trigger arrows), and rendered.
TEST(Missionc, NetworkFilesCheckAndDraw) {
  for (const char* name : {"target_tracking_fig10", "target_tracking_fig11"}) {
    const std::string f = std::string(SSTAR_MISSION_DIR) + "/networks/" + name + ".network.yaml";
    SCOPED_TRACE(f);
    Result r = missionc({"check", "--robot", "--network", f});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    r = missionc({"net", "--dot", "--robot", "--network", f});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string& d = r.out;
    EXPECT_NE(d.find("label=\"SelectCurrentTarget\\nSelectCurrentTarget\""), std::string::npos) << d;
    EXPECT_NE(d.find("label=\"CurrentTarget\""), std::string::npos);
    EXPECT_NE(d.find("label=\"TargetList\""), std::string::npos);
    EXPECT_NE(d.find("style=bold"), std::string::npos);  // triggers
    EXPECT_EQ(d.find("label=\"S\""), std::string::npos);  // no Start: nothing is sequenced
    if (haveDot()) EXPECT_EQ(renderSvg(d), "");
  }
  // Errors point into the file; 'ir' does not apply.
  const TempDir dir;
  writeAll(dir.file("bad.network.yaml"), "version: 1\ninstances: [{behaviour: Wiat}]\n");
  Result r = missionc({"check", "--robot", "--network", dir.file("bad.network.yaml")});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.network.yaml:2:25: error: unknown behaviour 'Wiat'"), std::string::npos)
      << r.err;
  EXPECT_EQ(missionc({"ir", "--json", "--robot", "--network", dir.file("bad.network.yaml")}).status, 2);
}

TEST(Missionc, NetDotDrawsTheFigure13Conventions) {
  const std::string f = mission("tracking_5_5_3_symbols.sstar");
  Result r = missionc(with(with({"net", "--dot"}, catalogFor(f)), {f}));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string& d = r.out;
  EXPECT_NE(d.find("shape=hexagon"), std::string::npos);  // behaviours
  EXPECT_NE(d.find("label=\"W1/GoToTarget_1\\nGoToTarget\""), std::string::npos);
  EXPECT_NE(d.find("label=\"TargetList\""), std::string::npos);     // representation
  EXPECT_NE(d.find("label=\".red\""), std::string::npos);           // RED_TARGET field
  EXPECT_NE(d.find("style=bold"), std::string::npos);               // trigger
  EXPECT_NE(d.find("style=dashed, color=red"), std::string::npos);  // inhibition
  EXPECT_NE(d.find("label=\"status/W1/ScanForTarget_1\""), std::string::npos);
  EXPECT_NE(d.find("ended→activate"), std::string::npos);  // temporal rule
  EXPECT_NE(d.find("(supporting)"), std::string::npos);    // Collide
  EXPECT_NE(d.find("(default)"), std::string::npos);       // Wander
  EXPECT_NE(d.find("label=\"S\""), std::string::npos);
  EXPECT_NE(d.find("label=\"E\""), std::string::npos);
}

TEST(Missionc, NetDotShowsTheEnsureClause) {
  const std::string f = mission("ensure_5_5_5_predicate.sstar");
  Result r = missionc(with(with({"net", "--dot"}, catalogFor(f)), {f}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("W W1"), std::string::npos);
  EXPECT_NE(r.out.find("MIN_PROXIMITY >= 10"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("label=\"ProximitySensor\""), std::string::npos);
}

TEST(Missionc, NetOptimiseRemovesPseudoBehaviours) {
  const std::string f = mission("figure9.sstar");
  Result plain = missionc(with(with({"net", "--dot", "--stats"}, catalogFor(f)), {f}));
  Result opt = missionc(with(with({"net", "--dot", "--optimise", "--stats"}, catalogFor(f)), {f}));
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(opt.status, 0) << opt.err;
  EXPECT_NE(plain.out, opt.out);
  const std::regex none("stats: removed pseudo +0\n");
  const std::regex some("stats: removed pseudo +[1-9][0-9]*\n");
  EXPECT_TRUE(std::regex_search(plain.err, none)) << plain.err;
  EXPECT_TRUE(std::regex_search(opt.err, some)) << opt.err;
  EXPECT_NE(opt.out.find("pseudo-behaviours removed"), std::string::npos);
}

TEST(Missionc, OutputIsDeterministic) {
  const std::string f = mission("panorama_3_1_5_fixed.sstar");
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"ir", "--json"}, {"ir", "--dot"}, {"net", "--dot"}}) {
    Result a = missionc(with(with(cmd, catalogFor(f)), {f}));
    Result b = missionc(with(with(cmd, catalogFor(f)), {f}));
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_EQ(a.out, b.out);
  }
}

// ---------------------------------------------------------------------------
// Input, options and exit codes

TEST(Missionc, DashReadsStandardInput) {
  const std::string f = mission("figure9.sstar");
  Result r = missionc(with(with({"ir", "--json"}, catalogFor(f)), {"-"}), f);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"source\": \"<stdin>\""), std::string::npos) << r.out.substr(0, 200);
  // The same graph as from the file, but for the source name.
  Result file = missionc(with(with({"ir", "--json"}, catalogFor(f)), {f}));
  ASSERT_EQ(file.status, 0) << file.err;
  std::string renamed = r.out;
  const std::string from = "\"source\": \"<stdin>\"";
  renamed.replace(renamed.find(from), from.size(), "\"source\": \"" + f + "\"");
  EXPECT_EQ(renamed, file.out);

  // Diagnostics name it "<stdin>".
  const std::string bad = mission("panorama_3_1_5.sstar");
  Result e = missionc(with(with({"check"}, catalogFor(bad)), {"-"}), bad);
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.err.find("<stdin>:5:"), std::string::npos) << e.err;
}

TEST(Missionc, HelpPrintsUsage) {
  for (const char* flag : {"-h", "--help"}) {
    Result r = missionc({flag});
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("usage: sstar_missionc check|ir|net"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--manifest FILE"), std::string::npos);
    EXPECT_NE(r.out.find("--max-nodes N"), std::string::npos);
    EXPECT_NE(r.out.find("catalog is empty"), std::string::npos);
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
  // Help wins over other problems on the line.
  EXPECT_EQ(missionc({"frobnicate", "--bogus", "--help"}).status, 0);
}

TEST(Missionc, UsageErrorsExitTwo) {
  const std::string f = mission("figure9.sstar");
  expectUsageError({});
  expectUsageError({"frobnicate", f});
  expectUsageError({"check"});
  expectUsageError({"check", "--bogus", f});
  expectUsageError({"check", f, f});
  expectUsageError({"ir", f});
  expectUsageError({"ir", "--json", "--dot", f});
  expectUsageError({"net", f});
  expectUsageError({"net", "--json", f});
  expectUsageError({"check", "--dot", f});
  expectUsageError({"ir", "--json", "--optimise", f});
  expectUsageError({"check", "--max-nodes", "lots", f});
  expectUsageError({"check", "--max-nodes", "12x", f});
  expectUsageError({"check", "--max-nodes", "-3", f});
  expectUsageError({"check", "--max-nodes", "0", f});
  expectUsageError({"check", f, "--max-nodes"});
  expectUsageError({"check", f, "--manifest"});
  expectUsageError({"check", "--stats=yes", f});
  expectUsageError({"check", mission("no_such_mission.sstar")});
  expectUsageError({"check", kMissions});  // a directory cannot be read
}

TEST(Missionc, UnknownManifestOrSymbolPathExitsTwo) {
  const std::string f = mission("figure9.sstar");
  expectUsageError({"check", "--manifest", mission("no_such.manifest.yaml"), f});
  expectUsageError({"check", "--manifest", mission("figure9.manifest.yaml"), "--symbols",
                    mission("no_such.symbols.yaml"), f});
}

TEST(Missionc, BrokenManifestExitsOneWithItsPosition) {
  TempDir dir;
  const std::string manifest = dir.file("broken.manifest.yaml");
  writeAll(manifest,
           "behaviours:\n"
           "  - name: B1\n"
           "    colour: red\n");
  Result r = missionc({"check", "--manifest", manifest, mission("figure9.sstar")});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find(manifest + ":3:5: error: "), std::string::npos) << r.err;
  EXPECT_TRUE(hasCaretLine(r.err)) << r.err;
  // The mission is not compiled against a broken catalog.
  EXPECT_EQ(r.err.find("figure9.sstar:"), std::string::npos) << r.err;

  const std::string symbols = dir.file("broken.symbols.yaml");
  writeAll(symbols, "symbols:\n  - {name: V1, number: [1]}\n");
  Result s = missionc({"check", "--manifest", mission("figure9.manifest.yaml"), "--symbols",
                       symbols, mission("figure9.sstar")});
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find(symbols + ":2:"), std::string::npos) << s.err;
}

TEST(Missionc, SymbolsAreLoadedAfterEveryManifest) {
  // Symbols first on the command line: they still see the manifest's
  // representations.
  const std::string f = mission("tracking_5_5_3_symbols.sstar");
  Result r = missionc({"check", "--symbols", mission("thesis.symbols.yaml"), "--manifest",
                       mission("thesis.manifest.yaml"), f});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(Missionc, WithoutAManifestEveryBehaviourIsUnknown) {
  Result r = missionc({"check", mission("figure9.sstar")});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("unknown behaviour"), std::string::npos) << r.err;
}

TEST(Missionc, MaxNodesLimitsInlining) {
  const std::string f = mission("figure9.sstar");
  Result small = missionc(with(with({"check", "--max-nodes", "5"}, catalogFor(f)), {f}));
  EXPECT_EQ(small.status, 1);
  EXPECT_NE(small.err.find("at most 5"), std::string::npos) << small.err;
  Result large = missionc(with(with({"check", "--max-nodes=100000"}, catalogFor(f)), {f}));
  EXPECT_EQ(large.status, 0) << large.err;
}

TEST(Missionc, MaxDepthLimitsNesting) {
  // Figure 9 nests W1 > P2 > P1: three levels.
  const std::string f = mission("figure9.sstar");
  Result two = missionc(with(with({"check", "--max-depth", "2"}, catalogFor(f)), {f}));
  EXPECT_EQ(two.status, 1);
  EXPECT_NE(two.err.find("at most 2 are allowed"), std::string::npos) << two.err;
  Result three = missionc(with(with({"check", "--max-depth=3"}, catalogFor(f)), {f}));
  EXPECT_EQ(three.status, 0) << three.err;
  for (const char* bad : {"deep", "0", "-1", "4294967296"}) {
    Result r = missionc({"check", "--max-depth", bad, f});
    EXPECT_EQ(r.status, 2) << bad;
  }
}

TEST(Missionc, StatsPrintSizesAndPhaseTimes) {
  const std::string f = mission("figure9.sstar");
  Result r = missionc(with(with({"net", "--dot", "--stats"}, catalogFor(f)), {f}));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key :
       {"bytes", "tokens", "definitions", "uses", "calls", "nodes", "edges", "graph bytes",
        "bytes per node", "instances", "rules", "removed pseudo"}) {
    EXPECT_TRUE(std::regex_search(r.err, std::regex(std::string("stats: ") + key + " +[0-9.]+\n")))
        << key << "\n"
        << r.err;
  }
  for (const char* phase : {"lex", "parse", "elaborate", "plan", "output"}) {
    EXPECT_TRUE(std::regex_search(
        r.err, std::regex(std::string("stats: ") + phase + " time +[0-9]+\\.[0-9]+ ms\n")))
        << phase << "\n"
        << r.err;
  }
  EXPECT_EQ(r.out.find("stats:"), std::string::npos);  // stdout holds the DOT only

  Result check = missionc(with(with({"check", "--stats"}, catalogFor(f)), {f}));
  EXPECT_EQ(check.status, 0);
  EXPECT_NE(check.err.find("stats: lex time"), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("stats: calls"), std::string::npos) << check.err;
}

TEST(Missionc, OversizedMissionIsReportedByTheLexer) {
  TempDir dir;
  const std::string big = dir.file("big.sstar");
  {
    // A sparse file: one line break, then zeros, well past 64 MiB. The tool
    // reads 64 MiB + 1 byte of it and the lexer reports the size.
    writeAll(big, "\n");
    ASSERT_EQ(truncate(big.c_str(), 200 << 20), 0);
  }
  Result r = missionc({"check", big});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("big.sstar:1:1: error: mission is 67108865 bytes"), std::string::npos)
      << r.err.substr(0, 300);
}

TEST(Missionc, WriteFailureExitsOne) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  const std::string f = mission("figure9.sstar");
  Result r = missionc(with(with({"ir", "--json"}, catalogFor(f)), {f}), "", "/dev/full");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sstar_missionc: cannot write the output"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------------------
// writeNetworkDot on hand-built plans

PlanInstance instance(const std::string& id, const std::string& type,
                      PlanInstance::Role role = PlanInstance::Role::Mission) {
  PlanInstance i;
  i.id = id;
  i.behaviour = type;
  i.role = role;
  return i;
}

Catalog smallCatalog() {
  Catalog c;
  BehaviourManifest m;
  m.name = "Move";
  m.inputs.push_back(SlotSpec{"distance", "", "", false, ""});
  m.inputs.push_back(SlotSpec{"bump", "", "Bumper", true, ""});
  m.outputs.push_back(SlotSpec{"wheels", "", "Wheels", false, ""});
  ParamSpec p;
  p.name = "distance";
  p.slot = "distance";
  p.unit = "cm";
  p.default_number = 10;
  m.params.push_back(p);
  m.incompatible = {"Idle"};
  c.addBehaviour(m);
  BehaviourManifest idle;
  idle.name = "Idle";
  idle.termination = Termination::Continuous;
  c.addBehaviour(idle);
  return c;
}

TEST(NetDot, BindingsNumbersAndDefaults) {
  Catalog c = smallCatalog();
  NetworkPlan plan;
  PlanInstance a = instance("a", "Move");
  a.arguments.push_back(PlanBinding{"", "", 0.25});
  PlanInstance b = instance("b", "Move");
  b.arguments.emplace_back(std::nullopt);  // the default: 10 cm
  PlanInstance d = instance("d", "Move");
  d.arguments.push_back(PlanBinding{"Target", "range", std::nullopt});
  plan.instances = {a, b, d};
  std::ostringstream os;
  writeNetworkDot(os, plan, c);
  const std::string s = os.str();
  EXPECT_NE(s.find("label=\"a/distance = 0.25 (25 cm)\""), std::string::npos) << s;
  EXPECT_NE(s.find("label=\"b/distance = 0.1 (10 cm)\""), std::string::npos) << s;
  EXPECT_NE(s.find("label=\"Target\""), std::string::npos) << s;
  EXPECT_NE(s.find("label=\".range\""), std::string::npos) << s;
  // One box per representation, however many read it.
  size_t bumpers = 0;
  for (size_t at = s.find("label=\"Bumper\""); at != std::string::npos;
       at = s.find("label=\"Bumper\"", at + 1))
    ++bumpers;
  EXPECT_EQ(bumpers, 1u);
  EXPECT_NE(s.find("style=bold"), std::string::npos);  // the bumper triggers
  EXPECT_NE(s.find("label=\"Wheels\""), std::string::npos);
  if (haveDot()) EXPECT_EQ(renderSvg(s), "");
}

TEST(NetDot, InhibitionsStatusAndRules) {
  Catalog c = smallCatalog();
  NetworkPlan plan;
  plan.instances = {instance("start", sstar::kStartBehaviour, PlanInstance::Role::Pseudo),
                    instance("m", "Move"),
                    instance("idle", "Idle"),
                    instance("W", sstar::kWhileEnsureBehaviour, PlanInstance::Role::WhileEnsure),
                    instance("W/cancel", sstar::kEndBehaviour, PlanInstance::Role::Cancel),
                    instance("end", sstar::kEndBehaviour, PlanInstance::Role::Pseudo)};
  plan.instances[3].label = "W";
  plan.instances[3].incompatible_types = {"Move"};
  plan.instances[3].incompatible_instances = {"idle"};
  plan.mission_start = "start";
  plan.mission_end = "end";
  // Rules name instances by index: 0 start, 1 m, 2 idle, 3 W, 4 W/cancel, 5 end.
  PlanRule r1;
  r1.sources = {0};
  r1.targets = {1};
  r1.description = "start ; m";
  PlanRule r2;
  r2.sources = {1};
  r2.event = sstar::RuleEvent::Ended;
  r2.action = sstar::RuleAction::Stop;
  r2.targets = {2};
  r2.delay = 2;
  PlanRule r3;
  r3.sources = {1, 2};
  r3.action = sstar::RuleAction::Violation;
  r3.guard = sstar::RuleGuard::NotEnded;
  r3.targets = {5};
  plan.rules = {r1, r2, r3};
  std::ostringstream os;
  writeNetworkDot(os, plan, c);
  const std::string s = os.str();
  // Move inhibits Idle (its manifest), W inhibits m (type) and idle (instance).
  EXPECT_NE(s.find("i1 -> i2 [style=dashed, color=red"), std::string::npos) << s;
  EXPECT_NE(s.find("i3 -> i1 [style=dashed, color=red"), std::string::npos) << s;
  EXPECT_NE(s.find("i3 -> i2 [style=dashed, color=red"), std::string::npos) << s;
  // Status boxes only for what rules read: start, m, idle; not W or end.
  EXPECT_NE(s.find("label=\"status/start\""), std::string::npos);
  EXPECT_NE(s.find("label=\"status/m\""), std::string::npos);
  EXPECT_NE(s.find("label=\"status/idle\""), std::string::npos);
  EXPECT_EQ(s.find("label=\"status/W\""), std::string::npos);
  EXPECT_EQ(s.find("label=\"status/end\""), std::string::npos);
  EXPECT_NE(s.find("s0 -> i1 ["), std::string::npos) << s;
  EXPECT_NE(s.find("\"ended→activate\""), std::string::npos);
  EXPECT_NE(s.find("\"ended→stop +2s\""), std::string::npos);
  EXPECT_NE(s.find("ended→violation if not ended"), std::string::npos);
  EXPECT_NE(s.find("shape=doublecircle"), std::string::npos);  // the mission's Start/End
  EXPECT_NE(s.find("fillcolor=grey70"), std::string::npos);    // the cancel marker
  EXPECT_NE(s.find("label=\"W W\\ninhibits: Move, idle\""), std::string::npos) << s;
  if (haveDot()) EXPECT_EQ(renderSvg(s), "");
}

TEST(NetDot, EscapesLabelsAndSurvivesDanglingNames) {
  Catalog c;
  NetworkPlan plan;
  plan.instances = {instance("a\"b\\c\nd", "Odd\x01Type\xff")};
  PlanRule r;
  r.sources = {7};  // no instance 7
  r.targets = {0};
  plan.rules = {r};
  std::ostringstream os;
  writeNetworkDot(os, plan, c);
  const std::string s = os.str();
  EXPECT_NE(s.find("a\\\"b\\\\c\\nd"), std::string::npos) << s;
  EXPECT_NE(s.find("Odd?Type?"), std::string::npos) << s;
  EXPECT_NE(s.find("not drawn"), std::string::npos);
  if (haveDot()) EXPECT_EQ(renderSvg(s), "");
}

TEST(NetDot, LargeFanOutGoesThroughOneNode) {
  Catalog c = smallCatalog();
  NetworkPlan plan;
  plan.instances.push_back(instance("m", "Move"));
  for (int k = 0; k < 200; ++k) plan.instances.push_back(instance("i" + std::to_string(k), "Idle"));
  std::ostringstream os;
  writeNetworkDot(os, plan, c);
  const std::string s = os.str();
  EXPECT_NE(s.find("every Idle\\n(200 instances)"), std::string::npos);
  EXPECT_NE(s.find("i0 -> t0 [style=dashed"), std::string::npos);
  EXPECT_EQ(s.find("i0 -> i1 [style=dashed"), std::string::npos);
}

TEST(NetDot, EmptyPlanIsAValidGraph) {
  std::ostringstream os;
  writeNetworkDot(os, NetworkPlan{}, Catalog{});
  EXPECT_NE(os.str().find("digraph sstar_network {"), std::string::npos);
  if (haveDot()) EXPECT_EQ(renderSvg(os.str()), "");
}

}  // namespace
}  // namespace sstar::mission
