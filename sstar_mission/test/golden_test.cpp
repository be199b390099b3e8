// Golden tests: each thesis mission's intermediate graph (counts of every
// node kind and relation, and every instance and edge), and the rendered
// diagnostics of every check, compared with files in test/golden/.
//
// After an intended change, regenerate and review the diff:
//   SSTAR_UPDATE_GOLDEN=1 devel/lib/sstar_mission/sstar_mission_test --gtest_filter='Golden*'
#include <gtest/gtest.h>

#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <map>
#include <sstream>

#include "sstar_mission/compile.h"

namespace sstar::mission {
namespace {

const std::string kDir = SSTAR_MISSION_DIR;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Catalog loadCatalog(const std::vector<std::string>& prefixes) {
  Catalog c;
  for (const char* kind : {"manifest", "symbols"}) {
    for (const auto& prefix : prefixes) {
      std::string path = kDir + "/missions/" + prefix + "." + kind + ".yaml";
      SourceFile f(path, readFile(path));
      Diagnostics d(f);
      bool ok = std::string(kind) == "manifest" ? loadManifestFile(f, c, d)
                                                : loadSymbolFile(f, c, d);
      EXPECT_TRUE(ok) << d.rendered();
    }
  }
  return c;
}

/// Compares `actual` with the golden file, or rewrites it when asked to.
void expectGolden(const std::string& path, const std::string& actual) {
  if (std::getenv("SSTAR_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path, std::ios::binary) << actual;
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good()) << path << " is missing; run with SSTAR_UPDATE_GOLDEN=1 to create it";
  EXPECT_EQ(readFile(path), actual) << "golden file " << path << " differs";
}

std::string structure(const ir::Graph& g) {
  std::map<std::string, size_t> kinds, relations;
  for (const auto& n : g.nodes()) ++kinds[ir::nodeKindName(n.kind)];
  for (const auto& e : g.edges()) ++relations[ir::relationName(e.relation)];
  std::ostringstream os;
  os << "nodes " << g.nodes().size() << "\n";
  for (const auto& [k, n] : kinds) os << "  " << k << " " << n << "\n";
  os << "edges " << g.edges().size() << "\n";
  for (const auto& [r, n] : relations) os << "  " << r << " " << n << "\n";
  os << "instances\n";
  for (const auto& n : g.nodes()) {
    os << "  " << ir::nodeKindName(n.kind) << " " << n.id;
    if (n.kind == ir::NodeKind::Behaviour) {
      os << " = " << n.name << (n.ensure ? " (ensure)" : "")
         << (n.termination == sstar::Termination::Continuous ? " (continuous)" : "");
    }
    os << "\n";
  }
  os << "relations\n";
  for (const auto& e : g.edges()) {
    os << "  " << g.node(e.from).id << " " << ir::relationName(e.relation) << " "
       << g.node(e.to).id;
    if (e.delay != 0) os << " delay " << e.delay;
    if (e.list) os << " (list)";
    os << "\n";
  }
  return os.str();
}

struct Case {
  const char* mission;
  std::vector<std::string> catalogs;
};

TEST(Golden, ThesisMissionStructures) {
  const Case cases[] = {
      {"tracking_5_5_3_explicit", {"thesis"}}, {"tracking_5_5_3_phase", {"thesis"}},
      {"tracking_5_5_3_symbols", {"thesis"}},  {"ensure_5_5_5_behaviour", {"thesis"}},
      {"ensure_5_5_5_predicate", {"thesis"}},  {"panorama_3_1_5_fixed", {"thesis"}},
      {"modern_form", {"thesis"}},             {"figure9", {"figure9"}},
  };
  for (const auto& c : cases) {
    Catalog catalog = loadCatalog(c.catalogs);
    std::string path = kDir + "/missions/" + c.mission + ".sstar";
    SourceFile source(std::string(c.mission) + ".sstar", readFile(path));
    Diagnostics diags(source);
    CompileResult r = compileMission(source, catalog, diags);
    ASSERT_TRUE(r.ok) << diags.rendered();
    expectGolden(kDir + "/test/golden/structure/" + c.mission + ".txt",
                 structure(r.graph) + "diagnostics\n" + diags.rendered());
  }
}

TEST(Golden, Figure9InstancesAsTheTextDescribes) {
  Catalog catalog = loadCatalog({"figure9"});
  SourceFile source("figure9.sstar", readFile(kDir + "/missions/figure9.sstar"));
  Diagnostics diags(source);
  CompileResult r = compileMission(source, catalog, diags);
  ASSERT_TRUE(r.ok) << diags.rendered();
  const ir::Graph& g = r.graph;
  // Box 1: Start, W1, End; box 4: W1's body B7 - P1 - B8 - P2 - B11 (then
  // the ensure behaviours of box 2a).
  const ir::Node* w1 = g.find("W1");
  ASSERT_NE(w1, nullptr);
  std::vector<std::string> body;
  for (ir::NodeId m : w1->members) body.emplace_back(g.node(m).id);
  EXPECT_EQ(body, (std::vector<std::string>{"W1/B7", "W1/P1", "W1/B8", "W1/P2", "W1/B11",
                                            "W1/B12", "W1/B13"}));
  // Boxes 5 and 7, the two P1 instances: B1, [B2, B3, B4), B5, B6 each.
  for (const char* p1 : {"W1/P1", "W1/P2/P1"}) {
    const ir::Node* p = g.find(p1);
    ASSERT_NE(p, nullptr) << p1;
    std::vector<std::string> members;
    for (ir::NodeId m : p->members) members.emplace_back(g.node(m).name);
    EXPECT_EQ(members, (std::vector<std::string>{"B1", "B2", "B3", "B4", "B5", "B6"})) << p1;
  }
  // Box 6, P2: B9, P1, B10. Every stage between its own Start and End.
  std::vector<std::string> p2;
  for (ir::NodeId m : g.find("W1/P2")->members) p2.emplace_back(g.node(m).id);
  EXPECT_EQ(p2, (std::vector<std::string>{"W1/P2/B9", "W1/P2/P1", "W1/P2/B10"}));
  for (const char* group : {"W1", "W1/P1", "W1/P2", "W1/P2/P1"}) {
    EXPECT_NE(g.find(std::string(group) + "/start"), nullptr) << group;
    EXPECT_NE(g.find(std::string(group) + "/end"), nullptr) << group;
  }
}

/// The limits a golden mission asks for on its first line, e.g.
/// `// golden limits: max_input_bytes=200 max_tokens=20` (the defaults, 64
/// MiB and 16M tokens, would need files of that size); the others stay.
CompileOptions goldenOptions(const std::string& text) {
  CompileOptions o;
  const std::string key = "// golden limits:";
  if (text.compare(0, key.size(), key) != 0) return o;
  std::istringstream words(text.substr(key.size(), text.find('\n') - key.size()));
  std::string word;
  while (words >> word) {
    const size_t eq = word.find('=');
    const std::string name = word.substr(0, eq);
    const size_t value = eq == std::string::npos ? 0 : std::stoul(word.substr(eq + 1));
    if (name == "max_input_bytes") {
      o.lexer.max_input_bytes = value;
    } else if (name == "max_tokens") {
      o.lexer.max_tokens = value;
    } else {
      ADD_FAILURE() << "unknown golden limit '" << name << "'";
    }
  }
  return o;
}

TEST(Golden, Diagnostics) {
  Catalog catalog = loadCatalog({"thesis"});
  std::vector<std::string> files;
  std::string dir = kDir + "/test/golden/diagnostics/";
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      std::string name = e->d_name;
      if (name.size() > 6 && name.compare(name.size() - 6, 6, ".sstar") == 0) files.push_back(name);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 12u);
  files.insert(files.begin(), "../../../missions/panorama_3_1_5.sstar");
  for (const auto& name : files) {
    std::string shown = name.substr(name.rfind('/') + 1);
    SourceFile source(shown, readFile(dir + name));
    Diagnostics diags(source);
    CompileResult r = compileMission(source, catalog, diags, goldenOptions(source.text()));
    std::string out = diags.rendered() + (r.ok ? "result: compiles\n" : "result: rejected\n");
    std::string golden = dir + shown.substr(0, shown.size() - 6) + ".expected";
    expectGolden(golden, out);
    EXPECT_FALSE(diags.all().empty()) << shown << " should produce diagnostics";
  }
}

}  // namespace
}  // namespace sstar::mission
